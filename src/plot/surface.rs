//! Where charts draw: a [`Surface`] in pixels (y down) that is either a raster image, written
//! as PNG, or an SVG document, so one chart's drawing code gives both. Text uses the built-in
//! font's metrics (`font`, scale [`TEXT_SCALE`]) on both, so layouts agree.

use super::font;

/// Font scale of chart text (the 5x7 font at 2 pixels per dot).
pub const TEXT_SCALE: i64 = 2;

/// How text sits on its point: its start, middle or end there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// A drawing target in pixels, x right and y down.
pub trait Surface {
    /// A filled rectangle from (x0, y0) to (x1, y1).
    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, fill: [u8; 3]);
    /// A rectangle's outline, one pixel wide.
    fn frame(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, colour: [u8; 3]) {
        self.line([x0, y0], [x1, y0], colour, 1.0);
        self.line([x1, y0], [x1, y1], colour, 1.0);
        self.line([x1, y1], [x0, y1], colour, 1.0);
        self.line([x0, y1], [x0, y0], colour, 1.0);
    }
    /// A straight line `width` pixels wide.
    fn line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3], width: f64);
    /// One line of text, its top at `y`, placed on `x` by `anchor`; `vertical` turns it a
    /// quarter turn counter-clockwise (reading upwards), `anchor` then placing it along y.
    fn text(&mut self, x: f64, y: f64, text: &str, colour: [u8; 3], anchor: Anchor, vertical: bool);
    /// A filled disc.
    fn dot(&mut self, x: f64, y: f64, radius: f64, colour: [u8; 3]);
}

/// Width of chart text in pixels.
pub fn text_width(text: &str) -> f64 {
    font::text_width(text, TEXT_SCALE) as f64
}

/// Height of a line of chart text in pixels.
pub fn text_height() -> f64 {
    font::text_height(TEXT_SCALE) as f64
}

fn offset(anchor: Anchor, width: f64) -> f64 {
    match anchor {
        Anchor::Start => 0.0,
        Anchor::Middle => width / 2.0,
        Anchor::End => width,
    }
}

/// An RGB image.
pub struct Raster {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Row-major RGB bytes.
    pub rgb: Vec<u8>,
}

impl Raster {
    /// A `width x height` image filled with `paper`.
    pub fn new(width: u32, height: u32, paper: [u8; 3]) -> Self {
        Self { width, height, rgb: paper.repeat(width as usize * height as usize) }
    }

    /// Sets one pixel; outside the image nothing happens.
    pub fn set(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if (0..self.width as i64).contains(&x) && (0..self.height as i64).contains(&y) {
            let i = 3 * (y as usize * self.width as usize + x as usize);
            self.rgb[i..i + 3].copy_from_slice(&c);
        }
    }
}

impl Surface for Raster {
    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, fill: [u8; 3]) {
        let (xa, xb) = (x0.min(x1).round() as i64, x0.max(x1).round() as i64);
        let (ya, yb) = (y0.min(y1).round() as i64, y0.max(y1).round() as i64);
        for y in ya..yb {
            for x in xa..xb {
                self.set(x, y, fill);
            }
        }
    }

    fn line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3], width: f64) {
        let steps = (b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil().clamp(1.0, 1e5) as i64;
        let brush = width.round().max(1.0) as i64;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            let (x, y) = ((a[0] + (b[0] - a[0]) * t).round() as i64, (a[1] + (b[1] - a[1]) * t).round() as i64);
            for dy in 0..brush {
                for dx in 0..brush {
                    self.set(x + dx - (brush - 1) / 2, y + dy - (brush - 1) / 2, colour);
                }
            }
        }
    }

    fn text(&mut self, x: f64, y: f64, text: &str, colour: [u8; 3], anchor: Anchor, vertical: bool) {
        let shift = offset(anchor, text_width(text)).round() as i64;
        let (x, y) = (x.round() as i64, y.round() as i64);
        if vertical {
            // Drawn as if horizontal from the origin, then turned: (u, v) -> (x + v, y - u).
            font::draw_text(0, 0, text, TEXT_SCALE, |u, v| self.set(x + v, y + shift - u, colour));
        } else {
            font::draw_text(x - shift, y, text, TEXT_SCALE, |px, py| self.set(px, py, colour));
        }
    }

    fn dot(&mut self, x: f64, y: f64, radius: f64, colour: [u8; 3]) {
        let r = radius.ceil() as i64;
        for dy in -r..=r {
            for dx in -r..=r {
                if ((dx * dx + dy * dy) as f64) <= radius * radius + 0.5 {
                    self.set(x.round() as i64 + dx, y.round() as i64 + dy, colour);
                }
            }
        }
    }
}

/// An SVG document being drawn.
pub struct Svg {
    width: u32,
    height: u32,
    body: String,
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// `text` with the characters XML gives meaning to escaped.
pub fn escape_xml(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

impl Svg {
    /// An empty `width x height` drawing on `paper`.
    pub fn new(width: u32, height: u32, paper: [u8; 3]) -> Self {
        let mut svg = Self { width, height, body: String::new() };
        svg.rect(0.0, 0.0, width as f64, height as f64, paper);
        svg
    }

    /// The `<svg>` element, scaling to its container's width.
    pub fn finish(self) -> String {
        // The font size whose monospace advance (0.6 em) matches the bitmap font's.
        let size = font::text_width("M", TEXT_SCALE) as f64 / 0.6;
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" \
             style=\"max-width:100%;height:auto\" font-family=\"DejaVu Sans Mono, Menlo, Consolas, monospace\" \
             font-size=\"{size:.1}\">\n{body}</svg>\n",
            w = self.width,
            h = self.height,
            body = self.body
        )
    }
}

impl Surface for Svg {
    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, fill: [u8; 3]) {
        let (x, y, w, h) = (x0.min(x1), y0.min(y1), (x1 - x0).abs(), (y1 - y0).abs());
        self.body +=
            &format!("<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" fill=\"{}\"/>\n", hex(fill));
    }

    fn line(&mut self, a: [f64; 2], b: [f64; 2], colour: [u8; 3], width: f64) {
        self.body += &format!(
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"{width:.1}\"/>\n",
            a[0],
            a[1],
            b[0],
            b[1],
            hex(colour)
        );
    }

    fn text(&mut self, x: f64, y: f64, text: &str, colour: [u8; 3], anchor: Anchor, vertical: bool) {
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        // Bottom-aligned at the glyphs' baseline: the bitmap font has no descenders below row 7.
        let (tx, ty, turn) = if vertical {
            (x + text_height(), y, format!(" transform=\"rotate(-90 {:.1} {y:.1})\"", x + text_height()))
        } else {
            (x, y + text_height(), String::new())
        };
        self.body += &format!(
            "<text x=\"{tx:.1}\" y=\"{ty:.1}\" fill=\"{}\" text-anchor=\"{anchor}\"{turn}>{}</text>\n",
            hex(colour),
            escape_xml(text)
        );
    }

    fn dot(&mut self, x: f64, y: f64, radius: f64, colour: [u8; 3]) {
        self.body += &format!("<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{radius:.1}\" fill=\"{}\"/>\n", hex(colour));
    }
}
