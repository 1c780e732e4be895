//! `modelDescription.xml` for FMI 3.0, from the same variable table as FMI 2.0's: same names,
//! value references, units, starts, descriptions, causalities, variabilities and dependencies,
//! in FMI 3.0's layout (typed variable elements, dependencies by value reference). The
//! capability flags say exactly what `crate::fmi3::exports` implements (docs/fmi3.md §2).

use std::fmt::Write;

use crate::fmi::Standard;
use crate::fmi::model::ModelDescription;
use crate::fmi::variables::Variable;
use crate::fmi::xml::{
    dependency_attrs, header, log_categories_and_experiment, state_attrs, type_definitions,
    unit_definitions, value_attrs, variable_attrs,
};

pub fn model_description(desc: &ModelDescription) -> String {
    let mut x = String::new();
    let w = &mut x;
    header(w, desc, "3.0", "instantiationToken", "");
    if desc.model_exchange.is_some() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>"#,
            desc.model_identifier
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        desc.model_identifier
    );
    unit_definitions(w, desc);
    type_definitions(w, desc, &["EnumerationType"], &["EnumerationType"]);
    log_categories_and_experiment(w, desc);

    let _ = writeln!(w, "  <ModelVariables>");
    for v in desc.variables {
        let _ = writeln!(
            w,
            "    <{} {}{}{}/>",
            v.ty.type_name(Standard::Fmi3),
            variable_attrs(v),
            value_attrs(v),
            state_attrs(desc, v, |vr| vr)
        );
    }
    // FMI 3.0 requires exactly one independent variable; it is not in the table (FMI 2.0 has
    // none) and keeps the value reference it was released with, `ModelDescription::time_vr`,
    // which the table's rows skip.
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{}" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
        desc.time_vr()
    );
    let _ = writeln!(w, "  </ModelVariables>");

    // FMI 3.0 names dependencies by value reference, not by index.
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<&Variable> = desc.outputs().collect();
    for v in &outputs {
        let _ = writeln!(
            w,
            r#"    <Output valueReference="{}"{}/>"#,
            v.vr,
            dependency_attrs(v, |vr| vr)
        );
    }
    let derivatives: Vec<&Variable> = desc
        .states()
        .iter()
        .filter_map(|s| desc.variable(s.derivative))
        .collect();
    for v in &derivatives {
        let _ = writeln!(
            w,
            r#"    <ContinuousStateDerivative valueReference="{}"{}/>"#,
            v.vr,
            dependency_attrs(v, |vr| vr)
        );
    }
    // Initial outputs and derivatives depend on the parameters too: no dependencies attribute
    // means "all".
    for v in outputs.iter().chain(&derivatives) {
        let _ = writeln!(w, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
