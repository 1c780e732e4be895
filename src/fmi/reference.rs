//! The variable reference in Markdown, from the variable table: one table of every variable
//! (name, value reference, causality, variability, the FMI 2.0 and FMI 3.0 type names, unit,
//! start, min, max, description, and FMI 3.0's independent variable `time`) and one table per
//! enumeration. Pure formatting: docs/reference/variables.md and each FMU's
//! `documentation/index.html` are both made of it (`crate::models::pages`).

use std::fmt::Write;

use super::Standard;
use super::model::ModelDescription;
use super::variables::{Causality, VarType, Variable};
use super::xml::num;
use crate::enumeration::Enumeration;

/// Text for a Markdown table cell: the characters Markdown (with GitHub's tables and math)
/// would read as syntax are escaped, so the cell shows the description as written.
pub fn cell(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '\\' | '|' | '*' | '_' | '[' | ']' | '$' | '`' => {
                out.push('\\');
                out.push(c);
            }
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            _ => out.push(c),
        }
    }
    out
}

/// A value of `v` as the reference states it: Reals as the model description writes them
/// (shortest text that reads back as the same f64), Integers as integers, Booleans as
/// `true`/`false`, enumeration values with their item name, `1 (RK6)`.
pub fn value_text(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => num(x),
        VarType::Integer => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).to_string(),
        VarType::Enumeration(e) => match e.item(x as i32) {
            Some(item) => format!("{} ({item})", x as i64),
            None => format!("{}", x as i64),
        },
    }
}

/// The start value of `v` as stated in the reference; empty for outputs (calculated).
pub fn start_text(v: &Variable) -> String {
    v.start.map(|x| value_text(v, x)).unwrap_or_default()
}

/// The type in both standards: `Real / Float64`, or one name where they agree.
pub fn type_text(ty: VarType) -> String {
    let (two, three) = (ty.type_name(Standard::Fmi2), ty.type_name(Standard::Fmi3));
    let names = if two == three {
        two.to_string()
    } else {
        format!("{two} / {three}")
    };
    match ty {
        VarType::Enumeration(e) => format!("{names} ({})", e.name),
        _ => names,
    }
}

/// The getter of one type in one standard: `fmi2GetInteger`, `fmi3GetInt64`.
pub fn getter(ty: VarType, standard: Standard) -> String {
    use super::variables::Access;
    let access = ty.access_in(standard);
    match standard {
        Standard::Fmi2 => format!("fmi2Get{}", access.name()),
        // FMI 3.0 names the family by width: Float64, Int32, Int64 (enumerations).
        Standard::Fmi3 => format!(
            "fmi3Get{}",
            match access {
                Access::Real => "Float64",
                Access::Integer => "Int32",
                other => other.name(),
            }
        ),
    }
}

/// The column heads of the variable table, in order.
pub const COLUMNS: [&str; 10] = [
    "name",
    "vr",
    "causality",
    "variability",
    "type (FMI 2.0 / 3.0)",
    "unit",
    "start",
    "min",
    "max",
    "description",
];

fn row(out: &mut String, cells: &[String]) {
    out.push('|');
    for c in cells {
        let _ = write!(out, " {c} |");
    }
    out.push('\n');
}

/// The table of every variable of `desc`, in value-reference order, then FMI 3.0's `time`.
pub fn variable_table(desc: &ModelDescription) -> String {
    let mut out = String::new();
    row(&mut out, &COLUMNS.map(String::from));
    row(&mut out, &COLUMNS.map(|_| "---".to_string()));
    for v in desc.variables {
        let bound = |x: Option<f64>| x.map(|x| value_text(v, x)).unwrap_or_default();
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        };
        row(
            &mut out,
            &[
                format!("`{}`", v.name),
                v.vr.to_string(),
                causality.to_string(),
                v.variability.xml_name().to_string(),
                type_text(v.ty),
                v.unit.map(cell).unwrap_or_default(),
                start_text(v),
                bound(v.min),
                bound(v.max),
                cell(v.description),
            ],
        );
    }
    row(
        &mut out,
        &[
            "`time`".to_string(),
            desc.time_vr().to_string(),
            "independent".to_string(),
            "continuous".to_string(),
            "— / Float64".to_string(),
            "s".to_string(),
            String::new(),
            String::new(),
            String::new(),
            "Simulation time; FMI 3.0 only (FMI 2.0 has no time variable)".to_string(),
        ],
    );
    out
}

/// One table of the items of `e`.
pub fn enumeration_table(e: &Enumeration) -> String {
    let mut out = format!("`{}`: {}.\n\n", e.name, cell(e.description));
    row(
        &mut out,
        &["item", "value", "description"].map(String::from),
    );
    row(&mut out, &["---", "---", "---"].map(String::from));
    for i in e.items {
        row(
            &mut out,
            &[
                format!("`{}`", i.name),
                i.value.to_string(),
                cell(i.description),
            ],
        );
    }
    out
}

/// Where the two standards differ, for the variables of `desc`: the type names, the getter of
/// the enumerations and the integers, and `time`.
pub fn standards_note(desc: &ModelDescription) -> String {
    let mut lines = vec![
        format!(
            "Both standards declare the same variables with the same value references; FMI 3.0 \
             adds the independent variable `time` (value reference {}). The type column names \
             the FMI 2.0 type, then the FMI 3.0 one.",
            desc.time_vr()
        ),
        format!(
            "Reals are read with `{}` (FMI 2.0) and `{}` (FMI 3.0).",
            getter(VarType::Real, Standard::Fmi2),
            getter(VarType::Real, Standard::Fmi3)
        ),
    ];
    if desc.variables.iter().any(|v| v.ty == VarType::Integer) {
        lines.push(format!(
            "Integers are read with `{}` (FMI 2.0) and `{}` (FMI 3.0).",
            getter(VarType::Integer, Standard::Fmi2),
            getter(VarType::Integer, Standard::Fmi3)
        ));
    }
    if let Some(e) = desc.enumerations.first() {
        let ty = VarType::Enumeration(e);
        lines.push(format!(
            "Enumerations are read with `{}` (FMI 2.0) and `{}` (FMI 3.0), and set with the \
             matching setter; the value is the item's number.",
            getter(ty, Standard::Fmi2),
            getter(ty, Standard::Fmi3)
        ));
    }
    lines.join(" ") + "\n"
}

/// The reference of one model: its standards note, the variable table and the enumerations,
/// under headings of level `level` (2 gives `##`).
pub fn model_reference(desc: &ModelDescription, level: usize) -> String {
    let h = "#".repeat(level);
    let mut out = format!(
        "{h} Variables\n\n{}\n{}",
        standards_note(desc),
        variable_table(desc)
    );
    if !desc.enumerations.is_empty() {
        let _ = write!(out, "\n{h} Enumerations\n");
        for e in desc.enumerations {
            let _ = write!(out, "\n{}", enumeration_table(e));
        }
    }
    out
}
