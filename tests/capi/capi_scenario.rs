//! `crf_scenario_params`: the structs it writes convert (`to_core`) to the very parameters of the
//! parsed `Scenario`, for the paper scenario and drawn fault scenarios, with the algorithm
//! override; bad input returns a status with the reason and writes nothing.

use std::ffi::{CStr, CString};
use std::mem::MaybeUninit;

use crf::capi::*;
use crf::control::Algorithm;
use crf::sim::Scenario;
use crf::sim::campaign::Draw;

fn last_error() -> String {
    unsafe { CStr::from_ptr(crf_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

/// What `crf_scenario_params` writes for `text` and `algorithm`.
fn params(text: &str, algorithm: i32) -> (CrfPlantParams, CrfControllerParams, f64, f64) {
    let text = CString::new(text).unwrap();
    let mut plant = MaybeUninit::<CrfPlantParams>::zeroed();
    let mut controller = MaybeUninit::<CrfControllerParams>::zeroed();
    let (mut t_end, mut period) = (f64::NAN, f64::NAN);
    let status = unsafe {
        crf_scenario_params(
            text.as_ptr(),
            algorithm,
            plant.as_mut_ptr(),
            controller.as_mut_ptr(),
            &mut t_end,
            &mut period,
        )
    };
    assert_eq!(status, CrfStatus::CRF_OK, "{}", last_error());
    unsafe { (plant.assume_init(), controller.assume_init(), t_end, period) }
}

fn check(text: &str, algorithm: Option<Algorithm>) {
    let mut s = Scenario::from_toml(text).unwrap();
    if let Some(a) = algorithm {
        s.controller.algorithm = a;
    }
    let (plant, controller, t_end, period) = params(text, algorithm.map_or(0, |a| a as i32));
    assert_eq!(plant.to_core().unwrap(), s.plant);
    assert_eq!(controller.to_core().unwrap(), s.controller);
    assert_eq!(t_end.to_bits(), s.t_end.to_bits());
    assert_eq!(period.to_bits(), s.sample_period.to_bits());
}

#[test]
fn the_structs_are_the_parsed_scenarios_params() {
    // "" keeps every default: the paper scenario.
    check("", None);
    assert_eq!(
        params("", 0).0.to_core().unwrap(),
        Scenario::default().plant
    );
    check("t_end = 2.5\nsample_period = 0.002\n", None);
    for index in 0..8 {
        for a in [Algorithm::Aftc, Algorithm::Pid, Algorithm::Afftc] {
            let text = Draw::new(7, index, 3.0)
                .scenario(7, 3.0, Algorithm::Aftc)
                .to_toml();
            check(&text, Some(a));
        }
    }
}

#[test]
fn algorithm_zero_keeps_the_scenarios_controller() {
    let text = Draw::new(3, 1, 3.0)
        .scenario(3, 3.0, Algorithm::Afftc)
        .to_toml();
    let (_, controller, _, _) = params(&text, 0);
    assert_eq!(controller.algorithm, Algorithm::Afftc as i32);
    let (_, controller, _, _) = params(&text, Algorithm::Pid as i32);
    assert_eq!(controller.algorithm, Algorithm::Pid as i32);
}

#[test]
fn every_output_may_be_null() {
    let text = CString::new("t_end = 4.0\n").unwrap();
    let mut t_end = 0.0;
    let null: *mut f64 = std::ptr::null_mut();
    let status = unsafe {
        crf_scenario_params(text.as_ptr(), 0, null.cast(), null.cast(), &mut t_end, null)
    };
    assert_eq!(status, CrfStatus::CRF_OK, "{}", last_error());
    assert_eq!(t_end, 4.0);
}

#[test]
fn bad_input_is_refused_with_the_reason_and_nothing_written() {
    let mut t_end = -1.0;
    let mut plant = MaybeUninit::<CrfPlantParams>::zeroed();
    let null: *mut f64 = std::ptr::null_mut();
    let call = |text: &CStr, a: i32, t_end: &mut f64, plant: *mut CrfPlantParams| unsafe {
        crf_scenario_params(text.as_ptr(), a, plant, null.cast(), t_end, null)
    };
    let bad = CString::new("plant.mass_factor = -1.0\n").unwrap();
    assert_eq!(
        call(&bad, 0, &mut t_end, plant.as_mut_ptr()),
        CrfStatus::CRF_ERR_INVALID_PARAMETER
    );
    assert!(last_error().contains("mass_factor"), "{}", last_error());
    let unknown = CString::new("plant.mass = 1.0\n").unwrap();
    assert_eq!(
        call(&unknown, 0, &mut t_end, plant.as_mut_ptr()),
        CrfStatus::CRF_ERR_INVALID_PARAMETER
    );
    assert!(last_error().contains("plant.mass"), "{}", last_error());
    let good = CString::new("").unwrap();
    assert_eq!(
        call(&good, 9, &mut t_end, plant.as_mut_ptr()),
        CrfStatus::CRF_ERR_INVALID_ARGUMENT
    );
    assert!(last_error().contains("algorithm = 9"), "{}", last_error());
    assert_eq!(t_end, -1.0);
    let zeroed: CrfPlantParams = unsafe { MaybeUninit::zeroed().assume_init() };
    assert_eq!(unsafe { plant.assume_init() }, zeroed);
    let status =
        unsafe { crf_scenario_params(std::ptr::null(), 0, null.cast(), null.cast(), null, null) };
    assert_eq!(status, CrfStatus::CRF_ERR_NULL_POINTER);
    assert_eq!(last_error(), "scenario is NULL");
}
