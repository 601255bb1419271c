//! Pictures of grasps over clouds ([`GraspPicture`]: an attempt's, or `binpick predict`'s): a
//! caption of what happened, then the cloud at full resolution in a top and an oblique view —
//! z-buffered splats coloured by object (by height without labels), shaded by their normals,
//! outlined where depth jumps — with the 2F-85's boxes at the grasp, its approach as an
//! arrow, the other grasps faint, and a legend.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Rotation3, Vector3};

use super::{label_colour, ramp_colour};
use crate::cell::pictures::{GraspPicture, PlacedBox, Verdict};
use crate::geometry::{BACKGROUND, PointCloud};
use crate::grasp::Grasp;
use crate::plot::font::{draw_text, text_height, text_width, wrap};

/// Why a grasp picture could not be drawn or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PictureError {
    /// The cloud has no finite point to draw.
    #[error("{path}: the cloud has no finite points to draw")]
    EmptyCloud {
        /// The picture that was to be written.
        path: PathBuf,
    },
    /// The asked picture size is outside what the renderer draws.
    #[error("{path}: picture size {width} x {height} is outside {MIN_WIDTH}..={MAX_SIDE} x {MIN_HEIGHT}..={MAX_SIDE}")]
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

/// The size of an attempt's picture.
pub const PICTURE_SIZE: [u32; 2] = [1400, 900];
/// Thumbnails are the views shrunk this many times.
const THUMBNAIL_SHRINK: u32 = 4;
const MIN_WIDTH: u32 = 480;
const MIN_HEIGHT: u32 = 360;
const MAX_SIDE: u32 = 8192;

const PAPER: [u8; 3] = [250, 250, 248];
const CAPTION_PAPER: [u8; 3] = [255, 255, 255];
const RULE: [u8; 3] = [205, 205, 205];
const INK: [u8; 3] = [25, 25, 25];
const MUTED: [u8; 3] = [95, 95, 95];
/// The bin and the table, when the cloud is labelled.
const SURROUNDINGS: [u8; 3] = [196, 196, 192];
const GRIPPER_FILL: [u8; 3] = [70, 100, 150];
const GRIPPER_EDGE: [u8; 3] = [20, 30, 55];
const APPROACH: [u8; 3] = [235, 70, 10];
const FAINT: [u8; 3] = [60, 60, 80];
const HALO: [u8; 3] = [255, 255, 255];
/// A depth step larger than this (m) between neighbouring pixels is drawn as an outline.
const EDGE_STEP: f32 = 0.008;
/// The approach arrow's length back from the grasp centre (m).
const ARROW: f64 = 0.12;
/// Finger length of a faint grasp (m; the 2F-85's pads are about this long) and its stem.
const FINGER: f64 = 0.04;
const STEM: f64 = 0.03;
const PAD: i64 = 16;

fn verdict_colour(v: Verdict) -> [u8; 3] {
    match v {
        Verdict::Success => [40, 150, 60],
        Verdict::Failure => [200, 45, 40],
        Verdict::NotRun => [130, 130, 130],
    }
}

/// The segments of one grasp as GraspNet draws it, in the cloud's frame: fingers, palm bar, stem.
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

fn box_corners(b: &PlacedBox) -> [Point3<f64>; 8] {
    std::array::from_fn(|i| {
        let sign = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
        b.pose * Point3::new(sign(1) * b.half.x, sign(2) * b.half.y, sign(4) * b.half.z)
    })
}

/// Corner pairs of a box's 12 edges (corners numbered by `box_corners`' bits).
const BOX_EDGES: [[usize; 2]; 12] =
    [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];

/// An RGB image with blending.
struct Image {
    width: u32,
    height: u32,
    rgb: Vec<[u8; 3]>,
}

impl Image {
    fn index(&self, x: i64, y: i64) -> Option<usize> {
        ((0..self.width as i64).contains(&x) && (0..self.height as i64).contains(&y))
            .then(|| (y as u32 * self.width + x as u32) as usize)
    }

    /// Mixes `colour` into a pixel, `alpha` of it.
    fn blend(&mut self, x: i64, y: i64, colour: [u8; 3], alpha: f64) {
        if let Some(i) = self.index(x, y) {
            let old = self.rgb[i];
            self.rgb[i] = std::array::from_fn(|k| {
                (f64::from(old[k]) * (1.0 - alpha) + f64::from(colour[k]) * alpha).round() as u8
            });
        }
    }

    fn fill(&mut self, [x0, y0, x1, y1]: [i64; 4], colour: [u8; 3]) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.blend(x, y, colour, 1.0);
            }
        }
    }

    /// A line `thickness` pixels wide (square brush), stepped one pixel at a time, clipped to `clip`.
    fn line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3], thickness: i64, alpha: f64, clip: [i64; 4]) {
        let steps = (b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil().clamp(1.0, 1e5) as i64;
        let mut last = None;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let (u, v) = ((a[0] + (b[0] - a[0]) * t).round() as i64, (a[1] + (b[1] - a[1]) * t).round() as i64);
            if last == Some((u, v)) {
                continue;
            }
            last = Some((u, v));
            for dv in 0..thickness {
                for du in 0..thickness {
                    let (x, y) = (u + du - thickness / 2, v + dv - thickness / 2);
                    if x >= clip[0] && x < clip[2] && y >= clip[1] && y < clip[3] {
                        self.blend(x, y, colour, alpha);
                    }
                }
            }
        }
    }

    fn text(&mut self, x: i64, y: i64, text: &str, scale: i64, colour: [u8; 3]) {
        draw_text(x, y, text, scale, |px, py| self.blend(px, py, colour, 1.0));
    }

    /// The convex hull of `points` filled, `alpha` of `colour`, clipped to `clip`.
    fn fill_hull(&mut self, points: &[[f64; 2]], colour: [u8; 3], alpha: f64, clip: [i64; 4]) {
        let hull = convex_hull(points);
        if hull.len() < 3 {
            return;
        }
        let (lo, hi) = hull.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
        for y in (lo.ceil() as i64).max(clip[1])..=(hi.floor() as i64).min(clip[3] - 1) {
            let yc = y as f64;
            let (mut xa, mut xb) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..hull.len() {
                let (p, q) = (hull[k], hull[(k + 1) % hull.len()]);
                if (p[1] - yc) * (q[1] - yc) > 0.0 {
                    continue;
                }
                let xs = if (q[1] - p[1]).abs() < 1e-9 {
                    [p[0], q[0]]
                } else {
                    let x = p[0] + (yc - p[1]) / (q[1] - p[1]) * (q[0] - p[0]);
                    [x, x]
                };
                xa = xa.min(xs[0].min(xs[1]));
                xb = xb.max(xs[0].max(xs[1]));
            }
            for x in (xa.ceil() as i64).max(clip[0])..=(xb.floor() as i64).min(clip[2] - 1) {
                self.blend(x, y, colour, alpha);
            }
        }
    }
}

/// Andrew's monotone chain: the hull counter-clockwise, without collinear points.
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.iter().copied().filter(|q| q.iter().all(|c| c.is_finite())).collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let order: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in order {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// One view of the scene in the picture: a rotation into screen axes and a fit to the extent.
struct View {
    /// The panel: x0, y0, x1, y1 in the image.
    rect: [i64; 4],
    rotation: Rotation3<f64>,
    centre: Vector3<f64>,
    scale: f64,
}

impl View {
    fn new(rect: [i64; 4], rotation: Rotation3<f64>, extent: &[Vector3<f64>]) -> Self {
        let (mut lo, mut hi) = (Vector3::repeat(f64::INFINITY), Vector3::repeat(f64::NEG_INFINITY));
        for p in extent {
            let v = rotation * p;
            lo = lo.inf(&v);
            hi = hi.sup(&v);
        }
        let (w, h) = ((rect[2] - rect[0]) as f64, (rect[3] - rect[1]) as f64);
        let margin = 0.04 * w.min(h) + 4.0;
        let span = (hi - lo).sup(&Vector3::repeat(1e-6));
        let scale = ((w - 2.0 * margin) / span.x).min((h - 2.0 * margin) / span.y).max(1e-6);
        Self { rect, rotation, centre: (lo + hi) / 2.0, scale }
    }

    /// Pixel position and depth toward the viewer.
    fn project(&self, p: &Vector3<f64>) -> [f64; 3] {
        let v = self.rotation * p;
        let cx = (self.rect[0] + self.rect[2]) as f64 / 2.0;
        let cy = (self.rect[1] + self.rect[3]) as f64 / 2.0;
        [cx + (v.x - self.centre.x) * self.scale, cy - (v.y - self.centre.y) * self.scale, v.z]
    }

    fn xy(&self, p: &Point3<f64>) -> [f64; 2] {
        let [x, y, _] = self.project(&p.coords);
        [x, y]
    }
}

/// The base colour of every point: by object with labels (the bin and table grey), else by
/// height from the lowest to the highest few percent.
fn base_colours(cloud: &PointCloud) -> Vec<[u8; 3]> {
    if let Some(labels) = &cloud.labels {
        return labels.iter().map(|&l| if l == BACKGROUND { SURROUNDINGS } else { label_colour(l) }).collect();
    }
    let mut z: Vec<f32> = cloud.points.iter().map(|p| p.z).filter(|z| z.is_finite()).collect();
    z.sort_by(f32::total_cmp);
    let at = |q: f64| z.get(((z.len().max(1) - 1) as f64 * q) as usize).copied().unwrap_or(0.0);
    let (lo, hi) = (at(0.02), at(0.98));
    let span = (hi - lo).max(1e-4);
    cloud.points.iter().map(|p| ramp_colour((p.z - lo) / span)).collect()
}

/// Splats the points into `view`: z-buffered, shaded by normal toward a light over the
/// viewer's left shoulder, then outlined where depth jumps or objects meet.
fn draw_points(image: &mut Image, view: &View, cloud: &PointCloud, colours: &[[u8; 3]]) {
    let [x0, y0, x1, y1] = view.rect;
    let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
    let finite: Vec<usize> = (0..cloud.len()).filter(|&i| cloud.points[i].iter().all(|c| c.is_finite())).collect();
    let projected: Vec<[f64; 3]> = finite.iter().map(|&i| view.project(&cloud.points[i].coords.cast())).collect();
    // Splats big enough that a surface's points touch: about the spacing of the points over
    // the area they cover on screen.
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &projected {
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    }
    let area = ((hi[0] - lo[0]) * (hi[1] - lo[1])).max(1.0);
    let splat = ((area / projected.len().max(1) as f64).sqrt() * 1.4).round().clamp(1.0, 5.0) as i64;
    let light = Vector3::new(-0.35, 0.45, 1.0).normalize();
    let mut depth = vec![f32::NEG_INFINITY; w * h];
    let mut label = vec![u32::MAX; w * h];
    let mut colour = vec![PAPER; w * h];
    for (&i, p) in finite.iter().zip(&projected) {
        let shade = match &cloud.normals {
            Some(n) => {
                let mut n = view.rotation * n[i].cast::<f64>();
                if n.z < 0.0 {
                    n = -n;
                }
                // Half-Lambert: faces turned from the light stay readable.
                0.4 + 0.6 * ((1.0 + n.normalize().dot(&light)) / 2.0).powf(1.5)
            }
            None => 0.85,
        };
        let c = colours[i].map(|v| (f64::from(v) * shade).round().clamp(0.0, 255.0) as u8);
        let (u, v) = (p[0].round() as i64 - x0 - splat / 2, p[1].round() as i64 - y0 - splat / 2);
        for dv in 0..splat {
            for du in 0..splat {
                let (x, y) = (u + du, v + dv);
                if x < 0 || y < 0 || x >= w as i64 || y >= h as i64 {
                    continue;
                }
                let at = y as usize * w + x as usize;
                if (p[2] as f32) > depth[at] {
                    depth[at] = p[2] as f32;
                    colour[at] = c;
                    label[at] = cloud.labels.as_ref().map_or(0, |l| l[i]);
                }
            }
        }
    }
    for y in 0..h {
        for x in 0..w {
            let at = y * w + x;
            if depth[at] == f32::NEG_INFINITY {
                continue;
            }
            let mut c = colour[at];
            // Behind a nearer neighbour: an outline; beside another object: a thin seam.
            let mut behind = false;
            let mut seam = false;
            for (dx, dy) in [(1i64, 0i64), (-1, 0), (0, 1), (0, -1)] {
                let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                if nx < 0 || ny < 0 || nx >= w as i64 || ny >= h as i64 {
                    continue;
                }
                let n = ny as usize * w + nx as usize;
                if depth[n] - depth[at] > EDGE_STEP {
                    behind = true;
                } else if depth[n] != f32::NEG_INFINITY && label[n] != label[at] && label[n] > label[at] {
                    seam = true;
                }
            }
            if behind {
                c = c.map(|v| (f64::from(v) * 0.35) as u8);
            } else if seam {
                c = c.map(|v| (f64::from(v) * 0.6) as u8);
            }
            image.rgb[(y0 as usize + y) * image.width as usize + x0 as usize + x] = c;
        }
    }
}

fn draw_gripper(image: &mut Image, view: &View, boxes: &[PlacedBox]) {
    for b in boxes {
        let corners: Vec<[f64; 2]> = box_corners(b).iter().map(|c| view.xy(c)).collect();
        image.fill_hull(&corners, GRIPPER_FILL, 0.28, view.rect);
    }
    for (colour, thickness) in [(HALO, 4), (GRIPPER_EDGE, 2)] {
        for b in boxes {
            let corners = box_corners(b);
            for [i, j] in BOX_EDGES {
                image.line(view.xy(&corners[i]), view.xy(&corners[j]), colour, thickness, 1.0, view.rect);
            }
        }
    }
}

/// The approach: an arrow from [`ARROW`] back along it to the grasp centre, or a ring where
/// it points at the viewer.
fn draw_approach(image: &mut Image, view: &View, grasp: &Grasp) {
    let centre = grasp.pose * Point3::origin();
    let from = centre - grasp.approach() * ARROW;
    let (a, b) = (view.xy(&from), view.xy(&centre));
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let length = (dx * dx + dy * dy).sqrt();
    for (colour, thickness) in [(HALO, 6), (APPROACH, 3)] {
        if length < 14.0 {
            for k in 0..48 {
                let t = k as f64 / 48.0 * std::f64::consts::TAU;
                let p = [b[0] + 9.0 * t.cos(), b[1] + 9.0 * t.sin()];
                image.line(p, p, colour, thickness, 1.0, view.rect);
            }
            image.line(b, b, colour, thickness + 2, 1.0, view.rect);
            continue;
        }
        image.line(a, b, colour, thickness, 1.0, view.rect);
        let (ux, uy) = (dx / length, dy / length);
        for side in [-1.0, 1.0] {
            let (c, s) = (0.45f64.cos(), side * 0.45f64.sin());
            let back = [b[0] - 16.0 * (ux * c - uy * s), b[1] - 16.0 * (uy * c + ux * s)];
            image.line(b, back, colour, thickness, 1.0, view.rect);
        }
    }
}

/// The picture drawn at `size`: caption on top, the two views, a legend at the bottom; also
/// the rectangle of the views (for the thumbnail).
fn draw(path: &Path, picture: &GraspPicture, size: [u32; 2]) -> Result<(Image, [i64; 4]), PictureError> {
    let [width, height] = size;
    if !(MIN_WIDTH..=MAX_SIDE).contains(&width) || !(MIN_HEIGHT..=MAX_SIDE).contains(&height) {
        return Err(PictureError::BadSize { path: path.into(), width, height });
    }
    // Labels or normals that do not match the points are left out, not trusted.
    let stripped;
    let cloud = if picture.cloud.channels_consistent() {
        &picture.cloud
    } else {
        stripped = PointCloud::from_points(picture.cloud.points.clone());
        &stripped
    };
    let extent: Vec<Vector3<f64>> = cloud
        .points
        .iter()
        .filter(|p| p.iter().all(|c| c.is_finite()))
        .map(|p| p.coords.cast())
        .chain(picture.gripper.iter().flat_map(box_corners).map(|p| p.coords))
        .chain(picture.grasp.iter().map(|g| (g.pose * Point3::origin() - g.approach() * ARROW).coords))
        .collect();
    if extent.len() == picture.gripper.len() * 8 + usize::from(picture.grasp.is_some()) {
        return Err(PictureError::EmptyCloud { path: path.into() });
    }
    let mut image = Image { width, height, rgb: vec![PAPER; (width * height) as usize] };
    let (w, h) = (width as i64, height as i64);

    // Caption: a verdict bar, the title large, the rest wrapped.
    let mut lines: Vec<(String, i64, [u8; 3])> = Vec::new();
    for (k, line) in picture.caption.iter().enumerate() {
        let (scale, colour) = match k {
            0 => (3, INK),
            1 => (2, INK),
            _ => (2, MUTED),
        };
        for part in wrap(line, w - 3 * PAD, scale) {
            lines.push((part, scale, colour));
        }
    }
    let caption_h = PAD + lines.iter().map(|(_, s, _)| text_height(*s) + 8).sum::<i64>() + PAD / 2;
    image.fill([0, 0, w, caption_h], CAPTION_PAPER);
    image.fill([0, 0, 8, caption_h], verdict_colour(picture.verdict));
    let mut y = PAD;
    for (text, scale, colour) in &lines {
        image.text(2 * PAD, y, text, *scale, *colour);
        y += text_height(*scale) + 8;
    }
    image.fill([0, caption_h - 1, w, caption_h], RULE);

    // Legend.
    let legend_h = text_height(2) + 2 * PAD;
    let legend_y = h - legend_h;
    image.fill([0, legend_y, w, h], CAPTION_PAPER);
    image.fill([0, legend_y, w, legend_y + 1], RULE);
    let points_key = if cloud.labels.is_some() {
        "points: a colour per object, bin and table grey"
    } else {
        "points: height, blue low to red high"
    };
    let mut x = 2 * PAD;
    let ty = legend_y + PAD;
    let mut key = |image: &mut Image, swatch: Option<([u8; 3], f64)>, text: &str| {
        if let Some((colour, alpha)) = swatch {
            image.line([x as f64, (ty + 7) as f64], [(x + 26) as f64, (ty + 7) as f64], colour, 4, alpha, [0, 0, w, h]);
            x += 34;
        }
        image.text(x, ty, text, 2, MUTED);
        x += text_width(text, 2) + 28;
    };
    key(&mut image, None, points_key);
    key(&mut image, Some((GRIPPER_EDGE, 1.0)), "2F-85, open");
    key(&mut image, Some((APPROACH, 1.0)), "approach");
    key(&mut image, Some((FAINT, 0.45)), "other candidates");

    // The views.
    let views_rect = [0, caption_h, w, legend_y];
    let mid = w / 2;
    let top = Rotation3::identity();
    let oblique = Rotation3::from_axis_angle(&Vector3::x_axis(), -std::f64::consts::FRAC_PI_4)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), -std::f64::consts::FRAC_PI_6);
    let views = [
        ("top view", View::new([0, caption_h + 1, mid, legend_y], top, &extent)),
        ("oblique view", View::new([mid + 1, caption_h + 1, w, legend_y], oblique, &extent)),
    ];
    let colours = base_colours(cloud);
    for (name, view) in &views {
        draw_points(&mut image, view, cloud, &colours);
        for g in &picture.faint {
            for [a, b] in gripper_segments(g) {
                image.line(view.xy(&a), view.xy(&b), FAINT, 2, 0.45, view.rect);
            }
        }
        draw_gripper(&mut image, view, &picture.gripper);
        if let Some(g) = &picture.grasp {
            draw_approach(&mut image, view, g);
        }
        image.text(view.rect[0] + PAD, view.rect[1] + PAD / 2, name, 2, MUTED);
    }
    image.fill([mid, caption_h, mid + 1, legend_y], RULE);
    Ok((image, views_rect))
}

/// The views' rectangle shrunk [`THUMBNAIL_SHRINK`] times (each pixel the mean of its block).
fn thumbnail(image: &Image, [x0, y0, x1, y1]: [i64; 4]) -> Image {
    let f = THUMBNAIL_SHRINK as i64;
    let (w, h) = (((x1 - x0) / f).max(1) as u32, ((y1 - y0) / f).max(1) as u32);
    let mut rgb = Vec::with_capacity((w * h) as usize);
    for ty in 0..h as i64 {
        for tx in 0..w as i64 {
            let mut sum = [0u32; 3];
            for y in y0 + ty * f..y0 + (ty + 1) * f {
                for x in x0 + tx * f..x0 + (tx + 1) * f {
                    let c = image.rgb[(y * image.width as i64 + x) as usize];
                    (0..3).for_each(|k| sum[k] += u32::from(c[k]));
                }
            }
            rgb.push(sum.map(|s| (s / (f * f) as u32) as u8));
        }
    }
    Image { width: w, height: h, rgb }
}

/// Writes `picture` as a `size` PNG at `path`, and its views shrunk at `thumbnail_path`;
/// atomically, like every picture of binpick.
pub fn write_grasp_picture(
    path: &Path,
    thumbnail_path: Option<&Path>,
    picture: &GraspPicture,
    size: [u32; 2],
) -> Result<(), PictureError> {
    let (image, views) = draw(path, picture, size)?;
    crate::atomic_file::write_rgb_png(path, image.width, image.height, &image.rgb.concat())?;
    if let Some(small_path) = thumbnail_path {
        let small = thumbnail(&image, views);
        crate::atomic_file::write_rgb_png(small_path, small.width, small.height, &small.rgb.concat())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Matrix3, UnitQuaternion};

    fn top_down(at: Vector3<f64>) -> Grasp {
        // Approach straight down (x -> -z), closing along y.
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[-Vector3::z(), Vector3::y(), Vector3::x()]));
        Grasp {
            pose: Isometry3::from_parts(at.into(), UnitQuaternion::from_rotation_matrix(&r)),
            width: 0.06,
            height: 0.02,
            depth: 0.02,
            score: 1.0,
            object: None,
        }
    }

    #[test]
    fn gripper_segments_follow_the_grasp_frame() {
        let g = top_down(Vector3::new(0.5, 0.0, 0.1));
        let [left, right, palm, stem] = gripper_segments(&g);
        assert!((left[0] - Point3::new(0.5, -0.03, 0.08)).norm() < 1e-12, "{left:?}");
        assert!((right[1] - Point3::new(0.5, 0.03, 0.12)).norm() < 1e-12, "{right:?}");
        assert!(((palm[1] - palm[0]).norm() - 0.06).abs() < 1e-12);
        assert!(stem[1].z > stem[0].z, "the stem points back up the approach");
    }

    #[test]
    fn the_hull_of_a_square_and_its_inside_point_is_the_square() {
        let hull = convex_hull(&[[0.0, 0.0], [1.0, 0.0], [0.5, 0.5], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(hull.len(), 4, "{hull:?}");
        assert!(!hull.contains(&[0.5, 0.5]));
    }

    fn picture(points: Vec<Point3<f32>>) -> GraspPicture {
        let mut cloud = PointCloud::from_points(points);
        cloud.labels = Some((0..cloud.len() as u32).map(|i| i % 3).collect());
        let grasp = top_down(Vector3::new(0.5, 0.0, 0.05));
        let palm = PlacedBox {
            name: "palm",
            pose: Isometry3::translation(0.5, 0.0, 0.2),
            half: Vector3::new(0.03, 0.045, 0.04),
        };
        GraspPicture {
            cloud,
            gripper: vec![palm],
            grasp: Some(grasp),
            faint: vec![top_down(Vector3::new(0.45, 0.0, 0.05))],
            caption: vec!["scene · attempt 0".into(), "DELIVERED".into()],
            verdict: Verdict::Success,
        }
    }

    #[test]
    fn pictures_and_thumbnails_are_written_and_bad_input_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let (path, small) = (dir.path().join("g.png"), dir.path().join("g.thumb.png"));
        let grid =
            (0..400).map(|i| Point3::new(0.4 + (i % 20) as f32 * 0.01, (i / 20) as f32 * 0.01 - 0.1, 0.0)).collect();
        let p = picture(grid);
        write_grasp_picture(&path, Some(&small), &p, [800, 500]).unwrap();
        let (image, views) = draw(&path, &p, [800, 500]).unwrap();
        let size = |path: &Path| {
            let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
            let info = decoder.read_info().unwrap().info().clone();
            [info.width, info.height]
        };
        assert_eq!(size(&path), [800, 500]);
        assert_eq!(size(&small), [800 / 4, ((views[3] - views[1]) / 4) as u32]);
        assert!(image.rgb.contains(&verdict_colour(Verdict::Success)), "the verdict is shown");
        assert!(image.rgb.iter().any(|c| *c == GRIPPER_EDGE), "the gripper is drawn");
        let nan = picture(vec![Point3::new(f32::NAN, 0.0, 0.0)]);
        assert!(matches!(write_grasp_picture(&path, None, &nan, [800, 500]), Err(PictureError::EmptyCloud { .. })));
        assert!(matches!(write_grasp_picture(&path, None, &p, [100, 500]), Err(PictureError::BadSize { .. })));
    }
}
