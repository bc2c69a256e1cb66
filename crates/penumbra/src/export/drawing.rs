//! One description of a flat drawing, written as SVG or PNG: the figures
//! of a receiver's mesh and interpolant (paper Figs. 10, 13-15) are built
//! once as a [`Drawing`] and handed to either backend, so the two files
//! show the same thing.
//!
//! The SVG backend writes `<path>` (fills and outlines), `<line>` and
//! `<text>` elements, each with a `class` naming what it shows. The PNG
//! backend rasterises the same items itself (even-odd scanline fills on a
//! 2 x 2 supersampled canvas, lines as filled quadrilaterals, then a box
//! filter down to one sample per pixel) and draws the text with plotters'
//! bitmap backend and the bundled DejaVu Sans; no SVG renderer is involved.
//!
//! ```
//! use penumbra::export::drawing::{Drawing, Item, Rgb, Stroke};
//! let mut d = Drawing::new([0.0, 0.0, 40.0, 30.0], "a square");
//! d.items.push(Item::Fill {
//!     class: "face",
//!     rings: vec![vec![[5.0, 5.0], [25.0, 5.0], [25.0, 25.0], [5.0, 25.0]]],
//!     colour: Rgb([200, 0, 0]),
//! });
//! d.items.push(Item::Line {
//!     class: "edge",
//!     from: [0.0, 28.0],
//!     to: [40.0, 28.0],
//!     stroke: Stroke::solid(Rgb([0, 0, 0]), 1.0),
//! });
//! let svg = d.svg();
//! assert_eq!(svg.matches("class=\"face\"").count(), 1);
//! let png = image::load_from_memory(&d.png().unwrap()).unwrap().to_rgb8();
//! assert_eq!(png.dimensions(), (40, 30));
//! assert_eq!(png.get_pixel(15, 15).0, [200, 0, 0]);
//! assert_eq!(png.get_pixel(35, 15).0, [255, 255, 255]);
//! ```

use std::fmt::Write as _;

/// Samples per pixel along each axis of the PNG backend's canvas.
const SUPERSAMPLE: usize = 2;

/// Height of a line of text, in drawing units (pixels at scale 1).
pub const TEXT_LINE: f64 = 18.0;

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    /// `#rrggbb`.
    pub fn hex(self) -> String {
        let [r, g, b] = self.0;
        format!("#{r:02x}{g:02x}{b:02x}")
    }
}

/// How a line is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub colour: Rgb,
    /// Width, in drawing units.
    pub width: f64,
    /// Dash and gap lengths (drawing units); solid if `None`.
    pub dash: Option<[f64; 2]>,
    /// Opacity in (0, 1].
    pub opacity: f64,
    /// Whether the ends are extended by half the width (SVG's square caps),
    /// so polylines drawn as segments join without notches.
    pub caps: bool,
}

impl Stroke {
    /// A solid, opaque line with square caps.
    pub fn solid(colour: Rgb, width: f64) -> Stroke {
        Stroke {
            colour,
            width,
            dash: None,
            opacity: 1.0,
            caps: true,
        }
    }

    /// A dashed, opaque line.
    pub fn dashed(colour: Rgb, width: f64, dash: [f64; 2]) -> Stroke {
        Stroke {
            dash: Some(dash),
            caps: false,
            ..Stroke::solid(colour, width)
        }
    }

    /// The same line at `opacity`.
    pub fn faint(self, opacity: f64) -> Stroke {
        Stroke { opacity, ..self }
    }
}

/// One thing drawn. Coordinates are drawing units, y pointing down.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A region filled by the even-odd rule over its rings (outer boundary
    /// and holes).
    Fill {
        /// What it shows (the SVG `class`).
        class: &'static str,
        /// Its rings, each closed implicitly.
        rings: Vec<Vec<[f64; 2]>>,
        /// Fill colour.
        colour: Rgb,
    },
    /// A segment.
    Line {
        /// What it shows (the SVG `class`).
        class: &'static str,
        /// One end.
        from: [f64; 2],
        /// The other end.
        to: [f64; 2],
        /// How it is drawn.
        stroke: Stroke,
    },
    /// Closed rings drawn as lines, not filled.
    Outline {
        /// What it shows (the SVG `class`).
        class: &'static str,
        /// The rings.
        rings: Vec<Vec<[f64; 2]>>,
        /// How they are drawn.
        stroke: Stroke,
    },
    /// A line of black text, never clipped.
    Text {
        /// The top left corner of its box.
        at: [f64; 2],
        /// Font size (the height of a line, about).
        size: f64,
        /// The text.
        text: String,
    },
}

/// A drawing: the part of the plane shown, a title, items drawn in order
/// over a white background (text last, in the PNG).
#[derive(Clone, Debug, PartialEq)]
pub struct Drawing {
    /// The part of the plane shown: left, top, width, height. At scale 1
    /// a drawing unit is a pixel of the PNG.
    pub view: [f64; 4],
    /// The rectangle (left, top, width, height) that every item but text
    /// is clipped to, if any (a detail view).
    pub clip: Option<[f64; 4]>,
    /// The SVG `<title>`.
    pub title: String,
    /// The items, in drawing order.
    pub items: Vec<Item>,
}

/// Bounding box (min x, min y, max x, max y) of points.
fn bounds<'a>(points: impl Iterator<Item = &'a [f64; 2]>) -> [f64; 4] {
    points.fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

/// The SVG path data of closed rings.
fn path_data(rings: &[Vec<[f64; 2]>]) -> String {
    let mut d = String::new();
    for ring in rings {
        for (k, [x, y]) in ring.iter().enumerate() {
            let _ = write!(d, "{}{x:.3},{y:.3} ", if k == 0 { "M" } else { "L" });
        }
        d.push_str("Z ");
    }
    d
}

/// The SVG attributes of a stroke.
fn stroke_attributes(s: &Stroke) -> String {
    let mut a = format!("stroke=\"{}\" stroke-width=\"{}\"", s.colour.hex(), s.width);
    match s.dash {
        Some([on, off]) => {
            let _ = write!(a, " stroke-dasharray=\"{on} {off}\"");
        }
        None => a.push_str(" stroke-dasharray=\"none\""),
    }
    if s.opacity < 1.0 {
        let _ = write!(a, " stroke-opacity=\"{}\"", s.opacity);
    }
    a.push_str(if s.caps {
        " stroke-linecap=\"square\""
    } else {
        " stroke-linecap=\"butt\""
    });
    a
}

/// XML text with `&`, `<` and `>` escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Drawing {
    /// An empty drawing of `view` (left, top, width, height).
    pub fn new(view: [f64; 4], title: impl Into<String>) -> Drawing {
        Drawing {
            view,
            clip: None,
            title: title.into(),
            items: Vec::new(),
        }
    }

    /// The size of the PNG in pixels (the view's, rounded, at least 1).
    pub fn pixel_size(&self) -> (u32, u32) {
        let px = |x: f64| x.round().clamp(1.0, 16384.0) as u32;
        (px(self.view[2]), px(self.view[3]))
    }

    /// Whether an item with bounding box `b` can show: it meets the clip
    /// rectangle, or the view without one.
    fn shows(&self, b: [f64; 4]) -> bool {
        let [x, y, w, h] = self.clip.unwrap_or(self.view);
        b[0] <= x + w && b[2] >= x && b[1] <= y + h && b[3] >= y
    }

    /// The bounding box of a geometric item (text: none, always shown).
    fn item_bounds(item: &Item) -> Option<[f64; 4]> {
        match item {
            Item::Fill { rings, .. } => Some(bounds(rings.iter().flatten())),
            Item::Outline { rings, stroke, .. } => {
                let b = bounds(rings.iter().flatten());
                let r = stroke.width;
                Some([b[0] - r, b[1] - r, b[2] + r, b[3] + r])
            }
            Item::Line {
                from, to, stroke, ..
            } => {
                let b = bounds([from, to].into_iter());
                let r = stroke.width;
                Some([b[0] - r, b[1] - r, b[2] + r, b[3] + r])
            }
            Item::Text { .. } => None,
        }
    }

    /// The drawing as SVG text. Items wholly outside the clip rectangle
    /// (or the view) are left out.
    pub fn svg(&self) -> String {
        let [x, y, w, h] = self.view;
        let (pw, ph) = self.pixel_size();
        let mut out = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{x} {y} {w} {h}\" width=\"{pw}\" height=\"{ph}\">\n<title>{}</title>\n<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n",
            escape(&self.title)
        );
        if let Some([cx, cy, cw, ch]) = self.clip {
            let _ = writeln!(
                out,
                "<clipPath id=\"detail\"><rect x=\"{cx}\" y=\"{cy}\" width=\"{cw}\" height=\"{ch}\"/></clipPath>\n<g clip-path=\"url(#detail)\">"
            );
        }
        let mut texts = String::new();
        for item in &self.items {
            if Self::item_bounds(item).is_some_and(|b| !self.shows(b)) {
                continue;
            }
            let _ = match item {
                Item::Fill {
                    class,
                    rings,
                    colour,
                } => writeln!(
                    out,
                    "<path class=\"{class}\" d=\"{}\" fill=\"{}\" fill-rule=\"evenodd\"/>",
                    path_data(rings),
                    colour.hex()
                ),
                Item::Line {
                    class,
                    from: [x1, y1],
                    to: [x2, y2],
                    stroke,
                } => writeln!(
                    out,
                    "<line class=\"{class}\" x1=\"{x1:.3}\" y1=\"{y1:.3}\" x2=\"{x2:.3}\" y2=\"{y2:.3}\" {}/>",
                    stroke_attributes(stroke)
                ),
                Item::Outline {
                    class,
                    rings,
                    stroke,
                } => writeln!(
                    out,
                    "<path class=\"{class}\" d=\"{}\" fill=\"none\" stroke-linejoin=\"round\" {}/>",
                    path_data(rings),
                    stroke_attributes(stroke)
                ),
                Item::Text {
                    at: [x, y],
                    size,
                    text,
                } => writeln!(
                    texts,
                    // The baseline sits about four fifths of the size below the top.
                    "<text class=\"legend\" x=\"{x:.1}\" y=\"{:.1}\" font-family=\"DejaVu Sans, sans-serif\" font-size=\"{size}\">{}</text>",
                    y + 0.8 * size,
                    escape(text)
                ),
            };
        }
        if self.clip.is_some() {
            out.push_str("</g>\n");
        }
        out.push_str(&texts);
        out.push_str("</svg>\n");
        out
    }

    /// The drawing as PNG bytes, one pixel per drawing unit
    /// ([`Drawing::pixel_size`]).
    pub fn png(&self) -> Result<Vec<u8>, String> {
        let (w, h) = self.pixel_size();
        let mut canvas = Canvas::new(w as usize * SUPERSAMPLE, h as usize * SUPERSAMPLE);
        let s = SUPERSAMPLE as f64;
        let to_canvas = |[x, y]: [f64; 2]| [(x - self.view[0]) * s, (y - self.view[1]) * s];
        canvas.clip = match self.clip {
            Some([x, y, cw, ch]) => {
                let [x0, y0] = to_canvas([x, y]);
                [x0, y0, x0 + cw * s, y0 + ch * s]
            }
            None => [0.0, 0.0, canvas.width as f64, canvas.height as f64],
        };
        let mut texts = Vec::new();
        for item in &self.items {
            if Self::item_bounds(item).is_some_and(|b| !self.shows(b)) {
                continue;
            }
            match item {
                Item::Fill { rings, colour, .. } => {
                    let rings: Vec<Vec<[f64; 2]>> = rings
                        .iter()
                        .map(|r| r.iter().copied().map(to_canvas).collect())
                        .collect();
                    canvas.fill(&rings, *colour, 1.0);
                }
                Item::Line {
                    from, to, stroke, ..
                } => canvas.line(to_canvas(*from), to_canvas(*to), stroke, s),
                Item::Outline { rings, stroke, .. } => {
                    for ring in rings {
                        for (k, &a) in ring.iter().enumerate() {
                            let b = ring[(k + 1) % ring.len()];
                            canvas.line(to_canvas(a), to_canvas(b), stroke, s);
                        }
                    }
                }
                Item::Text { at, size, text } => texts.push((*at, *size, text)),
            }
        }
        let mut img = canvas.downsample(SUPERSAMPLE, w, h);
        if !texts.is_empty() {
            draw_texts(&mut img, self.view, &texts)?;
        }
        let mut png = Vec::new();
        img.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .map_err(|e| e.to_string())?;
        Ok(png)
    }
}

/// Text drawn onto `img` with plotters' bitmap backend (antialiased glyphs).
fn draw_texts(
    img: &mut image::RgbImage,
    view: [f64; 4],
    texts: &[([f64; 2], f64, &String)],
) -> Result<(), String> {
    use plotters::prelude::*;
    crate::plot::register_font();
    let (w, h) = img.dimensions();
    let area = BitMapBackend::with_buffer(img.as_mut(), (w, h)).into_drawing_area();
    for ([x, y], size, text) in texts {
        let at = ((x - view[0]).round() as i32, (y - view[1]).round() as i32);
        let style = ("sans-serif", *size).into_font().color(&BLACK);
        area.draw(&Text::new(text.as_str(), at, style))
            .map_err(|e| e.to_string())?;
    }
    area.present().map_err(|e| e.to_string())
}

/// The PNG backend's supersampled RGB canvas.
struct Canvas {
    width: usize,
    height: usize,
    pixels: Vec<[u8; 3]>,
    /// Samples outside (min x, min y, max x, max y) are not drawn.
    clip: [f64; 4],
}

impl Canvas {
    fn new(width: usize, height: usize) -> Canvas {
        Canvas {
            width,
            height,
            pixels: vec![[255; 3]; width * height],
            clip: [0.0, 0.0, width as f64, height as f64],
        }
    }

    /// Fill `rings` (canvas coordinates) by the even-odd rule: a sample is
    /// inside if a ray from its centre crosses the rings an odd number of
    /// times. Each row's crossings are sorted and the samples between
    /// pairs painted, `opacity` over what is there.
    fn fill(&mut self, rings: &[Vec<[f64; 2]>], colour: Rgb, opacity: f64) {
        let b = bounds(rings.iter().flatten());
        let rows = |lo: f64, hi: f64, n: f64| {
            ((lo - 0.5).ceil().max(0.0), (hi - 0.5).floor().min(n - 1.0))
        };
        let [cx0, cy0, cx1, cy1] = self.clip;
        let (r0, r1) = rows(b[1].max(cy0), b[3].min(cy1), self.height as f64);
        if !(r0 <= r1) {
            return;
        }
        let edges: Vec<([f64; 2], [f64; 2])> = rings
            .iter()
            .flat_map(|r| (0..r.len()).map(move |k| (r[k], r[(k + 1) % r.len()])))
            .filter(|(a, c)| a[1] != c[1])
            .collect();
        let mut xs: Vec<f64> = Vec::new();
        for row in r0 as usize..=r1 as usize {
            let yc = row as f64 + 0.5;
            if yc < cy0 || yc > cy1 {
                continue;
            }
            xs.clear();
            for &(a, c) in &edges {
                if (a[1] <= yc) != (c[1] <= yc) {
                    xs.push(a[0] + (yc - a[1]) / (c[1] - a[1]) * (c[0] - a[0]));
                }
            }
            xs.sort_unstable_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let (c0, c1) = rows(pair[0].max(cx0), pair[1].min(cx1), self.width as f64);
                if !(c0 <= c1) {
                    continue;
                }
                let start = row * self.width;
                for px in &mut self.pixels[start + c0 as usize..=start + c1 as usize] {
                    *px = blend(*px, colour, opacity);
                }
            }
        }
    }

    /// A segment as a filled quadrilateral (dashed: one per dash), `scale`
    /// canvas samples per drawing unit.
    fn line(&mut self, a: [f64; 2], b: [f64; 2], stroke: &Stroke, scale: f64) {
        let d = [b[0] - a[0], b[1] - a[1]];
        let length = d[0].hypot(d[1]);
        if !(length > 0.0) {
            return;
        }
        let u = [d[0] / length, d[1] / length];
        // At least one sample wide, so thin lines do not vanish.
        let half = (0.5 * stroke.width * scale).max(0.5);
        let along = |t: f64| [a[0] + u[0] * t, a[1] + u[1] * t];
        let mut quad = |t0: f64, t1: f64| {
            let (p, q) = (along(t0), along(t1));
            let n = [-u[1] * half, u[0] * half];
            let ring = vec![
                [p[0] + n[0], p[1] + n[1]],
                [q[0] + n[0], q[1] + n[1]],
                [q[0] - n[0], q[1] - n[1]],
                [p[0] - n[0], p[1] - n[1]],
            ];
            self.fill(&[ring], stroke.colour, stroke.opacity);
        };
        match stroke.dash {
            Some([on, off]) if on > 0.0 && off >= 0.0 => {
                let (on, period) = (on * scale, (on + off) * scale);
                let mut t = 0.0;
                while t < length {
                    quad(t, (t + on).min(length));
                    t += period;
                }
            }
            _ if stroke.caps => quad(-half, length + half),
            _ => quad(0.0, length),
        }
    }

    /// Average `factor x factor` blocks into a `width x height` image.
    fn downsample(&self, factor: usize, width: u32, height: u32) -> image::RgbImage {
        let n = (factor * factor) as u32;
        image::RgbImage::from_fn(width, height, |x, y| {
            let mut sum = [0u32; 3];
            for dy in 0..factor {
                let row = (y as usize * factor + dy) * self.width;
                for dx in 0..factor {
                    let p = self.pixels[row + x as usize * factor + dx];
                    for k in 0..3 {
                        sum[k] += u32::from(p[k]);
                    }
                }
            }
            image::Rgb(sum.map(|s| ((s + n / 2) / n) as u8))
        })
    }
}

/// `colour` at `opacity` over `under`.
fn blend(under: [u8; 3], colour: Rgb, opacity: f64) -> [u8; 3] {
    if opacity >= 1.0 {
        return colour.0;
    }
    let mut out = [0u8; 3];
    for k in 0..3 {
        let v = f64::from(under[k]) * (1.0 - opacity) + f64::from(colour.0[k]) * opacity;
        out[k] = v.round().clamp(0.0, 255.0) as u8;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    #[test]
    fn holes_stay_empty_and_lines_show() {
        let mut d = Drawing::new([0.0, 0.0, 60.0, 60.0], "ring");
        d.items.push(Item::Fill {
            class: "face",
            rings: vec![square(0.0, 0.0, 60.0, 60.0), square(20.0, 20.0, 40.0, 40.0)],
            colour: Rgb([0, 0, 255]),
        });
        d.items.push(Item::Line {
            class: "edge",
            from: [0.0, 50.0],
            to: [60.0, 50.0],
            stroke: Stroke::solid(Rgb([255, 0, 0]), 2.0),
        });
        let img = image::load_from_memory(&d.png().unwrap())
            .unwrap()
            .to_rgb8();
        assert_eq!(img.get_pixel(5, 5).0, [0, 0, 255]);
        assert_eq!(img.get_pixel(30, 30).0, [255, 255, 255], "the hole");
        assert_eq!(img.get_pixel(30, 49).0, [255, 0, 0]);
        assert_eq!(img.get_pixel(30, 50).0, [255, 0, 0]);
        let svg = d.svg();
        assert!(svg.contains("fill-rule=\"evenodd\"") && svg.contains("<line class=\"edge\""));
    }

    #[test]
    fn a_clipped_drawing_leaves_out_what_is_outside() {
        let mut d = Drawing::new([0.0, 0.0, 40.0, 60.0], "clip");
        d.clip = Some([0.0, 0.0, 40.0, 40.0]);
        d.items.push(Item::Fill {
            class: "face",
            rings: vec![square(0.0, 0.0, 40.0, 60.0)],
            colour: Rgb([0, 0, 0]),
        });
        d.items.push(Item::Fill {
            class: "face",
            rings: vec![square(100.0, 100.0, 140.0, 160.0)],
            colour: Rgb([0, 0, 0]),
        });
        d.items.push(Item::Text {
            at: [2.0, 42.0],
            size: 14.0,
            text: "a <legend>".into(),
        });
        let img = image::load_from_memory(&d.png().unwrap())
            .unwrap()
            .to_rgb8();
        assert_eq!(img.get_pixel(20, 20).0, [0, 0, 0]);
        // Below the clip rectangle, above the text: white.
        for x in [0, 20, 39] {
            assert_eq!(img.get_pixel(x, 40).0, [255, 255, 255]);
            assert_eq!(img.get_pixel(x, 41).0, [255, 255, 255]);
        }
        assert!((42..58).any(|y| (2..40).any(|x| img.get_pixel(x, y).0[0] < 128)));
        let svg = d.svg();
        assert_eq!(svg.matches("class=\"face\"").count(), 1, "{svg}");
        assert!(svg.contains("a &lt;legend&gt;") && svg.contains("clip-path"));
    }
}
