//! `modelDescription.xml` for FMI 2.0, written from the variable table (nothing in it is typed
//! by hand); the pieces both standards share are in `crate::fmi::xml`.

use std::fmt::Write;

use crate::fmi::model::ModelDescription;
use crate::fmi::variables::Variable;
use crate::fmi::xml::{
    dependency_attrs, header, log_categories_and_experiment, state_attrs, type_definitions,
    unit_definitions, value_attrs, variable_attrs,
};
pub use crate::fmi::xml::{escape, unit_element};

pub fn model_description(desc: &ModelDescription) -> String {
    let mut x = String::new();
    let w = &mut x;
    let has_me = desc.model_exchange.is_some();
    // The models have no event indicators: nothing is discontinuous in the states.
    let extra = if has_me {
        r#" numberOfEventIndicators="0""#
    } else {
        ""
    };
    header(w, desc, "2.0", "guid", extra);
    if has_me {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{}" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
            desc.model_identifier
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        desc.model_identifier
    );

    unit_definitions(w, desc);

    type_definitions(
        w,
        desc,
        &["SimpleType", "Enumeration"],
        &["Enumeration", "SimpleType"],
    );

    log_categories_and_experiment(w, desc);

    // ModelStructure indices (and `derivative`) are 1-based positions in ModelVariables,
    // which the value references follow but for the one FMI 3.0's time holds.
    let index = |vr: u32| {
        let position = desc.variables.iter().position(|v| v.vr == vr);
        position.expect("a dependency names a variable of the table") as u32 + 1
    };
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in desc.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        let _ = writeln!(
            w,
            "    <ScalarVariable {}>\n      <{}{}{}/>\n    </ScalarVariable>",
            variable_attrs(v),
            v.ty.xml_name(),
            value_attrs(v),
            state_attrs(desc, v, index)
        );
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<&Variable> = desc.outputs().collect();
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
    let derivatives: Vec<&Variable> = desc
        .states()
        .iter()
        .filter_map(|s| desc.variable(s.derivative))
        .collect();
    if !derivatives.is_empty() {
        let _ = writeln!(w, "    <Derivatives>");
        for v in &derivatives {
            let _ = writeln!(
                w,
                r#"      <Unknown index="{}"{}/>"#,
                index(v.vr),
                dependency_attrs(v, index)
            );
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    // Initial outputs and derivatives depend on the parameters too: no dependencies attribute
    // means "all".
    let _ = writeln!(w, "    <InitialUnknowns>");
    for v in outputs.iter().chain(&derivatives) {
        let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, index(v.vr));
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
