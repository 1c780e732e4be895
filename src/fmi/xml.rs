//! The pieces of `modelDescription.xml` both standards write alike, from the variable table:
//! escaping, numbers, units, log categories, the default experiment and a variable's value
//! attributes. `crate::fmi2::xml` and `crate::fmi3::xml` arrange them in their standard's layout.

use std::fmt::Write;

use super::model::{LOG_CATEGORIES, ModelDescription};
use super::units;
use super::variables::{VarType, Variable};

/// XML attribute and text escaping (also used by the SSP writer of the packer).
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// One unit with its SI base-unit exponents, `<{ns}Unit name="N"><{ns}BaseUnit kg="1" .../>`:
/// the FMI `UnitDefinitions` and the SSP `Units` differ only by the namespace prefix `ns`.
pub fn unit_element(name: &str, ns: &str) -> String {
    let b = units::lookup(name).unwrap_or_else(|| panic!("unit {name} missing in units.rs"));
    let mut attrs = String::new();
    for (sym, e) in [("kg", b.kg), ("m", b.m), ("s", b.s), ("rad", b.rad)] {
        if e != 0 {
            let _ = write!(attrs, r#" {sym}="{e}""#);
        }
    }
    format!(
        r#"<{ns}Unit name="{}"><{ns}BaseUnit{attrs}/></{ns}Unit>"#,
        escape(name)
    )
}

/// Shortest text that reads back as the same f64.
pub fn num(x: f64) -> String {
    format!("{x:?}")
}

pub fn value_attr(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => num(x),
        VarType::Integer | VarType::Enumeration(_) => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).into(),
    }
}

/// The XML declaration and the `<fmiModelDescription ...>` opening tag; `token` is the
/// standard's attribute for the table hash (`guid`, `instantiationToken`).
/// `extra`: attributes of one standard's only (FMI 2.0's `numberOfEventIndicators`).
pub fn header(
    w: &mut String,
    desc: &ModelDescription,
    fmi_version: &str,
    token: &str,
    extra: &str,
) {
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="{fmi_version}" modelName="{}" {token}="{}" description="{}" author="crf contributors" version="{}" generationTool="crf {} (generated from the variable table)" variableNamingConvention="flat"{extra}>"#,
        escape(desc.model_name),
        desc.guid(),
        escape(desc.description),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
}

/// `<UnitDefinitions>` with every unit the variables use (same schema in FMI 2.0 and 3.0).
pub fn unit_definitions(w: &mut String, desc: &ModelDescription) {
    let mut used: Vec<&str> = desc.variables.iter().filter_map(|v| v.unit).collect();
    used.sort_unstable();
    used.dedup();
    let _ = writeln!(w, "  <UnitDefinitions>");
    for name in used {
        let _ = writeln!(w, "    {}", unit_element(name, ""));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
}

/// `<TypeDefinitions>` with the enumerations, each opened by `open` (FMI 2.0:
/// `SimpleType` around an `Enumeration`, FMI 3.0: `EnumerationType`) and closed by `close`.
pub fn type_definitions(w: &mut String, desc: &ModelDescription, open: &[&str], close: &[&str]) {
    if desc.enumerations.is_empty() {
        return;
    }
    let _ = writeln!(w, "  <TypeDefinitions>");
    for e in desc.enumerations {
        let _ = writeln!(
            w,
            r#"    <{} name="{}" description="{}">"#,
            open[0],
            escape(e.name),
            escape(e.description)
        );
        let indent = "  ".repeat(open.len() + 2);
        for (depth, inner) in open.iter().enumerate().skip(1) {
            let _ = writeln!(w, "{}<{inner}>", "  ".repeat(depth + 2));
        }
        for i in e.items {
            let _ = writeln!(
                w,
                r#"{indent}<Item name="{}" value="{}" description="{}"/>"#,
                escape(i.name),
                i.value,
                escape(i.description)
            );
        }
        for (depth, element) in close.iter().enumerate() {
            let _ = writeln!(w, "{}</{element}>", "  ".repeat(close.len() - depth + 1));
        }
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
}

/// `<LogCategories>` and `<DefaultExperiment>`, which the two standards spell alike.
pub fn log_categories_and_experiment(w: &mut String, desc: &ModelDescription) {
    let _ = writeln!(w, "  <LogCategories>");
    for c in LOG_CATEGORIES {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name,
            escape(c.description)
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
    let (start, stop, step) = desc.default_experiment;
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        num(start),
        num(stop),
        num(step)
    );
}

/// ` name=".." valueReference=".." description=".." causality=".." variability=".."` and
/// `initial` where declared.
pub fn variable_attrs(v: &Variable) -> String {
    let mut w = format!(
        "name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
        escape(v.name),
        v.vr,
        escape(v.description),
        v.causality.xml_name(),
        v.variability.xml_name()
    );
    if let Some(initial) = v.initial() {
        let _ = write!(w, r#" initial="{initial}""#);
    }
    w
}

/// `declaredType`, `unit`, `min`, `max` and `start`, as attributes of the type element.
pub fn value_attrs(v: &Variable) -> String {
    let mut w = String::new();
    if let VarType::Enumeration(e) = v.ty {
        let _ = write!(w, r#" declaredType="{}""#, escape(e.name));
    }
    if let Some(u) = v.unit {
        let _ = write!(w, r#" unit="{}""#, escape(u));
    }
    if let Some(m) = v.min {
        let _ = write!(w, r#" min="{}""#, value_attr(v, m));
    }
    if let Some(m) = v.max {
        let _ = write!(w, r#" max="{}""#, value_attr(v, m));
    }
    if let Some(s) = v.start {
        let _ = write!(w, r#" start="{}""#, value_attr(v, s));
    }
    w
}

/// ` derivative=".."` on a state derivative (naming its state by `id`: FMI 2.0's 1-based
/// index, FMI 3.0's value reference) and ` nominal=".."` on a continuous state.
pub fn state_attrs(desc: &ModelDescription, v: &Variable, id: impl Fn(u32) -> u32) -> String {
    let mut w = String::new();
    if let Some(s) = desc.state_of_derivative(v.vr) {
        let _ = write!(w, r#" derivative="{}""#, id(s.state));
    }
    if let Some(s) = desc.state(v.vr) {
        let _ = write!(w, r#" nominal="{}""#, num(s.nominal));
    }
    w
}

/// The attributes `dependencies` and `dependenciesKind` of an output, naming each variable it
/// depends on by `id` (FMI 2.0: the 1-based index, FMI 3.0: the value reference).
pub fn dependency_attrs(v: &Variable, id: impl Fn(u32) -> u32) -> String {
    let deps: Vec<String> = v.depends_on.iter().map(|d| id(*d).to_string()).collect();
    let kinds = if deps.is_empty() {
        String::new()
    } else {
        format!(
            r#" dependenciesKind="{}""#,
            vec!["dependent"; deps.len()].join(" ")
        )
    };
    format!(r#" dependencies="{}"{kinds}"#, deps.join(" "))
}
