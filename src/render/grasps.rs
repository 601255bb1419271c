//! Pictures of grasps: the cloud in a top and an oblique view (as `render` draws clouds)
//! with grasps drawn over it as grippers — two finger lines, the palm bar and a stem back
//! along the approach — coloured by score from blue (lowest drawn) to red (best).

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Rotation3, Vector3};

use super::{ColourBy, point_colours, ramp_colour};
use crate::geometry::PointCloud;
use crate::grasp::Grasp;

#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error("{path}: the cloud has no finite points to draw")]
    EmptyCloud { path: PathBuf },
    #[error("{path}: picture size {width} x {height} is outside 64..=8192 per side")]
    BadSize { path: PathBuf, width: u32, height: u32 },
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
}

const PAPER: [u8; 3] = [246, 246, 243];
const RULE: [u8; 3] = [200, 200, 200];
/// Finger length drawn, metres (the 2F-85's pads are about this long).
const FINGER: f64 = 0.04;
/// Stem drawn back from the palm along the approach, metres.
const STEM: f64 = 0.03;

/// The segments of one gripper in the cloud's frame: fingers, palm bar, stem.
pub fn gripper_segments(g: &Grasp) -> [[Point3<f64>; 2]; 4] {
    let at = |x: f64, y: f64| g.pose * Point3::new(x, y, 0.0);
    let (tip, root, half) = (g.depth, g.depth - FINGER, g.width / 2.0);
    [
        [at(tip, -half), at(root, -half)],
        [at(tip, half), at(root, half)],
        [at(root, -half), at(root, half)],
        [at(root, 0.0), at(root - STEM, 0.0)],
    ]
}

struct Panel {
    x0: u32,
    width: u32,
    height: u32,
    view: Rotation3<f64>,
    centre: Vector3<f64>,
    scale: f64,
}

impl Panel {
    fn new(x0: u32, width: u32, height: u32, view: Rotation3<f64>, points: &[Vector3<f64>]) -> Self {
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for p in points {
            let v = view * p;
            lo = lo.inf(&v);
            hi = hi.sup(&v);
        }
        let margin = 0.05 * width.min(height) as f64 + 2.0;
        let span = (hi - lo).sup(&Vector3::repeat(1e-6));
        let scale = ((width as f64 - 2.0 * margin) / span.x).min((height as f64 - 2.0 * margin) / span.y).max(1e-6);
        Self { x0, width, height, view, centre: (lo + hi) / 2.0, scale }
    }

    /// Pixel (column in the whole image, row) and depth toward the viewer of a point.
    fn project(&self, p: &Vector3<f64>) -> (f64, f64, f64) {
        let v = self.view * p;
        let u = self.width as f64 / 2.0 + (v.x - self.centre.x) * self.scale;
        let w = self.height as f64 / 2.0 - (v.y - self.centre.y) * self.scale;
        (u, w, v.z)
    }
}

struct Canvas {
    width: u32,
    height: u32,
    rgb: Vec<[u8; 3]>,
}

impl Canvas {
    fn set(&mut self, panel: &Panel, u: i64, v: i64, colour: [u8; 3]) {
        if u >= 0 && v >= 0 && u < panel.width as i64 && v < self.height as i64 {
            self.rgb[(v as u32 * self.width + panel.x0 + u as u32) as usize] = colour;
        }
    }

    /// A line `thickness` pixels wide (square brush), stepped one pixel at a time.
    fn line(&mut self, panel: &Panel, a: (f64, f64), b: (f64, f64), colour: [u8; 3], thickness: i64) {
        let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil().clamp(1.0, 1e5) as i64;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let (u, v) = ((a.0 + (b.0 - a.0) * t).round() as i64, (a.1 + (b.1 - a.1) * t).round() as i64);
            for dv in 0..thickness {
                for du in 0..thickness {
                    self.set(panel, u + du - thickness / 2, v + dv - thickness / 2, colour);
                }
            }
        }
    }
}

/// Writes a `size` PNG: the cloud (points coloured by label, else height, and faded so the
/// grippers stand out) in a top view (looking down -z) and an oblique view (45 degrees down,
/// turned 30 degrees about z), each fitted to the cloud and the grasps, with `grasps` drawn
/// best last (on top). Atomic like every picture of binpick.
pub fn render_grasps_png(
    path: &Path,
    cloud: &PointCloud,
    grasps: &[Grasp],
    size: [u32; 2],
) -> Result<(), PictureError> {
    let [width, height] = size;
    if !(64..=8192).contains(&width) || !(64..=8192).contains(&height) {
        return Err(PictureError::BadSize { path: path.into(), width, height });
    }
    let finite = |p: &Point3<f32>| p.coords.iter().all(|c| c.is_finite());
    let points: Vec<(usize, Vector3<f64>)> =
        cloud.points.iter().enumerate().filter(|(_, p)| finite(p)).map(|(i, p)| (i, p.coords.cast())).collect();
    if points.is_empty() {
        return Err(PictureError::EmptyCloud { path: path.into() });
    }
    let mut consistent = cloud.clone();
    if !consistent.channels_consistent() {
        consistent.labels = None;
        consistent.normals = None;
    }
    let colours = point_colours(&consistent, ColourBy::Auto);
    let grasps: Vec<&Grasp> = {
        let mut g: Vec<&Grasp> =
            grasps.iter().filter(|g| g.pose.translation.vector.iter().all(|v| v.is_finite())).collect();
        g.sort_by(|a, b| a.score.total_cmp(&b.score)); // worst first, best drawn last
        g
    };
    let (lo, hi) =
        grasps.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), g| (lo.min(g.score), hi.max(g.score)));
    let mut extent: Vec<Vector3<f64>> = points.iter().map(|(_, p)| *p).collect();
    for g in &grasps {
        extent.extend(gripper_segments(g).iter().flatten().map(|p| p.coords));
    }
    let left = width / 2;
    let top = Rotation3::identity();
    let oblique = Rotation3::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_4)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -std::f64::consts::FRAC_PI_6);
    let panels = [Panel::new(0, left, height, top, &extent), Panel::new(left, width - left, height, oblique, &extent)];
    let mut canvas = Canvas { width, height, rgb: vec![PAPER; (width * height) as usize] };
    for panel in &panels {
        let mut depth = vec![f64::NEG_INFINITY; (panel.width * height) as usize];
        let (zlo, zhi) = points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, p)| {
            let z = (panel.view * p).z;
            (lo.min(z), hi.max(z))
        });
        for (i, p) in &points {
            let (u, v, z) = panel.project(p);
            let (u, v) = (u as i64, v as i64);
            if u < 0 || v < 0 || u >= panel.width as i64 || v >= height as i64 {
                continue;
            }
            let k = (v as u32 * panel.width + u as u32) as usize;
            if z > depth[k] {
                depth[k] = z;
                // Faded toward the paper, darker further from the viewer.
                let shade = 0.75 + 0.25 * (z - zlo) / (zhi - zlo).max(1e-9);
                let c = colours.get(*i).copied().unwrap_or(RULE);
                let faded = std::array::from_fn(|j| {
                    (0.55 * c[j] as f64 * shade + 0.45 * PAPER[j] as f64).round().clamp(0.0, 255.0) as u8
                });
                canvas.set(panel, u, v, faded);
            }
        }
        for (rank, g) in grasps.iter().enumerate() {
            let t = if hi > lo { (g.score - lo) / (hi - lo) } else { 1.0 };
            let colour = ramp_colour(t as f32);
            let thickness = if rank + 1 == grasps.len() { 3 } else { 2 };
            for [a, b] in gripper_segments(g) {
                let (pa, pb) = (panel.project(&a.coords), panel.project(&b.coords));
                canvas.line(panel, (pa.0, pa.1), (pb.0, pb.1), colour, thickness);
            }
        }
    }
    for y in 0..height {
        canvas.rgb[(y * width + left) as usize] = RULE;
    }
    Ok(crate::atomic_file::write_rgb_png(path, width, height, &canvas.rgb.concat())?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Matrix3, UnitQuaternion};

    #[test]
    fn gripper_segments_follow_the_grasp_frame() {
        // Approach straight down (x -> -z), closing along y.
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[-Vector3::z(), Vector3::y(), Vector3::x()]));
        let g = Grasp {
            pose: Isometry3::from_parts(Vector3::new(0.5, 0.0, 0.1).into(), UnitQuaternion::from_rotation_matrix(&r)),
            width: 0.06,
            height: 0.02,
            depth: 0.02,
            score: 1.0,
            object: None,
        };
        let [left, right, palm, stem] = gripper_segments(&g);
        assert!((left[0] - Point3::new(0.5, -0.03, 0.08)).norm() < 1e-12, "{left:?}");
        assert!((right[1] - Point3::new(0.5, 0.03, 0.12)).norm() < 1e-12, "{right:?}");
        assert!(((palm[1] - palm[0]).norm() - 0.06).abs() < 1e-12);
        assert!(stem[1].z > stem[0].z, "the stem points back up the approach");
    }

    #[test]
    fn pictures_are_written_and_bad_input_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("g.png");
        let cloud = PointCloud::from_points((0..100).map(|i| Point3::new(i as f32 * 0.001, 0.0, 0.0)).collect());
        render_grasps_png(&path, &cloud, &[], [200, 100]).unwrap();
        assert!(std::fs::read(&path).unwrap().starts_with(b"\x89PNG"));
        let nan = PointCloud::from_points(vec![Point3::new(f32::NAN, 0.0, 0.0)]);
        assert!(matches!(render_grasps_png(&path, &nan, &[], [200, 100]), Err(PictureError::EmptyCloud { .. })));
        assert!(matches!(render_grasps_png(&path, &cloud, &[], [10, 100]), Err(PictureError::BadSize { .. })));
    }
}
