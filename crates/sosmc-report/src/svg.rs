//! The report's figures, written as SVG text.
//!
//! Why not a plotting crate: plotters measures text through a browser canvas
//! on wasm32 (its `web` font module needs `window().document()`), which a web
//! worker does not have, and without a font backend it cannot lay out axis
//! labels at all. A figure here needs only lines, boxes and `<text>` elements
//! the viewer lays out itself, so they are written directly: the output is
//! the same bytes natively and on wasm32, and needs no font.
//!
//! Every drawn series is one element with `class="series"` and
//! `data-series="NAME"` (a `<path>` for a line, a `<g>` for a box), so a
//! test (or a reader's script) can find each preset's curve.

use std::fmt::Write;

/// An sRGB colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    fn css(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The lab's colours (crates/sosmc-app/src/panels/mod.rs): A is blue, B
/// orange, the reference grey. The lab's defaults fly `reference` as A and
/// `s33` as B, so those two keep them here.
pub const COLOR_A: Rgb = Rgb(60, 130, 240);
pub const COLOR_B: Rgb = Rgb(235, 120, 30);
pub const COLOR_REF: Rgb = Rgb(140, 140, 140);

/// One line of a plot.
#[derive(Clone, Debug)]
pub struct Series {
    pub name: String,
    pub color: Rgb,
    /// Stroke width, px (the lab: 1.4 for a controller, 1.0 for the reference).
    pub width: f64,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

/// One box of a distribution plot: p5–p95 box, median line, mean dot, worst tick.
#[derive(Clone, Debug)]
pub struct BoxSeries {
    pub name: String,
    pub color: Rgb,
    pub p5: f64,
    pub p50: f64,
    pub p95: f64,
    pub mean: f64,
    pub worst: f64,
}

const W: f64 = 640.0;
const H: f64 = 300.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 12.0;
const TOP: f64 = 46.0;
const BOTTOM: f64 = 38.0;
const FONT: &str = "font-family=\"sans-serif\" font-size=\"11\"";

/// XML text escaping.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Round tick steps 1, 2, 5 × 10ᵏ spanning [lo, hi] in about `n` steps.
fn ticks(lo: f64, hi: f64, n: f64) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / n;
    let mag = libm::pow(10.0, libm::floor(libm::log10(raw)));
    let norm = raw / mag;
    let step = mag
        * if norm < 1.5 {
            1.0
        } else if norm < 3.0 {
            2.0
        } else if norm < 7.0 {
            5.0
        } else {
            10.0
        };
    let mut v = Vec::new();
    let mut t = libm::ceil(lo / step - 1e-9) * step;
    while t <= hi + step * 1e-9 && v.len() < 50 {
        v.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        t += step;
    }
    (v, step)
}

/// A tick label with as many decimals as the step needs.
fn tick_label(v: f64, step: f64) -> String {
    let a = step.abs();
    if !(1e-4..1e6).contains(&a) {
        return format!("{v:.1e}");
    }
    let d = (-libm::floor(libm::log10(a))).max(0.0) as usize;
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// The range of the finite values, padded 5 %; a flat range is widened.
fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = (lo.abs() * 0.1).max(1e-9);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

struct Frame {
    x: (f64, f64),
    y: (f64, f64),
}

impl Frame {
    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x.0) / (self.x.1 - self.x.0) * (W - LEFT - RIGHT)
    }
    fn py(&self, y: f64) -> f64 {
        H - BOTTOM - (y - self.y.0) / (self.y.1 - self.y.0) * (H - TOP - BOTTOM)
    }
}

fn open(out: &mut String, id: &str, title: &str) {
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"{}\" viewBox=\"0 0 {W} {H}\" width=\"{W}\" height=\"{H}\" {FONT}>\
         <title>{}</title><rect width=\"{W}\" height=\"{H}\" fill=\"#ffffff\"/>\
         <text x=\"{}\" y=\"16\" font-size=\"13\" text-anchor=\"middle\">{}</text>",
        escape(id),
        escape(title),
        W / 2.0,
        escape(title)
    );
}

/// Legend entries in one row under the title (about 6.5 px per character).
fn legend(out: &mut String, entries: &[(String, Rgb, bool)]) {
    let mut x = LEFT;
    for (name, c, dashed) in entries {
        let dash = if *dashed {
            " stroke-dasharray=\"4 3\""
        } else {
            ""
        };
        let _ = write!(
            out,
            "<line x1=\"{x:.1}\" y1=\"31\" x2=\"{:.1}\" y2=\"31\" stroke=\"{}\" stroke-width=\"2\"{dash}/>\
             <text x=\"{:.1}\" y=\"35\">{}</text>",
            x + 18.0,
            c.css(),
            x + 22.0,
            escape(name)
        );
        x += 34.0 + 6.5 * name.chars().count() as f64;
    }
}

fn axes(out: &mut String, f: &Frame, xlabel: &str, ylabel: &str, xticks: bool) {
    let (x0, x1) = (LEFT, W - RIGHT);
    let (y0, y1) = (H - BOTTOM, TOP);
    let (yt, ys) = ticks(f.y.0, f.y.1, 5.0);
    for t in &yt {
        let y = f.py(*t);
        let _ = write!(
            out,
            "<line x1=\"{x0}\" y1=\"{y:.1}\" x2=\"{x1}\" y2=\"{y:.1}\" stroke=\"#e4e4e4\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>",
            x0 - 4.0,
            y + 4.0,
            tick_label(*t, ys)
        );
    }
    if xticks {
        let (xt, xs) = ticks(f.x.0, f.x.1, 8.0);
        for t in &xt {
            let x = f.px(*t);
            let _ = write!(
                out,
                "<line x1=\"{x:.1}\" y1=\"{y0}\" x2=\"{x:.1}\" y2=\"{y1}\" stroke=\"#e4e4e4\"/>\
                 <text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>",
                y0 + 14.0,
                tick_label(*t, xs)
            );
        }
    }
    let _ = write!(
        out,
        "<rect x=\"{x0}\" y=\"{y1}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#888888\"/>\
         <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\
         <text x=\"14\" y=\"{:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 14 {:.1})\">{}</text>",
        x1 - x0,
        y0 - y1,
        (x0 + x1) / 2.0,
        H - 6.0,
        escape(xlabel),
        (y0 + y1) / 2.0,
        (y0 + y1) / 2.0,
        escape(ylabel)
    );
}

/// A line plot of every series against a shared x axis. A non-finite point
/// breaks the line.
pub fn line_plot(id: &str, title: &str, xlabel: &str, ylabel: &str, series: &[Series]) -> String {
    let f = Frame {
        x: range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0))),
        y: range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1))),
    };
    let mut out = String::with_capacity(16_384 * series.len().max(1));
    open(&mut out, id, title);
    legend(
        &mut out,
        &series
            .iter()
            .map(|s| (s.name.clone(), s.color, s.dashed))
            .collect::<Vec<_>>(),
    );
    axes(&mut out, &f, xlabel, ylabel, true);
    for s in series {
        let mut d = String::with_capacity(14 * s.points.len());
        let mut pen = false;
        for &(x, y) in &s.points {
            if !(x.is_finite() && y.is_finite()) {
                pen = false;
                continue;
            }
            let _ = write!(
                d,
                "{}{:.1} {:.1}",
                if pen { " L" } else { " M" },
                f.px(x),
                f.py(y)
            );
            pen = true;
        }
        let dash = if s.dashed {
            " stroke-dasharray=\"4 3\""
        } else {
            ""
        };
        let _ = write!(
            out,
            "<path class=\"series\" data-series=\"{}\" d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"{}\" stroke-linejoin=\"round\"{dash}/>",
            escape(&s.name),
            d.trim_start(),
            s.color.css(),
            s.width
        );
    }
    out.push_str("</svg>");
    out
}

/// One box per series: p5–p95 box, median bar, mean dot and a worst-run tick.
pub fn box_plot(id: &str, title: &str, ylabel: &str, boxes: &[BoxSeries]) -> String {
    let f = Frame {
        x: (0.0, boxes.len().max(1) as f64),
        y: range(
            boxes
                .iter()
                .flat_map(|b| [b.p5, b.p50, b.p95, b.mean, b.worst]),
        ),
    };
    let mut out = String::with_capacity(2048 + 512 * boxes.len());
    open(&mut out, id, title);
    legend(
        &mut out,
        &[
            ("p5–p95, median".to_string(), COLOR_REF, false),
            ("● mean, ▲ worst".to_string(), COLOR_REF, false),
        ],
    );
    axes(&mut out, &f, "", ylabel, false);
    let slot = (W - LEFT - RIGHT) / boxes.len().max(1) as f64;
    for (i, b) in boxes.iter().enumerate() {
        let cx = LEFT + slot * (i as f64 + 0.5);
        let hw = (slot * 0.3).min(30.0);
        let c = b.color.css();
        let (top, bot) = (f.py(b.p95), f.py(b.p5));
        let _ = write!(
            out,
            "<g class=\"series\" data-series=\"{}\">\
             <rect x=\"{:.1}\" y=\"{top:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{c}\" fill-opacity=\"0.25\" stroke=\"{c}\"/>\
             <line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{c}\" stroke-width=\"2\"/>",
            escape(&b.name),
            cx - hw,
            2.0 * hw,
            (bot - top).max(0.5),
            cx - hw,
            f.py(b.p50),
            cx + hw,
            f.py(b.p50),
        );
        if b.mean.is_finite() {
            let _ = write!(
                out,
                "<circle cx=\"{cx:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{c}\"/>",
                f.py(b.mean)
            );
        }
        if b.worst.is_finite() {
            let y = f.py(b.worst);
            let _ = write!(
                out,
                "<path d=\"M{:.1} {:.1} L{:.1} {:.1} L{:.1} {:.1} Z\" fill=\"{c}\"/>",
                cx - 4.0,
                y + 3.0,
                cx + 4.0,
                y + 3.0,
                cx,
                y - 4.0
            );
        }
        let _ = write!(
            out,
            "<text x=\"{cx:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text></g>",
            H - BOTTOM + 14.0,
            escape(&b.name)
        );
    }
    out.push_str("</svg>");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_ticks() {
        let (t, s) = ticks(0.0, 50.0, 8.0);
        assert_eq!(s, 5.0);
        assert_eq!(t.first(), Some(&0.0));
        assert_eq!(t.last(), Some(&50.0));
        assert_eq!(tick_label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_label(-1e-17, 0.02), "0");
    }

    #[test]
    fn one_path_per_series_and_names_escaped() {
        let s = |n: &str| Series {
            name: n.into(),
            color: COLOR_A,
            width: 1.4,
            dashed: false,
            points: vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0)],
        };
        let svg = line_plot("f", "x <m>", "t", "x", &[s("a&b"), s("c")]);
        assert_eq!(svg.matches("class=\"series\"").count(), 2);
        assert!(svg.contains("data-series=\"a&amp;b\""));
        assert!(svg.contains("<title>x &lt;m&gt;</title>"));
        // The NaN breaks the line: two moves, no line segment.
        assert_eq!(svg.matches(" M").count() + svg.matches("\"M").count(), 4);
    }
}
