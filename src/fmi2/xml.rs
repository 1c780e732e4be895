//! `modelDescription.xml`, written from the variable table (nothing in it is typed by hand).

use std::fmt::Write;

use super::model::{LOG_CATEGORIES, ModelDescription};
use super::units;
use super::variables::{Causality, VarType, Variable};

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
fn num(x: f64) -> String {
    format!("{x:?}")
}

fn value_attr(v: &Variable, x: f64) -> String {
    match v.ty {
        VarType::Real => num(x),
        VarType::Integer | VarType::Enumeration(_) => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).into(),
    }
}

pub fn model_description(desc: &ModelDescription) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" author="crf contributors" version="{}" generationTool="crf {} (generated from the variable table)" variableNamingConvention="flat">"#,
        escape(desc.model_name),
        desc.guid(),
        escape(desc.description),
        env!("CARGO_PKG_VERSION"),
        env!("CARGO_PKG_VERSION"),
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        desc.model_identifier
    );

    let mut used: Vec<&str> = desc.variables.iter().filter_map(|v| v.unit).collect();
    used.sort_unstable();
    used.dedup();
    let _ = writeln!(w, "  <UnitDefinitions>");
    for name in used {
        let _ = writeln!(w, "    {}", unit_element(name, ""));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");

    if !desc.enumerations.is_empty() {
        let _ = writeln!(w, "  <TypeDefinitions>");
        for e in desc.enumerations {
            let _ = writeln!(
                w,
                r#"    <SimpleType name="{}" description="{}">"#,
                escape(e.name),
                escape(e.description)
            );
            let _ = writeln!(w, "      <Enumeration>");
            for (name, value, d) in e.items {
                let _ = writeln!(
                    w,
                    r#"        <Item name="{}" value="{value}" description="{}"/>"#,
                    escape(name),
                    escape(d)
                );
            }
            let _ = writeln!(w, "      </Enumeration>");
            let _ = writeln!(w, "    </SimpleType>");
        }
        let _ = writeln!(w, "  </TypeDefinitions>");
    }

    let _ = writeln!(w, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(
            w,
            r#"    <Category name="{name}" description="{}"/>"#,
            escape(d)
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

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in desc.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = write!(
            w,
            "    <ScalarVariable name=\"{}\" valueReference=\"{}\" description=\"{}\" causality=\"{}\" variability=\"{}\"",
            escape(v.name),
            v.vr,
            escape(v.description),
            v.causality.xml_name(),
            v.variability.xml_name()
        );
        if let Some(initial) = v.initial() {
            let _ = write!(w, r#" initial="{initial}""#);
        }
        let _ = write!(w, ">\n      <{}", v.ty.xml_name());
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
        let _ = writeln!(w, "/>\n    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    // ModelStructure indices are 1-based positions in ModelVariables; vr = position − 1.
    let index = |vr: u32| vr + 1;
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<&Variable> = desc
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .collect();
    let _ = writeln!(w, "    <Outputs>");
    for v in &outputs {
        let deps: Vec<String> = v.depends_on.iter().map(|d| index(*d).to_string()).collect();
        let kinds = if deps.is_empty() {
            String::new()
        } else {
            format!(
                r#" dependenciesKind="{}""#,
                vec!["dependent"; deps.len()].join(" ")
            )
        };
        let _ = writeln!(
            w,
            r#"      <Unknown index="{}" dependencies="{}"{kinds}/>"#,
            index(v.vr),
            deps.join(" ")
        );
    }
    let _ = writeln!(w, "    </Outputs>");
    // Initial outputs depend on the parameters too: no dependencies attribute means "all".
    let _ = writeln!(w, "    <InitialUnknowns>");
    for v in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, index(v.vr));
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
