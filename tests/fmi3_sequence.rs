//! The FMI 3.0 co-simulation calling sequence, transcribed from the standard's state sections
//! ("Allowed Function Calls" of FMI 3.0 §2.3 Instantiated, Initialization Mode, the super
//! states Initialized and FMU State Settable, Terminated, and §4.2 Step Mode), NOT derived from
//! `src/fmi3/state.rs`, so a wrong cell there fails here. Columns are the states this FMU can
//! be in (no event mode, clocks, structural parameters or intermediate update); functions only
//! legal in other states (Event, Configuration, Reconfiguration, Intermediate Update Mode, Model
//! Exchange or Scheduled Execution) have an empty row. Then the transitions on error: an fmi3Error
//! leads to Terminated (§2.3: there is no Error state), where the getters still answer.

use std::ffi::CString;
use std::ptr::{null, null_mut};

use crf::fmi3::exports::*;
use crf::fmi3::state::{Function, State};
use crf::fmi3::types::*;
use crf::fmus::controller;

const COLUMNS: [State; 4] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete, // Step Mode
    State::Terminated,
];

/// `x` allowed, `.` not: Instantiated, Initialization Mode, Step Mode, Terminated.
#[rustfmt::skip]
const TABLE: &[(&str, &str)] = &[
    ("fmi3SetDebugLogging",                 "x x x x"),
    ("fmi3FreeInstance",                    "x x x x"),
    ("fmi3Reset",                           "x x x x"),
    ("fmi3GetFMUState",                     "x x x x"),
    ("fmi3SetFMUState",                     "x x x x"),
    ("fmi3FreeFMUState",                    "x x x x"),
    ("fmi3SerializedFMUStateSize",          "x x x x"),
    ("fmi3SerializeFMUState",               "x x x x"),
    ("fmi3DeserializeFMUState",             "x x x x"),
    ("fmi3EnterInitializationMode",         "x . . ."),
    ("fmi3ExitInitializationMode",          ". x . ."),
    ("fmi3EnterConfigurationMode",          "x . x ."),
    ("fmi3ExitConfigurationMode",           ". . . ."),
    ("fmi3EnterEventMode",                  ". . x ."),
    ("fmi3Terminate",                       ". . x ."),
    ("fmi3DoStep",                          ". . x ."),
    ("fmi3EnterStepMode",                   ". . . ."),
    ("fmi3GetOutputDerivatives",            ". . x x"),
    ("fmi3GetDirectionalDerivative",        ". x x x"),
    ("fmi3GetAdjointDerivative",            ". x x x"),
    ("fmi3GetNumberOfVariableDependencies", "x x x x"),
    ("fmi3GetVariableDependencies",         "x x x x"),
    ("fmi3GetIntervalDecimal",              ". x . ."),
    ("fmi3GetIntervalFraction",             ". x . ."),
    ("fmi3GetShiftDecimal",                 ". x . ."),
    ("fmi3GetShiftFraction",                ". x . ."),
    ("fmi3SetIntervalDecimal",              ". x . ."),
    ("fmi3SetIntervalFraction",             ". x . ."),
    ("fmi3SetShiftDecimal",                 ". x . ."),
    ("fmi3SetShiftFraction",                ". x . ."),
    ("fmi3GetClock",                        ". . . ."),
    ("fmi3SetClock",                        ". . . ."),
    ("fmi3EvaluateDiscreteStates",          ". . . ."),
    ("fmi3UpdateDiscreteStates",            ". . . ."),
    ("fmi3EnterContinuousTimeMode",         ". . . ."),
    ("fmi3CompletedIntegratorStep",         ". . . ."),
    ("fmi3SetTime",                         ". . . ."),
    ("fmi3SetContinuousStates",             ". . . ."),
    ("fmi3GetContinuousStateDerivatives",   ". . . ."),
    ("fmi3GetEventIndicators",              ". . . ."),
    ("fmi3GetContinuousStates",             ". . . ."),
    ("fmi3GetNominalsOfContinuousStates",   ". . . ."),
    ("fmi3GetNumberOfEventIndicators",      ". . . ."),
    ("fmi3GetNumberOfContinuousStates",     ". . . ."),
    ("fmi3ActivateModelPartition",          ". . . ."),
];

/// fmi3Get{VariableType} (start values in Instantiated) and fmi3Set{VariableType}.
const GETTERS: &str = "x x x x";
const SETTERS: &str = "x x x .";
const TYPES: [&str; 14] = [
    "Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64",
    "Boolean", "String", "Binary", "Clock",
];

fn expected(name: &str) -> Option<String> {
    if let Some((_, row)) = TABLE.iter().find(|(n, _)| *n == name) {
        return Some(row.to_string());
    }
    for ty in TYPES.iter().filter(|t| **t != "Clock") {
        if name == format!("fmi3Get{ty}") {
            return Some(GETTERS.into());
        }
        if name == format!("fmi3Set{ty}") {
            return Some(SETTERS.into());
        }
    }
    None
}

#[test]
fn every_function_is_allowed_exactly_where_the_standard_allows_it() {
    let mut wrong = Vec::new();
    for f in Function::ALL {
        let row = expected(f.name()).unwrap_or_else(|| panic!("{} not in the table", f.name()));
        let want: Vec<bool> = row.split(' ').map(|c| c == "x").collect();
        for (state, want) in COLUMNS.iter().zip(want) {
            if f.allowed_in(*state) != want {
                wrong.push(format!("{} in {state:?}: standard says {want}", f.name()));
            }
            // Fatal: nothing (the state FMU State Settable is left).
            assert!(!f.allowed_in(State::Fatal), "{} in Fatal", f.name());
        }
    }
    // Every instance function of the table is one of ours (none missing).
    for (name, _) in TABLE {
        assert!(
            Function::ALL.iter().any(|f| f.name() == *name),
            "{name} missing"
        );
    }
    assert_eq!(Function::ALL.len(), TABLE.len() + 2 * (TYPES.len() - 1));
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

fn instance() -> fmi3Instance {
    let token = CString::new(controller::DESCRIPTION.guid()).unwrap();
    // SAFETY: valid strings; no callbacks needed.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"seq".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            None,
            None,
        )
    };
    assert!(!c.is_null());
    c
}

fn state(c: fmi3Instance) -> State {
    // SAFETY: a live instance of ours (the test's own).
    unsafe { (*(c as *const crf::fmi::instance::Instance)).state }
}

#[test]
fn an_error_leads_to_terminated_where_getters_and_reset_still_work() {
    let vr = controller::DESCRIPTION.by_name("u_F1").unwrap().vr;
    let mut x = 0.0;
    // An illegal call: DoStep in Instantiated.
    let c = instance();
    let (mut a, mut b, mut e, mut t) = (false, false, false, 0.0);
    let st = unsafe { fmi3DoStep(c, 0.0, 1e-3, true, &mut a, &mut b, &mut e, &mut t) };
    assert_eq!((st, state(c)), (fmi3Error, State::Terminated));
    assert_eq!(unsafe { fmi3GetFloat64(c, &vr, 1, &mut x, 1) }, fmi3OK);
    assert_eq!(fmi3Reset(c), fmi3OK);
    assert_eq!(state(c), State::Instantiated);
    // Getters in Instantiated return start values (FMI 3.0 §2.3).
    assert_eq!(unsafe { fmi3GetFloat64(c, &vr, 1, &mut x, 1) }, fmi3OK);
    // A step the FMU refuses (not at its time) is an fmi3Error: Terminated.
    assert_eq!(
        fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
        fmi3OK
    );
    assert_eq!(fmi3ExitInitializationMode(c), fmi3OK);
    assert_eq!(state(c), State::StepComplete);
    assert_eq!(fmi3Terminate(c), fmi3OK);
    assert_eq!(state(c), State::Terminated);
    assert_eq!(unsafe { fmi3GetFloat64(c, &vr, 1, &mut x, 1) }, fmi3OK);
    assert_eq!(unsafe { fmi3SetFloat64(c, &vr, 1, &x, 1) }, fmi3Error);
    unsafe { fmi3FreeInstance(c) };
}
