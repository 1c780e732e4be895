//! The FMU icons, drawn from the models themselves: the plant's is the robot's backbone bent by
//! the constant-curvature kinematics (docs/model.md §1), the controller's a block with the
//! prescribed-performance funnel k_b(t) < e1(t) < k_c(t) around the tracking error of a native
//! AFTC run. Each drawing is a list of vector paths, rasterised by tiny-skia into PNG and also
//! written as SVG; both are byte for byte the same on every run.
//!
//! What goes into each FMU ([`files`]): `terminalsAndIcons/terminalsAndIcons.xml`, the FMU icon
//! `terminalsAndIcons/icon.{png,svg}` (FMI 3.0 §2.4.9.1) and one image per terminal, named by
//! the XML's `iconBaseName`; the FMI 2.0 FMUs also get the icon as `model.png` (FMI 2.0 §2.3).

use std::fmt::Write as _;

use crf::fmi::model::ModelDescription;
use crf::fmi::terminals::Direction;
use crf::fmi3::terminals::{self, FOLDER, ICON, Placed};
use crf::models::{controller, robot};
use crf::robot::RobotParams;
use crf::robot::shape::shape_at;
use crf::sim::{self, Scenario};
use tiny_skia::{
    FillRule, LineCap, LineJoin, Paint, PathBuilder, Pixmap, Stroke as SkStroke, StrokeDash,
    Transform,
};

/// Side of the drawing box in drawing units, y downwards: the 200 units of the FMI coordinate
/// system the icon fills (`crf::fmi3::terminals::EXTENT`).
const BOX: f64 = 2.0 * terminals::EXTENT;
/// Pixel size of the FMU icon's PNG (the FMI 3.0 coordinate system is 20 mm wide at its
/// default scale, so this is about 325 dpi).
pub const ICON_PX: u32 = 256;
/// Pixel size of a terminal's PNG.
const TERMINAL_PX: u32 = 64;

const INK: Rgb = Rgb(0x2d, 0x40, 0x59);

#[derive(Debug, Clone, Copy, PartialEq)]
struct Rgb(u8, u8, u8);

impl Rgb {
    fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Seg {
    Move(f64, f64),
    Line(f64, f64),
    Cubic(f64, f64, f64, f64, f64, f64),
    Close,
}

#[derive(Debug, Clone, PartialEq)]
struct Stroke {
    color: Rgb,
    width: f64,
    /// Dash and gap lengths.
    dash: Option<(f64, f64)>,
}

/// One path, filled and/or stroked (round caps and joins).
#[derive(Debug, Clone, PartialEq)]
struct Shape {
    path: Vec<Seg>,
    fill: Option<(Rgb, f64)>,
    stroke: Option<Stroke>,
}

/// A drawing in a `size` × `size` box, painted in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    size: f64,
    shapes: Vec<Shape>,
}

impl Scene {
    fn new(size: f64) -> Self {
        Self {
            size,
            shapes: vec![],
        }
    }

    fn fill(&mut self, path: Vec<Seg>, color: Rgb, opacity: f64) {
        self.shapes.push(Shape {
            path,
            fill: Some((color, opacity)),
            stroke: None,
        });
    }

    fn stroke(&mut self, path: Vec<Seg>, color: Rgb, width: f64) {
        self.stroke_dashed(path, color, width, None);
    }

    fn dashed(&mut self, path: Vec<Seg>, color: Rgb, width: f64, dash: (f64, f64)) {
        self.stroke_dashed(path, color, width, Some(dash));
    }

    fn stroke_dashed(&mut self, path: Vec<Seg>, color: Rgb, width: f64, dash: Option<(f64, f64)>) {
        self.shapes.push(Shape {
            path,
            fill: None,
            stroke: Some(Stroke { color, width, dash }),
        });
    }

    fn fill_and_stroke(&mut self, path: Vec<Seg>, fill: Rgb, stroke: Rgb, width: f64) {
        self.shapes.push(Shape {
            path,
            fill: Some((fill, 1.0)),
            stroke: Some(Stroke {
                color: stroke,
                width,
                dash: None,
            }),
        });
    }

    /// The drawing as a `px` × `px` PNG (transparent where nothing is drawn).
    pub fn png(&self, px: u32) -> Result<Vec<u8>, String> {
        let mut pixmap = Pixmap::new(px, px).ok_or("icon: zero size")?;
        let k = px as f32 / self.size as f32;
        let transform = Transform::from_scale(k, k);
        for shape in &self.shapes {
            let mut pb = PathBuilder::new();
            for seg in &shape.path {
                match *seg {
                    Seg::Move(x, y) => pb.move_to(x as f32, y as f32),
                    Seg::Line(x, y) => pb.line_to(x as f32, y as f32),
                    Seg::Cubic(a, b, c, d, x, y) => {
                        pb.cubic_to(a as f32, b as f32, c as f32, d as f32, x as f32, y as f32)
                    }
                    Seg::Close => pb.close(),
                }
            }
            let path = pb.finish().ok_or("icon: empty path")?;
            if let Some((c, opacity)) = shape.fill {
                let paint = paint(c, opacity);
                pixmap.fill_path(&path, &paint, FillRule::Winding, transform, None);
            }
            if let Some(s) = &shape.stroke {
                let stroke = SkStroke {
                    width: s.width as f32,
                    line_cap: LineCap::Round,
                    line_join: LineJoin::Round,
                    dash: s
                        .dash
                        .and_then(|(on, off)| StrokeDash::new(vec![on as f32, off as f32], 0.0)),
                    ..SkStroke::default()
                };
                pixmap.stroke_path(&path, &paint(s.color, 1.0), &stroke, transform, None);
            }
        }
        pixmap.encode_png().map_err(|e| format!("icon: {e}"))
    }

    /// The same drawing as SVG, `px` × `px` by default, scalable through its viewBox.
    pub fn svg(&self, px: u32) -> String {
        let n = |x: f64| {
            let s = format!("{x:.2}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" { "0".to_string() } else { s.into() }
        };
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{px}" height="{px}" viewBox="0 0 {s} {s}">"#,
            s = n(self.size)
        );
        for shape in &self.shapes {
            let mut d = String::new();
            for seg in &shape.path {
                let _ = match *seg {
                    Seg::Move(x, y) => write!(d, "M{} {}", n(x), n(y)),
                    Seg::Line(x, y) => write!(d, "L{} {}", n(x), n(y)),
                    Seg::Cubic(a, b, c, e, x, y) => {
                        write!(d, "C{} {} {} {} {} {}", n(a), n(b), n(c), n(e), n(x), n(y))
                    }
                    Seg::Close => write!(d, "Z"),
                };
            }
            let fill = match shape.fill {
                Some((c, o)) if o < 1.0 => {
                    format!(r#"fill="{}" fill-opacity="{}""#, c.hex(), n(o))
                }
                Some((c, _)) => format!(r#"fill="{}""#, c.hex()),
                None => r#"fill="none""#.into(),
            };
            let stroke = match &shape.stroke {
                Some(s) => {
                    let dash = s
                        .dash
                        .map(|(on, off)| format!(r#" stroke-dasharray="{} {}""#, n(on), n(off)))
                        .unwrap_or_default();
                    format!(
                        r#" stroke="{}" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"{dash}"#,
                        s.color.hex(),
                        n(s.width)
                    )
                }
                None => String::new(),
            };
            let _ = writeln!(out, r#"  <path d="{d}" {fill}{stroke}/>"#);
        }
        let _ = writeln!(out, "</svg>");
        out
    }
}

fn paint(c: Rgb, opacity: f64) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(c.0, c.1, c.2, (opacity * 255.0).round() as u8);
    paint.anti_alias = true;
    paint
}

fn polyline(points: &[(f64, f64)]) -> Vec<Seg> {
    let mut path = Vec::with_capacity(points.len());
    for (i, &(x, y)) in points.iter().enumerate() {
        path.push(if i == 0 {
            Seg::Move(x, y)
        } else {
            Seg::Line(x, y)
        });
    }
    path
}

fn polygon(points: &[(f64, f64)]) -> Vec<Seg> {
    let mut path = polyline(points);
    path.push(Seg::Close);
    path
}

/// A rectangle with corners rounded by quarter circles of radius `r` (as cubic Béziers).
fn rounded_rect(x: f64, y: f64, w: f64, h: f64, r: f64) -> Vec<Seg> {
    let c = r * (1.0 - 0.552_284_749_8); // control-point inset of a quarter circle
    let (x2, y2) = (x + w, y + h);
    vec![
        Seg::Move(x + r, y),
        Seg::Line(x2 - r, y),
        Seg::Cubic(x2 - c, y, x2, y + c, x2, y + r),
        Seg::Line(x2, y2 - r),
        Seg::Cubic(x2, y2 - c, x2 - c, y2, x2 - r, y2),
        Seg::Line(x + r, y2),
        Seg::Cubic(x + c, y2, x, y2 - c, x, y2 - r),
        Seg::Line(x, y + r),
        Seg::Cubic(x, y + c, x + c, y, x + r, y),
        Seg::Close,
    ]
}

fn circle(cx: f64, cy: f64, r: f64) -> Vec<Seg> {
    rounded_rect(cx - r, cy - r, 2.0 * r, 2.0 * r, r)
}

/// The block every icon sits in: a rounded tile inset from the box.
fn tile(scene: &mut Scene, fill: Rgb) {
    let inset = 6.0;
    let side = BOX - 2.0 * inset;
    scene.fill_and_stroke(rounded_rect(inset, inset, side, side, 20.0), fill, INK, 6.0);
}

/// The plant: the robot of the default parameters seen along the bending plane's normal
/// (φ = 0) at θ = 1.6 rad on its base. The centre line is p(s) = s [A(β), B(β)] with
/// β = θ s/L (docs/model.md §1, `crf::robot::shape`); each disk sits at s_j = jL/n across the
/// tangent, and the secondary backbones at β_i = 0 and 2π/3, 4π/3 appear at r cos β_i from the
/// centre line. Diameters, thicknesses and the pitch radius are drawn twice their size so that
/// the disks and backbones stay apart at 64 px.
pub fn robot_icon() -> Scene {
    let p = RobotParams::default();
    let theta = 1.6;
    let widen = 2.0;
    let n = p.disks as usize;
    // Centre line point and in-plane unit normal (across the tangent) at arc length s, in
    // metres with z upwards.
    let at = |s: f64| {
        let beta = theta * s / p.length;
        let f = shape_at(beta);
        let (sin, cos) = beta.sin_cos();
        ((s * f.a, s * f.b), (cos, -sin))
    };
    let half = 0.5 * p.disk_diameter * widen;
    let tool = 0.5 * p.disk_diameter;
    let base = (1.5 * half, 0.05 * p.length);
    // Scale and place: the bent robot with its disks, its tool and its base fill the tile's
    // inside with a margin.
    let samples: Vec<_> = (0..=200).map(|i| at(p.length * i as f64 / 200.0)).collect();
    let (mut x0, mut x1, mut z1) = (-base.0, base.0, 0.0f64);
    for ((x, z), (nx, nz)) in &samples {
        for sign in [-1.0, 1.0] {
            x0 = x0.min(x + sign * half * nx);
            x1 = x1.max(x + sign * half * nx + 2.0 * tool * -nz);
            z1 = z1.max(z + sign * half * nz + 2.0 * tool * nx);
        }
    }
    let z0 = -base.1;
    let inner = BOX - 2.0 * 30.0;
    let scale = inner / (x1 - x0).max(z1 - z0);
    let ox = 0.5 * BOX - 0.5 * (x0 + x1) * scale;
    let oy = 0.5 * BOX + 0.5 * (z0 + z1) * scale;
    let map = |(x, z): (f64, f64)| (ox + x * scale, oy - z * scale);

    let mut scene = Scene::new(BOX);
    tile(&mut scene, Rgb(0xee, 0xf3, 0xf8));
    // Backbones: the secondary ones at r cos β_i (β_i = 0 inside the bend; 2π/3 and 4π/3 both
    // at -r/2, one behind the other), then the primary on top.
    let backbone = |offset: f64| -> Vec<(f64, f64)> {
        samples
            .iter()
            .map(|((x, z), (nx, nz))| map((x + offset * nx, z + offset * nz)))
            .collect()
    };
    let r = p.pitch_radius * widen;
    for offset in [r, -0.5 * r] {
        scene.stroke(polyline(&backbone(offset)), Rgb(0x6b, 0x7f, 0x96), 3.0);
    }
    scene.stroke(polyline(&backbone(0.0)), INK, 6.0);
    // The disks, the end disk thicker, then the tool on the end disk.
    let disk_fill = Rgb(0xa9, 0xbf, 0xd6);
    for j in 1..=n {
        let s = p.length * j as f64 / n as f64;
        let ((x, z), (nx, nz)) = at(s);
        let thick = if j == n {
            p.end_disk_thickness
        } else {
            p.spacer_thickness
        } * widen;
        let (tx, tz) = (-nz, nx); // the tangent
        let corner = |a: f64, b: f64| map((x + a * nx + b * tx, z + a * nz + b * tz));
        let h = 0.5 * thick;
        let quad = [
            corner(-half, -h),
            corner(half, -h),
            corner(half, h),
            corner(-half, h),
        ];
        scene.fill_and_stroke(polygon(&quad), disk_fill, INK, 3.0);
    }
    let ((x, z), (nx, nz)) = at(p.length);
    let lift = 0.5 * p.end_disk_thickness * widen + tool;
    let centre = map((x - nz * lift, z + nx * lift));
    scene.fill_and_stroke(
        circle(centre.0, centre.1, tool * scale),
        Rgb(0xd5, 0x5e, 0x00),
        INK,
        3.0,
    );
    // The fixed base under s = 0.
    let (bx, by) = map((0.0, 0.0));
    let (w, h) = (base.0 * scale, base.1 * scale);
    scene.fill(
        polygon(&[
            (bx - 0.7 * w, by),
            (bx + 0.7 * w, by),
            (bx + w, by + h),
            (bx - w, by + h),
        ]),
        INK,
        1.0,
    );
    scene
}

/// e1, k_b and k_c of θ over the first seconds of a native AFTC run of the paper scenario
/// started off the reference (θ(0) = 0.35 rad where θ_d(0) = 0), every 10 ms.
fn funnel_run() -> Result<Vec<[f64; 4]>, String> {
    let mut scenario = Scenario {
        t_end: 2.5,
        ..Scenario::default()
    };
    scenario.plant.q0 = [0.35, 0.0];
    let mut rows = vec![];
    let mut k = 0usize;
    sim::run(&scenario, |row| {
        if k.is_multiple_of(10) {
            let c = &row.control;
            rows.push([row.t, c.e1[0], c.k_b[0], c.k_c[0]]);
        }
        k += 1;
    })
    .map_err(|e| format!("controller icon: {e}"))?;
    Ok(rows)
}

/// The controller: a block showing the funnel of its prescribed bounds k_b(t) < e1 < k_c(t)
/// (docs/equations.md §3) narrowing over time, with the error of a real AFTC run inside it.
pub fn controller_icon() -> Result<Scene, String> {
    let rows = funnel_run()?;
    let (t_end, lo, hi) = (rows.last().map_or(1.0, |r| r[0]), -0.2, 0.55);
    let (left, right, top, bottom) = (30.0, BOX - 26.0, 32.0, BOX - 32.0);
    let map = |t: f64, v: f64| {
        (
            left + t / t_end * (right - left),
            top + (hi - v) / (hi - lo) * (bottom - top),
        )
    };
    let upper: Vec<_> = rows.iter().map(|r| map(r[0], r[3])).collect();
    let lower: Vec<_> = rows.iter().map(|r| map(r[0], r[2])).collect();
    let error: Vec<_> = rows.iter().map(|r| map(r[0], r[1])).collect();
    let green = Rgb(0x00, 0x9e, 0x73);

    let mut scene = Scene::new(BOX);
    tile(&mut scene, Rgb(0xf1, 0xf6, 0xf1));
    // The funnel: the band between the bounds, its edges, the zero line, the error on top.
    let band: Vec<_> = upper.iter().chain(lower.iter().rev()).copied().collect();
    scene.fill(polygon(&band), green, 0.22);
    scene.dashed(
        polyline(&[map(0.0, 0.0), map(t_end, 0.0)]),
        Rgb(0x8a, 0x96, 0xa3),
        2.5,
        (6.0, 6.0),
    );
    scene.stroke(polyline(&upper), green, 5.0);
    scene.stroke(polyline(&lower), green, 5.0);
    scene.stroke(polyline(&error), Rgb(0xd5, 0x5e, 0x00), 5.5);
    // The time axis and its arrow head.
    let (ax, ay) = (left - 8.0, bottom + 10.0);
    scene.stroke(polyline(&[(ax, ay), (right + 4.0, ay)]), INK, 3.5);
    scene.fill(
        polygon(&[
            (right + 12.0, ay),
            (right + 2.0, ay - 5.5),
            (right + 2.0, ay + 5.5),
        ]),
        INK,
        1.0,
    );
    Ok(scene)
}

/// A terminal's image: a triangle pointing along the signal flow (into the block on the left
/// edge, out of it on the right), filled for an input and hollow for an output, as block
/// diagrams draw signal ports, in the terminal's colour.
pub fn terminal_icon(direction: Direction, [r, g, b]: [u8; 3]) -> Scene {
    let size = terminals::TERMINAL_SIZE;
    let color = Rgb(r, g, b);
    let mut scene = Scene::new(size);
    let m = terminals::OVERLAP;
    let triangle = polygon(&[(m, m), (size - m, 0.5 * size), (m, size - m)]);
    let fill = match direction {
        Direction::In => color,
        Direction::Out => Rgb(0xff, 0xff, 0xff),
    };
    scene.fill_and_stroke(triangle, fill, color, 3.0);
    scene
}

/// The FMU icon of a model.
pub fn model_icon(m: &ModelDescription) -> Result<Scene, String> {
    if std::ptr::eq(m, &robot::DESCRIPTION) {
        Ok(robot_icon())
    } else if std::ptr::eq(m, &controller::DESCRIPTION) {
        controller_icon()
    } else {
        Err(format!("no icon is drawn for {}", m.model_identifier))
    }
}

/// Every `terminalsAndIcons/` entry of a model's FMU (archive name, bytes): the XML, the FMU
/// icon as PNG and SVG, and each terminal's image the XML names.
pub fn files(m: &ModelDescription, icon: &Scene) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut out = vec![(
        format!("{FOLDER}/terminalsAndIcons.xml"),
        terminals::terminals_and_icons(m).into_bytes(),
    )];
    out.push((format!("{FOLDER}/{ICON}.png"), icon.png(ICON_PX)?));
    out.push((
        format!("{FOLDER}/{ICON}.svg"),
        icon.svg(ICON_PX).into_bytes(),
    ));
    for placed in terminals::layout(m)? {
        let Placed {
            terminal,
            direction,
            ..
        } = &placed;
        let scene = terminal_icon(*direction, terminal.color);
        let base = placed.icon_base_name();
        out.push((format!("{FOLDER}/{base}.png"), scene.png(TERMINAL_PX)?));
        out.push((
            format!("{FOLDER}/{base}.svg"),
            scene.svg(TERMINAL_PX).into_bytes(),
        ));
    }
    Ok(out)
}
