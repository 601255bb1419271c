//! Pictures of point clouds: per-point colours (by object label or height) and PNG views;
//! grasps drawn over clouds ([`grasps`]), GraNet's stages ([`granet`]), the campaign report
//! ([`report`]), and the pick loop's pictures ([`CellPictures`]).

pub mod granet;
pub mod grasps;
pub mod report;

use std::path::{Path, PathBuf};

use nalgebra::{Rotation3, Vector3};

use crate::geometry::{BACKGROUND, PointCloud};

/// Why a cloud picture could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// The cloud has no finite point to draw.
    #[error("{path}: the cloud has no finite points to draw")]
    EmptyCloud {
        /// The picture that was to be written.
        path: PathBuf,
    },
    /// The cloud's normals or labels are not one per point.
    #[error("{path}: the cloud's normals or labels do not match its {points} points")]
    InconsistentCloud {
        /// The picture that was to be written.
        path: PathBuf,
        /// Points in the cloud.
        points: usize,
    },
    /// The asked image size is outside what the renderer draws.
    #[error("{path}: image size {width} x {height} is outside {MIN_WIDTH}..={MAX_SIDE} x {MIN_HEIGHT}..={MAX_SIDE}")]
    BadSize {
        /// The picture that was to be written.
        path: PathBuf,
        /// Width asked for, pixels.
        width: u32,
        /// Height asked for, pixels.
        height: u32,
    },
    /// The PNG could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
}

const MIN_WIDTH: u32 = 32;
const MIN_HEIGHT: u32 = 16;
const MAX_SIDE: u32 = 16384;
const PAPER: [u8; 3] = [246, 246, 243];
const RULE: [u8; 3] = [200, 200, 200];

/// How points are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColourBy {
    /// By label when the cloud has labels, else by height.
    #[default]
    Auto,
    /// One colour per object label (background grey).
    Label,
    /// A blue-to-red ramp over the cloud's height (z).
    Height,
}

/// The pick loop's pictures as `render` and `plot` draw them.
pub struct CellPictures;

impl crate::cell::Pictures for CellPictures {
    fn attempt(
        &self,
        path: &Path,
        thumbnail: Option<&Path>,
        picture: &crate::cell::pictures::GraspPicture,
    ) -> Result<(), crate::cell::pictures::PictureError> {
        Ok(grasps::write_grasp_picture(path, thumbnail, picture, grasps::PICTURE_SIZE)?)
    }

    fn trajectory(
        &self,
        path: &Path,
        trajectory: &crate::robot::timing::TimedTrajectory,
    ) -> Result<(), crate::cell::pictures::PictureError> {
        use crate::plot::TrajectoryPlot;
        Ok(trajectory.write_plot_png(path)?)
    }

    fn report(
        &self,
        dir: &Path,
        report: &crate::cell::trial_report::CampaignReport,
    ) -> Result<Vec<(String, PathBuf)>, crate::cell::pictures::PictureError> {
        Ok(report::write_report(dir, report)?)
    }
}

/// Writes a cloud as binary PLY (`geometry::ply::write_cloud`) with colours for viewers: by
/// label, or by height without labels.
pub fn write_cloud(path: &Path, cloud: &PointCloud) -> Result<(), crate::geometry::ply::PlyError> {
    crate::geometry::ply::write_cloud(path, cloud, &point_colours(cloud, ColourBy::Auto))
}

/// Background grey, then one well-separated hue per object label.
pub fn label_colour(label: u32) -> [u8; 3] {
    if label == BACKGROUND {
        return [150, 150, 150];
    }
    let hue = (label as f32 * 0.618_034).fract();
    hsv_to_rgb(hue, 0.75, 0.95)
}

/// A blue-to-red ramp over `t` in [0, 1].
pub fn ramp_colour(t: f32) -> [u8; 3] {
    hsv_to_rgb(0.66 * (1.0 - t.clamp(0.0, 1.0)), 0.85, 0.95)
}

fn hsv_to_rgb(h: f32, s: f32, v: f32) -> [u8; 3] {
    let i = (h * 6.0).floor();
    let f = h * 6.0 - i;
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - f * s), v * (1.0 - (1.0 - f) * s));
    let (r, g, b) = match i as i32 % 6 {
        0 => (v, t, p),
        1 => (q, v, p),
        2 => (p, v, t),
        3 => (p, q, v),
        4 => (t, p, v),
        _ => (v, p, q),
    };
    [r, g, b].map(|c| (c * 255.0).round() as u8)
}

/// Per-point colours of `cloud`, one per point, as `by` asks (an empty cloud gives none).
pub fn point_colours(cloud: &PointCloud, by: ColourBy) -> Vec<[u8; 3]> {
    match (by, &cloud.labels) {
        (ColourBy::Label | ColourBy::Auto, Some(labels)) => labels.iter().map(|&l| label_colour(l)).collect(),
        _ => {
            let Some((lo, hi)) = cloud.bounds() else { return Vec::new() };
            let span = (hi.z - lo.z).max(1e-6);
            cloud.points.iter().map(|p| ramp_colour((p.z - lo.z) / span)).collect()
        }
    }
}

/// Writes a `width x height` PNG of `cloud` with two panels side by side: a top view
/// (orthographic, looking down -z, +y up) and an oblique view (orthographic, 45 degrees
/// down from the -y side, turned 30 degrees about z). Points are z-buffered splats shaded
/// by their normals when the cloud has them; each panel fits the cloud's extent. The file
/// appears complete or not at all (temporary file + rename).
pub fn render_cloud_png(path: &Path, cloud: &PointCloud, by: ColourBy, size: [u32; 2]) -> Result<(), RenderError> {
    render_coloured_png(path, cloud, &point_colours(cloud, by), size)
}

/// [`render_cloud_png`] with one colour per point given (a per-point quantity on a ramp).
pub fn render_coloured_png(
    path: &Path,
    cloud: &PointCloud,
    colours: &[[u8; 3]],
    size: [u32; 2],
) -> Result<(), RenderError> {
    let [width, height] = size;
    if !(MIN_WIDTH..=MAX_SIDE).contains(&width) || !(MIN_HEIGHT..=MAX_SIDE).contains(&height) {
        return Err(RenderError::BadSize { path: path.into(), width, height });
    }
    if !cloud.channels_consistent() {
        return Err(RenderError::InconsistentCloud { path: path.into(), points: cloud.len() });
    }
    if !cloud.points.iter().any(|p| p.coords.iter().all(|c| c.is_finite())) {
        return Err(RenderError::EmptyCloud { path: path.into() });
    }
    if colours.len() != cloud.len() {
        return Err(RenderError::InconsistentCloud { path: path.into(), points: cloud.len() });
    }
    let mut image = vec![PAPER; (width * height) as usize];
    let left = width / 2;
    let top = Rotation3::identity();
    let oblique = Rotation3::from_axis_angle(&Vector3::x_axis(), -std::f32::consts::FRAC_PI_4)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -std::f32::consts::FRAC_PI_6);
    draw_panel(&mut image, width, [0, left, height], cloud, colours, &top);
    draw_panel(&mut image, width, [left, width - left, height], cloud, colours, &oblique);
    for y in 0..height {
        image[(y * width + left) as usize] = RULE;
    }
    Ok(crate::atomic_file::write_rgb_png(path, width, height, &image.concat())?)
}

/// Splats the cloud, rotated into view (screen x right, y up, z towards the viewer), into
/// the panel `[x0, width, height]` of an image `stride` pixels wide.
fn draw_panel(
    image: &mut [[u8; 3]],
    stride: u32,
    [x0, width, height]: [u32; 3],
    cloud: &PointCloud,
    colours: &[[u8; 3]],
    view: &Rotation3<f32>,
) {
    let finite = |p: &Vector3<f32>| p.iter().all(|c| c.is_finite());
    let viewed: Vec<Vector3<f32>> = cloud.points.iter().map(|p| view * p.coords).collect();
    let (mut lo, mut hi) = (Vector3::repeat(f32::INFINITY), Vector3::repeat(f32::NEG_INFINITY));
    for p in viewed.iter().filter(|p| finite(p)) {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let margin = 0.05 * width.min(height) as f32 + 2.0;
    let span = (hi - lo).sup(&Vector3::repeat(1e-6));
    let scale = ((width as f32 - 2.0 * margin) / span.x).min((height as f32 - 2.0 * margin) / span.y).max(1e-6);
    let centre = (lo + hi) / 2.0;
    // Sparse clouds get 2 px splats so surfaces read as surfaces.
    let count = viewed.len().max(1) as f32;
    let splat = if span.x * span.y * scale * scale / count > 2.0 { 2 } else { 1 };
    let mut depth = vec![f32::NEG_INFINITY; (width * height) as usize];
    for (i, p) in viewed.iter().enumerate() {
        if !finite(p) {
            continue;
        }
        let u = (width as f32 / 2.0 + (p.x - centre.x) * scale) as i64;
        let v = (height as f32 / 2.0 - (p.y - centre.y) * scale) as i64;
        // Normal shading, and a depth cue so equal colours at different depths stay apart.
        let lambert = cloud.normals.as_ref().map_or(1.0, |n| 0.55 + 0.45 * (view * n[i]).z.abs().min(1.0));
        let shade = lambert * (0.7 + 0.3 * (p.z - lo.z) / span.z);
        let colour = colours.get(i).copied().unwrap_or(RULE).map(|c| (c as f32 * shade) as u8);
        for y in v..v + splat {
            for x in u..u + splat {
                if x < 0 || y < 0 || x >= width as i64 || y >= height as i64 {
                    continue;
                }
                let k = (y as u32 * width + x as u32) as usize;
                if p.z > depth[k] {
                    depth[k] = p.z;
                    image[(y as u32 * stride + x0 + x as u32) as usize] = colour;
                }
            }
        }
    }
}
