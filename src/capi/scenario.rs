//! A scenario's parameter structs: the TOML text a campaign draws (`crf_campaign_scenario`) or
//! `crf scenario` prints, turned into what `crf_plant_create` and `crf_controller_create` take,
//! so a caller that writes its own loop runs the very scenario `crf_simulate` runs. Parses
//! text and allocates; keep it out of a real-time loop.

use std::ffi::c_char;

use super::campaign::{invalid, scenario_in};
use super::controller_params::CrfControllerParams;
use super::ffi::{self, entry};
use super::plant_params::CrfPlantParams;
use super::status::CrfStatus;

/// Parses a scenario (TOML text, as `crf scenario` prints; keys it leaves out keep the paper
/// scenario's values, so `""` is the paper scenario) and writes its plant parameters, its
/// controller parameters (`algorithm` 0 keeps the scenario's controller, a `CrfAlgorithm`
/// replaces it), its end time t_end (s) and its sampling period T (s). Each output may be NULL
/// when not wanted. A scenario that does not parse or validate returns
/// `CRF_ERR_INVALID_PARAMETER` with the field and value in the message; on any error nothing
/// is written.
///
/// # Safety
/// `scenario` must be NULL or a NUL-terminated string; `plant`, `controller`, `t_end` and
/// `sample_period` must each be NULL or point to a writable, aligned value of its type.
/// Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_scenario_params(
    scenario: *const c_char,
    algorithm: i32,
    plant: *mut CrfPlantParams,
    controller: *mut CrfControllerParams,
    t_end: *mut f64,
    sample_period: *mut f64,
) -> CrfStatus {
    entry(|| {
        ffi::check_optional(plant, "plant")?;
        ffi::check_optional(controller, "controller")?;
        ffi::check_optional(t_end, "t_end")?;
        ffi::check_optional(sample_period, "sample_period")?;
        let s = unsafe { scenario_in(scenario, algorithm) }?;
        // The algorithm override is applied after the parse's validation.
        s.validate().map_err(|e| invalid(&e))?;
        unsafe {
            ffi::write(plant, (&s.plant).into());
            ffi::write(controller, (&s.controller).into());
            ffi::write(t_end, s.t_end);
            ffi::write(sample_period, s.sample_period);
        }
        Ok(())
    })
}
