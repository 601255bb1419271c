//! The campaign report's charts, drawn once on a [`Surface`] (PNG or SVG): rates per group as
//! bars, counts per row as stacked bars, and spreads of values (stage times) on a log axis.

use std::path::Path;

use super::PlotError;
use super::surface::{Anchor, Raster, Surface, Svg, text_height, text_width};

const PAPER: [u8; 3] = [255, 255, 255];
const INK: [u8; 3] = [30, 30, 30];
const FRAME: [u8; 3] = [60, 60, 60];
const GRID: [u8; 3] = [228, 228, 228];
const MUTED: [u8; 3] = [110, 110, 110];
const TOP: f64 = 84.0;
const PAD: f64 = 20.0;

/// Rates in [0, 1], one bar per series in every group (SR and CR per scene).
#[derive(Debug, Clone)]
pub struct RateBars {
    /// Title above the chart.
    pub title: String,
    /// Group names along the x axis (scenes).
    pub groups: Vec<String>,
    /// Series names and colours, drawn in this order within a group.
    pub series: Vec<(String, [u8; 3])>,
    /// `values[group][series]`.
    pub values: Vec<Vec<f64>>,
}

/// Counts per row split into categories, as stacked horizontal bars of shares (how attempts
/// ended, per predictor).
#[derive(Debug, Clone)]
pub struct StackedCounts {
    /// Title above the chart.
    pub title: String,
    /// Row names, top to bottom.
    pub rows: Vec<String>,
    /// Category names and colours, stacked left to right.
    pub categories: Vec<(String, [u8; 3])>,
    /// `counts[row][category]`.
    pub counts: Vec<Vec<u32>>,
}

/// Positive values per row on a log axis: every value as a dot, the quartiles as a box, the
/// median as a bar, the range as whiskers (stage times).
#[derive(Debug, Clone)]
pub struct Spreads {
    /// Title above the chart.
    pub title: String,
    /// Row names, top to bottom.
    pub rows: Vec<String>,
    /// `values[row]`; values that are not positive and finite are left out.
    pub values: Vec<Vec<f64>>,
    /// Colour of the dots and boxes, RGB.
    pub colour: [u8; 3],
}

/// One of the charts.
#[derive(Debug, Clone)]
pub enum Chart {
    /// Rates per group as bars.
    Rates(RateBars),
    /// Counts per row as stacked shares.
    Stacked(StackedCounts),
    /// Spreads of values per row on a log axis.
    Spreads(Spreads),
}

impl Chart {
    /// The chart's size in pixels: what its content needs.
    pub fn size(&self) -> [u32; 2] {
        match self {
            Chart::Rates(c) => c.layout().size,
            Chart::Stacked(c) => c.size(),
            Chart::Spreads(c) => c.size(),
        }
    }

    /// Draws the chart on `surface`, which is [`Chart::size`] large.
    pub fn draw(&self, surface: &mut dyn Surface) {
        match self {
            Chart::Rates(c) => c.draw(surface),
            Chart::Stacked(c) => c.draw(surface),
            Chart::Spreads(c) => c.draw(surface),
        }
    }

    /// The chart as an SVG element.
    pub fn to_svg(&self) -> String {
        let [w, h] = self.size();
        let mut svg = Svg::new(w, h, PAPER);
        self.draw(&mut svg);
        svg.finish()
    }

    /// Writes the chart as a PNG (atomically, like every picture).
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let [w, h] = self.size();
        let mut raster = Raster::new(w, h, PAPER);
        self.draw(&mut raster);
        Ok(crate::atomic_file::write_rgb_png(path, w, h, &raster.rgb)?)
    }
}

/// The title, and a legend of coloured swatches beneath it (wrapped to `width`).
fn heading(s: &mut dyn Surface, title: &str, legend: &[(String, [u8; 3])], width: f64) {
    s.text(PAD, 14.0, title, INK, Anchor::Start, false);
    let (mut x, mut y) = (PAD, 48.0);
    for (label, colour) in legend {
        let w = 22.0 + text_width(label) + 24.0;
        if x + w > width - PAD && x > PAD {
            (x, y) = (PAD, y + 24.0);
        }
        s.rect(x, y, x + 16.0, y + 14.0, *colour);
        s.text(x + 22.0, y, label, INK, Anchor::Start, false);
        x += w;
    }
}

struct RateLayout {
    size: [u32; 2],
    left: f64,
    plot: [f64; 2],
    group_width: f64,
    bar: f64,
    vertical_labels: bool,
    value_labels: bool,
}

impl RateBars {
    /// The plot's top: below the legend, with room for the value labels over full bars.
    const TOP: f64 = TOP + 24.0;

    fn layout(&self) -> RateLayout {
        let n = self.series.len().max(1) as f64;
        let value_labels = self.groups.len() <= 16;
        let bar = if value_labels { 40.0 } else { 16.0 };
        let longest = self.groups.iter().map(|g| text_width(g)).fold(0.0, f64::max);
        let bars = n * bar + 16.0;
        let vertical_labels = longest + 12.0 > bars.max(80.0);
        let group_width = if vertical_labels { bars } else { bars.max(longest + 12.0) };
        let left = 80.0;
        let plot_width = group_width * self.groups.len().max(1) as f64;
        let width = (left + plot_width + PAD).max(640.0);
        let plot_height = 300.0;
        let below = if vertical_labels { longest + 16.0 } else { 2.0 * text_height() + 10.0 };
        let height = Self::TOP + plot_height + below + PAD;
        RateLayout {
            size: [width.ceil() as u32, height.ceil() as u32],
            left,
            plot: [plot_width, plot_height],
            group_width,
            bar,
            vertical_labels,
            value_labels,
        }
    }

    fn draw(&self, s: &mut dyn Surface) {
        let l = self.layout();
        heading(s, &self.title, &self.series, l.size[0] as f64);
        let (x0, y0) = (l.left, Self::TOP);
        let (x1, y1) = (x0 + l.plot[0], y0 + l.plot[1]);
        let to_y = |v: f64| y1 - v.clamp(0.0, 1.0) * l.plot[1];
        for tick in 0..=5 {
            let v = tick as f64 / 5.0;
            s.line([x0, to_y(v)], [x1, to_y(v)], GRID, 1.0);
            s.text(x0 - 8.0, to_y(v) - text_height() / 2.0, &format!("{:.0} %", v * 100.0), INK, Anchor::End, false);
        }
        for (g, (label, values)) in self.groups.iter().zip(&self.values).enumerate() {
            let start = x0 + g as f64 * l.group_width + 8.0;
            for (k, (&v, (_, colour))) in values.iter().zip(&self.series).enumerate() {
                let bx = start + k as f64 * l.bar;
                if v.is_finite() {
                    s.rect(bx + 2.0, to_y(v), bx + l.bar - 2.0, y1, *colour);
                    if l.value_labels {
                        let y = to_y(v) - text_height() - 4.0;
                        s.text(bx + l.bar / 2.0, y, &format!("{:.0}", v * 100.0), INK, Anchor::Middle, false);
                    }
                }
            }
            let centre = x0 + (g as f64 + 0.5) * l.group_width;
            if l.vertical_labels {
                s.text(centre - text_height() / 2.0, y1 + 8.0, label, INK, Anchor::End, true);
            } else {
                s.text(centre, y1 + 8.0, label, INK, Anchor::Middle, false);
            }
        }
        s.line([x0, y1], [x1, y1], FRAME, 1.0);
        s.line([x0, y0], [x0, y1], FRAME, 1.0);
    }
}

impl StackedCounts {
    const ROW: f64 = 34.0;
    const GAP: f64 = 18.0;
    const WIDTH: f64 = 1000.0;

    fn left(&self) -> f64 {
        PAD + self.rows.iter().map(|r| text_width(r)).fold(0.0, f64::max) + 12.0
    }

    fn legend_rows(&self) -> f64 {
        let mut x = PAD;
        let mut rows = 1.0;
        for (label, _) in &self.categories {
            let w = 22.0 + text_width(label) + 24.0;
            if x + w > Self::WIDTH - PAD && x > PAD {
                (x, rows) = (PAD, rows + 1.0);
            }
            x += w;
        }
        rows
    }

    fn top(&self) -> f64 {
        TOP + 24.0 * (self.legend_rows() - 1.0)
    }

    fn size(&self) -> [u32; 2] {
        let rows = self.rows.len().max(1) as f64;
        let height = self.top() + rows * (Self::ROW + Self::GAP) + 2.0 * text_height() + PAD;
        [Self::WIDTH as u32, height.ceil() as u32]
    }

    fn draw(&self, s: &mut dyn Surface) {
        heading(s, &self.title, &self.categories, Self::WIDTH);
        let right = 110.0;
        let (x0, x1) = (self.left(), Self::WIDTH - right);
        let top = self.top();
        let bottom = top + self.rows.len().max(1) as f64 * (Self::ROW + Self::GAP);
        for tick in 0..=4 {
            let x = x0 + (x1 - x0) * tick as f64 / 4.0;
            s.line([x, top - 6.0], [x, bottom - Self::GAP + 6.0], GRID, 1.0);
            s.text(x, bottom - Self::GAP + 12.0, &format!("{} %", tick * 25), MUTED, Anchor::Middle, false);
        }
        for (r, (label, counts)) in self.rows.iter().zip(&self.counts).enumerate() {
            let y = top + r as f64 * (Self::ROW + Self::GAP);
            let total: u32 = counts.iter().sum();
            s.text(x0 - 10.0, y + (Self::ROW - text_height()) / 2.0, label, INK, Anchor::End, false);
            s.text(
                x1 + 10.0,
                y + (Self::ROW - text_height()) / 2.0,
                &format!("n = {total}"),
                INK,
                Anchor::Start,
                false,
            );
            let mut x = x0;
            for (&n, (_, colour)) in counts.iter().zip(&self.categories) {
                if n == 0 || total == 0 {
                    continue;
                }
                let w = (x1 - x0) * f64::from(n) / f64::from(total);
                s.rect(x, y, x + w, y + Self::ROW, *colour);
                let text = n.to_string();
                if text_width(&text) + 6.0 <= w {
                    let ink = if luminance(*colour) > 140.0 { INK } else { PAPER };
                    s.text(x + w / 2.0, y + (Self::ROW - text_height()) / 2.0, &text, ink, Anchor::Middle, false);
                }
                x += w;
            }
        }
    }
}

fn luminance([r, g, b]: [u8; 3]) -> f64 {
    0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b)
}

/// The `q` quantile (0..=1) of sorted values, interpolated.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let at = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (i, f) = (at.floor() as usize, at.fract());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + (next - sorted[i]) * f
}

/// A duration in seconds as people read it: ms below a second.
pub fn seconds_label(s: f64) -> String {
    if s >= 1.0 {
        format!("{s:.3} s").replace(".000 s", " s")
    } else if s >= 1e-3 {
        format!("{:.1} ms", s * 1e3).replace(".0 ms", " ms")
    } else {
        format!("{:.0} us", s * 1e6)
    }
}

impl Spreads {
    const ROW: f64 = 44.0;
    const WIDTH: f64 = 1000.0;
    const RIGHT: f64 = 190.0;

    fn left(&self) -> f64 {
        PAD + self.rows.iter().map(|r| text_width(r)).fold(0.0, f64::max) + 14.0
    }

    fn sorted(&self) -> Vec<Vec<f64>> {
        self.values
            .iter()
            .map(|v| {
                let mut v: Vec<f64> = v.iter().copied().filter(|x| x.is_finite() && *x > 0.0).collect();
                v.sort_by(f64::total_cmp);
                v
            })
            .collect()
    }

    /// Decades spanned: 10^lo to 10^hi.
    fn decades(sorted: &[Vec<f64>]) -> (i32, i32) {
        let all = || sorted.iter().flatten().copied();
        let lo = all().fold(f64::INFINITY, f64::min);
        let hi = all().fold(f64::NEG_INFINITY, f64::max);
        if lo > hi {
            return (-3, 1);
        }
        let (lo, hi) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (lo, hi.max(lo + 1))
    }

    fn size(&self) -> [u32; 2] {
        let height = TOP + self.rows.len().max(1) as f64 * Self::ROW + 2.0 * text_height() + PAD;
        [Self::WIDTH as u32, height.ceil() as u32]
    }

    fn draw(&self, s: &mut dyn Surface) {
        heading(s, &self.title, &[], Self::WIDTH);
        s.text(
            PAD,
            48.0,
            "dots: attempts; box: middle half; bar: median; whiskers: range",
            MUTED,
            Anchor::Start,
            false,
        );
        let sorted = self.sorted();
        let (lo, hi) = Self::decades(&sorted);
        let (x0, x1) = (self.left(), Self::WIDTH - Self::RIGHT);
        let to_x = |v: f64| x0 + (v.log10() - f64::from(lo)) / f64::from(hi - lo) * (x1 - x0);
        let (top, bottom) = (TOP, TOP + self.rows.len().max(1) as f64 * Self::ROW);
        for d in lo..=hi {
            let x = to_x(10f64.powi(d));
            s.line([x, top], [x, bottom], GRID, 1.0);
            s.text(x, bottom + 8.0, &seconds_label(10f64.powi(d)), MUTED, Anchor::Middle, false);
        }
        for (r, (label, values)) in self.rows.iter().zip(&sorted).enumerate() {
            let mid = top + (r as f64 + 0.5) * Self::ROW;
            s.text(x0 - 10.0, mid - text_height() / 2.0, label, INK, Anchor::End, false);
            if values.is_empty() {
                s.text(x0 + 8.0, mid - text_height() / 2.0, "not run", MUTED, Anchor::Start, false);
                continue;
            }
            let (q1, median, q3) = (quantile(values, 0.25), quantile(values, 0.5), quantile(values, 0.75));
            let (first, last) = (values[0], values[values.len() - 1]);
            s.line([to_x(first), mid], [to_x(last), mid], FRAME, 1.0);
            for v in [first, last] {
                s.line([to_x(v), mid - 6.0], [to_x(v), mid + 6.0], FRAME, 1.0);
            }
            s.rect(to_x(q1), mid - 12.0, to_x(q3).max(to_x(q1) + 2.0), mid + 12.0, tint(self.colour, 0.35));
            s.frame(to_x(q1), mid - 12.0, to_x(q3).max(to_x(q1) + 2.0), mid + 12.0, FRAME);
            for (i, &v) in values.iter().enumerate() {
                // A fixed spread across the row so equal values stay countable.
                let jitter = ((i as f64 * 0.618_034).fract() - 0.5) * 16.0;
                s.dot(to_x(v), mid + jitter, 2.5, self.colour);
            }
            s.line([to_x(median), mid - 14.0], [to_x(median), mid + 14.0], INK, 3.0);
            let note = format!("median {}", seconds_label(median));
            s.text(x1 + 12.0, mid - text_height() / 2.0, &note, INK, Anchor::Start, false);
        }
        s.frame(x0, top, x1, bottom, FRAME);
    }
}

/// `colour` mixed toward white, keeping `amount` of it.
fn tint(colour: [u8; 3], amount: f64) -> [u8; 3] {
    colour.map(|c| (255.0 - (255.0 - f64::from(c)) * amount).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rates(groups: usize) -> Chart {
        Chart::Rates(RateBars {
            title: "SR and CR".into(),
            groups: (0..groups).map(|g| format!("scene-{g:03}")).collect(),
            series: vec![("SR".into(), [31, 119, 180]), ("CR".into(), [255, 127, 14])],
            values: (0..groups).map(|g| vec![g as f64 / groups as f64, 1.0]).collect(),
        })
    }

    #[test]
    fn charts_size_to_their_content_and_draw_the_same_on_png_and_svg() {
        let few = rates(4).size();
        let many = rates(30).size();
        assert!(many[0] > few[0], "more groups, a wider chart: {few:?} {many:?}");
        let svg = rates(4).to_svg();
        assert_eq!(svg.matches("<text").count(), 6 + 4 * 2 + 4 + 2 + 1, "ticks, values, groups, legend, title");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.png");
        rates(30).write_png(&path).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let info = decoder.read_info().unwrap().info().clone();
        assert_eq!([info.width, info.height], many);
    }

    #[test]
    fn spreads_take_quantiles_and_skip_what_did_not_run() {
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0, 5.0], 0.5), 3.0);
        assert_eq!(quantile(&[1.0, 2.0], 0.25), 1.25);
        assert!(quantile(&[], 0.5).is_nan());
        let chart = Spreads {
            title: "stage times".into(),
            rows: vec!["scan".into(), "plan".into()],
            values: vec![vec![0.2, 0.1, 0.3], vec![0.0, 0.0]],
            colour: [31, 119, 180],
        };
        assert_eq!(Spreads::decades(&chart.sorted()), (-1, 0));
        let svg = Chart::Spreads(chart).to_svg();
        assert!(svg.contains("median 200 ms") && svg.contains("not run"), "{svg}");
        assert_eq!(seconds_label(2.5), "2.500 s");
        assert_eq!(seconds_label(0.0412), "41.2 ms");
    }
}
