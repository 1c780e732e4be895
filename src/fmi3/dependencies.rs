//! The dependencies fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies report,
//! from the declarations `xml.rs` writes into `<ModelStructure>`: after
//! fmi3ExitInitializationMode an output's `<Output dependencies>` or a state derivative's
//! `<ContinuousStateDerivative dependencies>` (its table `depends_on`); before it, the unknown
//! as an `<InitialUnknown>`, which is written without a `dependencies`
//! attribute and so depends on every known of Initialization Mode (FMI 3.0 §2.4.8: inputs,
//! variables with initial = exact, the independent variable).

use crate::fmi::instance::{Fail, Instance, error};
use crate::fmi::state::State;
use crate::fmi::variables::Causality;

/// The independents `vr` depends on in the instance's current state.
pub fn of(inst: &Instance, vr: u32) -> Result<Vec<u32>, Fail> {
    let desc = inst.desc;
    let v = match desc.variable(vr) {
        Some(v) if v.is_computed() => v,
        Some(v) => {
            return error(format!(
                "vr {vr} ({}) is a {} and has no declared dependencies (only outputs and state \
                 derivatives do)",
                v.name,
                v.causality.xml_name()
            ));
        }
        None => {
            return error(format!("vr {vr} is not a variable of {}", desc.model_name));
        }
    };
    if matches!(inst.state, State::Instantiated | State::InitializationMode) {
        let knowns = desc
            .variables
            .iter()
            .filter(|k| k.causality == Causality::Input || k.initial() == Some("exact"))
            .map(|k| k.vr);
        Ok(knowns.chain([desc.time_vr()]).collect())
    } else {
        Ok(v.depends_on.to_vec())
    }
}
