//! Line plots as PNG: stacked panels over a shared x axis, one colour per series, vertical
//! marker lines, ticks labelled with a built-in 5x7 bitmap font ([`font`], no font files
//! needed); the campaign report's charts ([`charts`]) on PNG or SVG ([`surface`]).

pub mod charts;
pub mod font;
pub mod surface;

use std::path::{Path, PathBuf};

use crate::robot::timing::{Joints, TimedTrajectory};
use crate::sim::trace::PickTrace;

/// Why a plot or chart could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The asked size is outside what the plotter draws.
    #[error("{path}: plot size {width} x {height} is outside {MIN_SIDE}..={MAX_SIDE} per side")]
    BadSize {
        /// The file that was to be written.
        path: PathBuf,
        /// Width asked for, pixels.
        width: u32,
        /// Height asked for, pixels.
        height: u32,
    },
    /// The file could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
}

const MIN_SIDE: u32 = 200;
const MAX_SIDE: u32 = 8192;
const PAPER: [u8; 3] = [255, 255, 255];
const FRAME: [u8; 3] = [60, 60, 60];
const GRID: [u8; 3] = [228, 228, 228];
const MARKER: [u8; 3] = [150, 150, 150];
const INK: [u8; 3] = [30, 30, 30];
/// Pixel size of one font dot: 5x7 glyphs become 10x14, readable at a glance.
const FONT_SCALE: i64 = 2;
const CHAR_H: i64 = 7 * FONT_SCALE;
const LEFT: i64 = 96;
const RIGHT: i64 = 24;
const TOP: i64 = 44;
const GAP: i64 = 44;
const BOTTOM: i64 = 56;

/// One curve: its colour and its (x, y) points in data units, in x order.
#[derive(Debug, Clone)]
pub struct Series {
    /// Name in the legend.
    pub label: String,
    /// Line colour, RGB.
    pub colour: [u8; 3],
    /// Points `[x, y]` in data units, in x order.
    pub points: Vec<[f64; 2]>,
}

/// One panel: a title drawn inside its top-left corner and its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Title drawn inside the panel's top-left corner.
    pub title: String,
    /// The panel's curves.
    pub series: Vec<Series>,
}

/// A figure of panels stacked top to bottom over one x axis. The legend (labels of the first
/// panel's series) runs along the top; `markers` are x positions drawn as dashed lines.
#[derive(Debug, Clone)]
pub struct Figure {
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Label of the shared x axis.
    pub x_label: String,
    /// x positions drawn as dashed vertical lines.
    pub markers: Vec<f64>,
}

/// Ten well-separated colours (the tableau palette) for series that need one each.
pub fn palette(i: usize) -> [u8; 3] {
    const COLOURS: [[u8; 3]; 10] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [127, 127, 127],
        [188, 189, 34],
        [23, 190, 207],
    ];
    COLOURS[i % COLOURS.len()]
}

struct Canvas {
    width: i64,
    height: i64,
    rgb: Vec<u8>,
}

impl Canvas {
    fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if (0..self.width).contains(&x) && (0..self.height).contains(&y) {
            let i = 3 * (y * self.width + x) as usize;
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }

    fn hline(&mut self, x0: i64, x1: i64, y: i64, c: [u8; 3]) {
        (x0..=x1).for_each(|x| self.set(x, y, c));
    }

    fn vline(&mut self, x: i64, y0: i64, y1: i64, c: [u8; 3], dash: bool) {
        (y0..=y1).filter(|y| !dash || (y / 4) % 2 == 0).for_each(|y| self.set(x, y, c));
    }

    /// A 2-pixel-wide Bresenham line clipped to `clip` (x0, y0, x1, y1).
    fn line(&mut self, a: [i64; 2], b: [i64; 2], c: [u8; 3], clip: [i64; 4]) {
        let (dx, dy) = ((b[0] - a[0]).abs(), -(b[1] - a[1]).abs());
        let (sx, sy) = ((b[0] - a[0]).signum(), (b[1] - a[1]).signum());
        let (mut x, mut y, mut err) = (a[0], a[1], dx + dy);
        loop {
            for (ox, oy) in [(0, 0), (1, 0), (0, 1)] {
                let (px, py) = (x + ox, y + oy);
                if px >= clip[0] && px <= clip[2] && py >= clip[1] && py <= clip[3] {
                    self.set(px, py, c);
                }
            }
            if x == b[0] && y == b[1] {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    fn text(&mut self, x: i64, y: i64, s: &str, c: [u8; 3]) {
        font::draw_text(x, y, s, FONT_SCALE, |px, py| self.set(px, py, c));
    }
}

fn text_width(s: &str) -> i64 {
    font::text_width(s, FONT_SCALE)
}

/// Draws `figure` at `size` (width, height) pixels and writes it so the file appears complete or
/// not at all (temporary file + rename).
pub fn write_figure_png(path: &Path, figure: &Figure, size: [u32; 2]) -> Result<(), PlotError> {
    let [width, height] = size;
    let panels = figure.panels.len().max(1) as i64;
    if !(MIN_SIDE..=MAX_SIDE).contains(&width) || !(MIN_SIDE..=MAX_SIDE).contains(&height) {
        return Err(PlotError::BadSize { path: path.to_path_buf(), width, height });
    }
    let (w, h) = (width as i64, height as i64);
    let mut canvas = Canvas { width: w, height: h, rgb: PAPER.repeat((w * h) as usize) };

    let all = || figure.panels.iter().flat_map(|p| &p.series).flat_map(|s| &s.points);
    let x_range = axis_range(all().map(|p| p[0]).chain(figure.markers.iter().copied()));
    // The x axis is the wider one: it takes more ticks.
    let x_ticks = ticks(x_range, 10.0);
    let panel_h = ((h - TOP - BOTTOM - GAP * (panels - 1)) / panels).max(20);
    let (x0, x1) = (LEFT, w - RIGHT);
    let to_px = |x: f64| x0 + ((x - x_range.0) / (x_range.1 - x_range.0) * (x1 - x0) as f64).round() as i64;

    if let Some(first) = figure.panels.first() {
        let mut x = LEFT;
        for s in &first.series {
            canvas.hline(x, x + 24, TOP / 2, s.colour);
            canvas.hline(x, x + 24, TOP / 2 + 1, s.colour);
            canvas.text(x + 30, TOP / 2 - CHAR_H / 2, &s.label, INK);
            x += 30 + text_width(&s.label) + text_width("  ");
        }
    }

    for (k, panel) in figure.panels.iter().enumerate() {
        let (y0, y1) = (TOP + k as i64 * (panel_h + GAP), TOP + k as i64 * (panel_h + GAP) + panel_h);
        let y_range = axis_range(panel.series.iter().flat_map(|s| &s.points).map(|p| p[1]));
        let to_py = |y: f64| y1 - ((y - y_range.0) / (y_range.1 - y_range.0) * (y1 - y0) as f64).round() as i64;
        for &t in &x_ticks {
            canvas.vline(to_px(t), y0, y1, GRID, false);
        }
        let y_ticks = ticks(y_range, 5.0);
        for &t in &y_ticks {
            let py = to_py(t);
            canvas.hline(x0, x1, py, GRID);
            canvas.hline(x0 - 6, x0, py, FRAME);
            let label = tick_label(t, &y_ticks);
            canvas.text(x0 - 10 - text_width(&label), py - CHAR_H / 2, &label, INK);
        }
        for &m in &figure.markers {
            canvas.vline(to_px(m), y0, y1, MARKER, true);
        }
        for s in &panel.series {
            let px: Vec<[i64; 2]> = s.points.iter().map(|p| [to_px(p[0]), to_py(p[1])]).collect();
            for pair in px.windows(2) {
                canvas.line(pair[0], pair[1], s.colour, [x0, y0, x1, y1]);
            }
        }
        canvas.hline(x0, x1, y0, FRAME);
        canvas.hline(x0, x1, y1, FRAME);
        canvas.vline(x0, y0, y1, FRAME, false);
        canvas.vline(x1, y0, y1, FRAME, false);
        canvas.text(x0 + 8, y0 + 8, &panel.title, INK);
        if k + 1 == figure.panels.len() {
            for &t in &x_ticks {
                let px = to_px(t);
                canvas.vline(px, y1, y1 + 6, FRAME, false);
                let label = tick_label(t, &x_ticks);
                canvas.text(px - text_width(&label) / 2, y1 + 10, &label, INK);
            }
            canvas.text((x0 + x1 - text_width(&figure.x_label)) / 2, y1 + 14 + CHAR_H, &figure.x_label, INK);
        }
    }
    Ok(crate::atomic_file::write_rgb_png(path, width, height, &canvas.rgb)?)
}

/// Data range with 5 % headroom; a flat or empty range is widened so it can be drawn.
fn axis_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)));
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = if hi - lo > 1e-9 { 0.05 * (hi - lo) } else { 1.0 };
    (lo - pad, hi + pad)
}

/// About `count` ticks: the step of 1, 2 or 5 times a power of ten nearest to span / `count`.
fn ticks((lo, hi): (f64, f64), count: f64) -> Vec<f64> {
    let raw = (hi - lo) / count;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .map(|m| m * magnitude)
        .into_iter()
        .min_by(|a, b| (a / raw).ln().abs().total_cmp(&(b / raw).ln().abs()))
        .unwrap_or(magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|i| i as f64 * step).collect()
}

/// As few decimals as tell neighbouring ticks apart.
fn tick_label(value: f64, all: &[f64]) -> String {
    let step = if all.len() > 1 { all[1] - all[0] } else { 1.0 };
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{value:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') { format!("{:.decimals$}", 0.0) } else { s }
}

/// The physics trace of one pick (`sim::trace`): the object's slip (mm) and turn (deg) in the
/// TCP frame above the opening (mm) and the grip's friction used, the phases as marker lines.
pub fn write_trace_png(path: &Path, trace: &PickTrace) -> Result<(), PlotError> {
    let t: Vec<f64> = trace.rows.iter().map(|r| r.t).collect();
    let series = |label: &str, colour: usize, values: Vec<Option<f64>>| Series {
        label: label.to_string(),
        colour: palette(colour),
        points: t.iter().zip(values).filter_map(|(t, v)| v.map(|v| [*t, v])).collect(),
    };
    let slip = series("slip (mm)", 0, trace.rows.iter().map(|r| r.slip.map(|s| s * 1e3)).collect());
    let turn = series("turn (deg)", 1, trace.rows.iter().map(|r| r.turn.map(f64::to_degrees)).collect());
    let opening = series("opening (mm)", 2, trace.rows.iter().map(|r| Some(r.opening * 1e3)).collect());
    let used = series(
        "grip used x100",
        3,
        trace.rows.iter().map(|r| r.grip.as_ref().map(|g| 100.0 * g.utilisation)).collect(),
    );
    let mut markers = Vec::new();
    let mut phases = Vec::new();
    for (i, r) in trace.rows.iter().enumerate() {
        if i == 0 || trace.rows[i - 1].phase != r.phase {
            markers.push(r.t);
            phases.push(format!("{} {:.2}", r.phase.name(), r.t));
        }
    }
    let figure = Figure {
        panels: vec![
            Panel { title: "the object in the TCP frame: slip (mm), turn (deg)".into(), series: vec![slip, turn] },
            Panel { title: "opening (mm, green), grip friction used x100 (red)".into(), series: vec![opening, used] },
        ],
        x_label: format!("t (s); phases from {}", phases.join(", ")),
        markers,
    };
    write_figure_png(path, &figure, [1200, 800])
}

/// Picture size of a trajectory plot.
const TRAJECTORY_PLOT_SIZE: [u32; 2] = [1000, 700];
/// Curve points per joint in a trajectory plot: more than the plot has pixels across.
const TRAJECTORY_PLOT_POINTS: usize = 1500;

/// The plot of a timed trajectory (`binpick plan`'s `trajectory.png`).
pub trait TrajectoryPlot {
    /// Positions (top) and velocities (bottom) of the six joints over time, one colour per
    /// joint, waypoint times dashed.
    fn write_plot_png(&self, path: &Path) -> Result<(), PlotError>;
}

impl TrajectoryPlot for TimedTrajectory {
    fn write_plot_png(&self, path: &Path) -> Result<(), PlotError> {
        let duration = self.duration();
        let mut times: Vec<f64> =
            (0..=TRAJECTORY_PLOT_POINTS).map(|i| duration * i as f64 / TRAJECTORY_PLOT_POINTS as f64).collect();
        times.extend(self.boundary_times());
        times.sort_by(f64::total_cmp);
        let states: Vec<_> = times.iter().map(|&t| self.state_at(t)).collect();
        let panel = |title: &str, pick: fn(&(Joints, Joints, Joints)) -> &Joints| Panel {
            title: title.into(),
            series: (0..6)
                .map(|j| Series {
                    label: format!("J{}", j + 1),
                    colour: palette(j),
                    points: times.iter().zip(&states).map(|(&t, s)| [t, pick(s)[j]]).collect(),
                })
                .collect(),
        };
        let figure = Figure {
            panels: vec![panel("Position [rad]", |s| &s.0), panel("Velocity [rad/s]", |s| &s.1)],
            x_label: "Time [s]  (dashed: waypoints)".into(),
            markers: self.boundary_times().to_vec(),
        };
        write_figure_png(path, &figure, TRAJECTORY_PLOT_SIZE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        let t = ticks((-0.13, 2.9), 5.0);
        assert_eq!(t.first().copied(), Some(0.0));
        assert!(t.iter().all(|v| (-0.13..=2.9).contains(v)), "{t:?}");
        assert_eq!(t, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
        assert_eq!(tick_label(0.5, &[0.0, 0.5, 1.0]), "0.5");
        assert_eq!(tick_label(-1e-17, &[-0.5, 0.0, 0.5]), "0.0");
    }

    #[test]
    fn writes_a_png_of_the_requested_size_and_rejects_bad_sizes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.png");
        let series = Series { label: "J1".into(), colour: palette(0), points: vec![[0.0, 0.0], [1.0, 2.0]] };
        let figure = Figure {
            panels: vec![Panel { title: "Q [RAD]".into(), series: vec![series] }],
            x_label: "T [S]".into(),
            markers: vec![0.5],
        };
        write_figure_png(&path, &figure, [320, 240]).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let info = decoder.read_info().unwrap().info().clone();
        assert_eq!((info.width, info.height), (320, 240));
        assert!(matches!(write_figure_png(&path, &figure, [10, 240]), Err(PlotError::BadSize { width: 10, .. })));
    }
}
