//! `terminalsAndIcons/terminalsAndIcons.xml` (FMI 3.0 §2.4.9) from a model's terminal table
//! (`crate::fmi::terminals`): the FMU icon's place in the default coordinate system, and each
//! terminal with its members and its own icon at the block's edge, inputs on the left and
//! outputs on the right. The packer draws the images the file names ([`ICON`],
//! [`Placed::icon_base_name`]); the FMI 2.0 FMUs carry only the icon, as `model.png`.

use std::fmt::Write;

use crate::fmi::model::ModelDescription;
use crate::fmi::terminals::{Direction, Terminal, check};
use crate::fmi::xml::{escape, num};

/// The archive folder of the file and of every image it refers to.
pub const FOLDER: &str = "terminalsAndIcons";
/// The FMU icon's base name, fixed by FMI 3.0 §2.4.9.1 (`icon.png`, optionally `icon.svg`).
pub const ICON: &str = "icon";
/// The coordinate system: FMI 3.0's default extent, -100..100 at 0.1 mm a unit, which the FMU
/// icon fills.
pub const EXTENT: f64 = 100.0;
/// A terminal's icon is a square of this side at the block's left or right edge, reaching
/// [`OVERLAP`] into the icon's extent (where the icon leaves a margin).
pub const TERMINAL_SIZE: f64 = 30.0;
pub const OVERLAP: f64 = 4.0;
/// Distance between the centres of neighbouring terminals on one edge.
const PITCH: f64 = 80.0;

/// One terminal with its place on the icon.
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub terminal: &'static Terminal,
    pub direction: Direction,
    /// x1, y1, x2, y2 in the coordinate system (y upwards).
    pub extent: [f64; 4],
}

impl Placed {
    /// `iconBaseName`: the terminal's image is `terminalsAndIcons/<this>.png` (and `.svg`).
    pub fn icon_base_name(&self) -> String {
        format!("terminal_{}", self.terminal.name)
    }
}

/// Where each terminal of `desc` goes: inputs down the left edge, outputs down the right edge,
/// in the table's order from the top, centred on the edge. Fails as [`check`] does.
pub fn layout(desc: &ModelDescription) -> Result<Vec<Placed>, String> {
    check(desc)?;
    let mut placed = Vec::with_capacity(desc.terminals.len());
    for side in [Direction::In, Direction::Out] {
        let on_side: Vec<&'static Terminal> = desc
            .terminals
            .iter()
            .filter(|t| t.direction(desc.variables) == Ok(side))
            .collect();
        let n = on_side.len() as f64;
        for (k, terminal) in on_side.into_iter().enumerate() {
            let y = (0.5 * (n - 1.0) - k as f64) * PITCH;
            let h = 0.5 * TERMINAL_SIZE;
            let (x1, x2) = match side {
                Direction::In => (-EXTENT - TERMINAL_SIZE + OVERLAP, -EXTENT + OVERLAP),
                Direction::Out => (EXTENT - OVERLAP, EXTENT + TERMINAL_SIZE - OVERLAP),
            };
            placed.push(Placed {
                terminal,
                direction: side,
                extent: [x1, y - h, x2, y + h],
            });
        }
    }
    // Back to the table's order, which is the painting order (FMI 3.0 §2.4.9.1).
    placed.sort_by_key(|p| {
        desc.terminals
            .iter()
            .position(|t| t.name == p.terminal.name)
    });
    Ok(placed)
}

/// The whole file. Panics if a terminal is inconsistent with the table, which
/// `tests/fmi/model_description.rs` rules out for the shipped models.
pub fn terminals_and_icons(desc: &ModelDescription) -> String {
    let placed = layout(desc).unwrap_or_else(|e| panic!("{}: {e}", desc.model_identifier));
    let mut x = String::new();
    let w = &mut x;
    let e = num(EXTENT);
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(w, r#"<fmiTerminalsAndIcons fmiVersion="3.0">"#);
    let _ = writeln!(w, "  <GraphicalRepresentation>");
    let _ = writeln!(
        w,
        r#"    <CoordinateSystem x1="-{e}" y1="-{e}" x2="{e}" y2="{e}" suggestedScalingFactorTo_mm="0.1"/>"#
    );
    let _ = writeln!(w, r#"    <Icon x1="-{e}" y1="-{e}" x2="{e}" y2="{e}"/>"#);
    let _ = writeln!(w, "  </GraphicalRepresentation>");
    if !placed.is_empty() {
        let _ = writeln!(w, "  <Terminals>");
        for p in &placed {
            let t = p.terminal;
            let _ = writeln!(
                w,
                r#"    <Terminal name="{}" matchingRule="{}" terminalKind="{}" description="{}">"#,
                escape(t.name),
                t.matching_rule.xml_name(),
                escape(t.kind),
                escape(t.description)
            );
            for m in t.members {
                let _ = writeln!(
                    w,
                    r#"      <TerminalMemberVariable variableName="{}" memberName="{}" variableKind="signal"/>"#,
                    escape(m.variable),
                    escape(m.member)
                );
            }
            let [x1, y1, x2, y2] = p.extent.map(num);
            let [r, g, b] = t.color;
            let _ = writeln!(
                w,
                r#"      <TerminalGraphicalRepresentation defaultConnectionColor="{r} {g} {b}" x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}" iconBaseName="{}"/>"#,
                escape(&p.icon_base_name())
            );
            let _ = writeln!(w, "    </Terminal>");
        }
        let _ = writeln!(w, "  </Terminals>");
    }
    let _ = writeln!(w, "</fmiTerminalsAndIcons>");
    x
}
