//! Pictures of point clouds: per-point colours (by object label or height) and PNG views.

use crate::geometry::{BACKGROUND, PointCloud};

/// How points are coloured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ColourBy {
    /// By label when the cloud has labels, else by height.
    #[default]
    Auto,
    Label,
    Height,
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
