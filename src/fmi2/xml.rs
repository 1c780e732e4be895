//! `modelDescription.xml` for FMI 2.0, written from the variable table (nothing in it is typed
//! by hand); the pieces both standards share are in `crate::fmi::xml`.

use std::fmt::Write;

use super::model::ModelDescription;
use super::variables::{Causality, Variable};
use crate::fmi::xml::{
    dependency_attrs, log_categories_and_experiment, unit_definitions, value_attrs, variable_attrs,
};
pub use crate::fmi::xml::{escape, unit_element};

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

    unit_definitions(w, desc);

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

    log_categories_and_experiment(w, desc);

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in desc.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            w,
            "    <ScalarVariable {}>\n      <{}{}/>\n    </ScalarVariable>",
            variable_attrs(v),
            v.ty.xml_name(),
            value_attrs(v)
        );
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
        let _ = writeln!(
            w,
            r#"      <Unknown index="{}"{}/>"#,
            index(v.vr),
            dependency_attrs(v, index)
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
