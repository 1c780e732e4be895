//! A small SVG line plot for the FMUs' documentation pages (no plotting dependency needed).

use std::fmt::Write;

pub struct Series<'a> {
    pub name: &'a str,
    pub color: &'a str,
    pub y: &'a [f64],
    pub dashed: bool,
}

const W: f64 = 640.0;
const H: f64 = 260.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 28.0;
const BOTTOM: f64 = 36.0;

/// Lines of `series` over `x`, decimated to at most ~1200 points each.
pub fn svg(title: &str, y_label: &str, x: &[f64], series: &[Series]) -> String {
    let (x0, x1) = (x[0], *x.last().unwrap_or(&1.0));
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in series {
        for v in s.y.iter().filter(|v| v.is_finite()) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        hi = lo + 1.0;
    }
    let pad = 0.05 * (hi - lo);
    let (lo, hi) = (lo - pad, hi + pad);
    let px = |t: f64| LEFT + (t - x0) / (x1 - x0) * (W - LEFT - RIGHT);
    let py = |v: f64| TOP + (hi - v) / (hi - lo) * (H - TOP - BOTTOM);
    let mut out = String::new();
    let _ = write!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="11">"#
    );
    let _ = write!(
        out,
        r#"<rect x="0" y="0" width="{W}" height="{H}" fill="white"/>"#
    );
    let _ = write!(
        out,
        r#"<text x="{}" y="16" text-anchor="middle" font-size="13">{title}</text>"#,
        W / 2.0
    );
    // Axes with five ticks each.
    let _ = write!(
        out,
        r##"<rect x="{LEFT}" y="{TOP}" width="{}" height="{}" fill="none" stroke="#444"/>"##,
        W - LEFT - RIGHT,
        H - TOP - BOTTOM
    );
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let (t, v) = (x0 + f * (x1 - x0), lo + f * (hi - lo));
        let _ = write!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            px(t),
            H - BOTTOM + 14.0,
            short(t)
        );
        let _ = write!(
            out,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            LEFT - 4.0,
            py(v) + 4.0,
            short(v)
        );
    }
    let _ = write!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle">time (s)</text>"#,
        (LEFT + W - RIGHT) / 2.0,
        H - 4.0
    );
    let _ = write!(
        out,
        r#"<text x="12" y="{}" text-anchor="middle" transform="rotate(-90 12 {})">{y_label}</text>"#,
        H / 2.0,
        H / 2.0
    );
    let stride = (x.len() / 1200).max(1);
    for (i, s) in series.iter().enumerate() {
        let mut pts = String::new();
        for j in (0..x.len()).step_by(stride) {
            if s.y[j].is_finite() {
                let _ = write!(pts, "{:.1},{:.1} ", px(x[j]), py(s.y[j]));
            }
        }
        let dash = if s.dashed {
            r#" stroke-dasharray="5,3""#
        } else {
            ""
        };
        let _ = write!(
            out,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.3"{dash} points="{pts}"/>"#,
            s.color
        );
        let ly = TOP + 14.0 + 14.0 * i as f64;
        let _ = write!(
            out,
            r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}"{dash}/><text x="{}" y="{}">{}</text>"#,
            W - RIGHT - 120.0,
            W - RIGHT - 100.0,
            s.color,
            W - RIGHT - 96.0,
            ly + 4.0,
            s.name
        );
    }
    out.push_str("</svg>");
    out
}

fn short(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}
