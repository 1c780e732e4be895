//! The FMI 2.0 co-simulation calling-sequence table (FMI 2.0.x §4.2.4, "State Machine of Calling
//! Sequence from Master to Slave"), transcribed from the standard and NOT derived from
//! `src/fmi2/state.rs`, so the tests built on it can catch a wrong entry there. Footnoted cells
//! ("for a variable with causality = input", "always, but retrieved values are usable for
//! debugging only") count as allowed: the footnotes restrict which variables or how the values
//! may be used, not whether the call is legal in that state.
//!
//! Also one call per function with valid arguments, and the statuses this FMU documents for a
//! legal call (docs/reliability.md §1).

use std::ptr::{null, null_mut};

use crf::fmi::instance::Instance;
use crf::fmi::model::ModelDescription;
use crf::fmi::variables::{Access, Causality};
use crf::fmi2::exports::*;
use crf::fmi2::state::State;
use crf::fmi2::types::*;

/// The table's columns, in the standard's order (start/end, where only fmi2Instantiate and the
/// two platform queries are legal, is not an instance state).
pub const COLUMNS: [State; 9] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepInProgress,
    State::StepFailed,
    State::StepCanceled,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// One row per instance function: `x` allowed, `.` not, in the order of [`COLUMNS`]:
/// instantiated, initialization mode, stepComplete, stepInProgress, stepFailed, stepCanceled,
/// terminated, error, fatal.
#[rustfmt::skip]
pub const TABLE: &[(&str, &str)] = &[
    //                                 Ins Ini SCo SIP SFa SCa Ter Err Fat
    ("fmi2SetDebugLogging",          "x   x   x   x   x   x   x   x   ."),
    ("fmi2FreeInstance",             "x   x   x   .   x   x   x   x   ."),
    ("fmi2SetupExperiment",          "x   .   .   .   .   .   .   .   ."),
    ("fmi2EnterInitializationMode",  "x   .   .   .   .   .   .   .   ."),
    ("fmi2ExitInitializationMode",   ".   x   .   .   .   .   .   .   ."),
    ("fmi2Terminate",                ".   .   x   .   x   .   .   .   ."),
    ("fmi2Reset",                    "x   x   x   .   x   x   x   x   ."),
    ("fmi2GetReal",                  ".   x   x   .   x   x   x   x   ."),
    ("fmi2GetInteger",               ".   x   x   .   x   x   x   x   ."),
    ("fmi2GetBoolean",               ".   x   x   .   x   x   x   x   ."),
    ("fmi2GetString",                ".   x   x   .   x   x   x   x   ."),
    ("fmi2SetReal",                  "x   x   x   .   .   .   .   .   ."),
    ("fmi2SetInteger",               "x   x   x   .   .   .   .   .   ."),
    ("fmi2SetBoolean",               "x   x   x   .   .   .   .   .   ."),
    ("fmi2SetString",                "x   x   x   .   .   .   .   .   ."),
    ("fmi2GetFMUstate",              "x   x   x   .   x   x   x   x   ."),
    ("fmi2SetFMUstate",              "x   x   x   .   x   x   x   x   ."),
    ("fmi2FreeFMUstate",             "x   x   x   .   x   x   x   x   ."),
    ("fmi2SerializedFMUstateSize",   "x   x   x   .   x   x   x   x   ."),
    ("fmi2SerializeFMUstate",        "x   x   x   .   x   x   x   x   ."),
    ("fmi2DeSerializeFMUstate",      "x   x   x   .   x   x   x   x   ."),
    ("fmi2GetDirectionalDerivative", ".   x   x   .   x   x   x   x   ."),
    ("fmi2SetRealInputDerivatives",  "x   x   x   .   .   .   .   .   ."),
    ("fmi2GetRealOutputDerivatives", ".   .   x   .   x   x   x   x   ."),
    ("fmi2DoStep",                   ".   .   x   .   .   .   .   .   ."),
    ("fmi2CancelStep",               ".   .   .   x   .   .   .   .   ."),
    ("fmi2GetStatus",                ".   .   x   x   x   .   x   .   ."),
    ("fmi2GetRealStatus",            ".   .   x   x   x   .   x   .   ."),
    ("fmi2GetIntegerStatus",         ".   .   x   x   x   .   x   .   ."),
    ("fmi2GetBooleanStatus",         ".   .   x   x   x   .   x   .   ."),
    ("fmi2GetStringStatus",          ".   .   x   x   x   .   x   .   ."),
];

pub fn allowed(function: &str, state: State) -> bool {
    let (_, row) = TABLE
        .iter()
        .find(|(f, _)| *f == function)
        .unwrap_or_else(|| panic!("{function} is not in the table"));
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells.len(), COLUMNS.len(), "row of {function}");
    let col = COLUMNS.iter().position(|s| *s == state).unwrap();
    match cells[col] {
        "x" => true,
        "." => false,
        other => panic!("bad cell {other:?} in the row of {function}"),
    }
}

/// The standard's verdict in `state` by the Co-Simulation table where it has that state, else
/// by the Model Exchange one (the tables agree on the states they share for the functions
/// both interface types have).
pub fn allowed_in_either(function: &str, state: State) -> bool {
    standard_allows(!COLUMNS.contains(&state), function, state)
}

/// The instance's state, read through the rlib (tests only: the C API has no such query).
///
/// # Safety
/// `c` is a live instance from `fmi2Instantiate`.
pub unsafe fn state_of(c: fmi2Component) -> State {
    // SAFETY: per the contract.
    unsafe { (*(c as *const Instance)).state }
}

/// Ready-made arguments for the calls that need an FMU state or a serialised one: a state of
/// the same model taken in StepComplete at t = 1 ms, by a helper instance that owns it.
pub struct StateArgs {
    pub helper: fmi2Component,
    pub bytes: Vec<u8>,
}

/// An FMU state a call left behind, and the instance that owns it (only that one may free it).
pub struct Created {
    pub owner: fmi2Component,
    pub state: fmi2FMUstate,
}

impl Created {
    /// Frees the state through its owner.
    ///
    /// # Safety
    /// The owner is a live instance.
    pub unsafe fn free(mut self) -> fmi2Status {
        // SAFETY: per the contract.
        unsafe { fmi2FreeFMUstate(self.owner, &mut self.state) }
    }
}

/// What the call returned and, for the calls that create an FMU state, what to free.
pub struct Called {
    pub status: Option<fmi2Status>,
    pub created: Option<Created>,
}

/// A first variable of the model with the given access and causality.
pub fn first(desc: &ModelDescription, access: Access, causality: Causality) -> u32 {
    desc.variables
        .iter()
        .find(|v| v.ty.access() == access && v.causality == causality)
        .unwrap_or_else(|| panic!("{}: no {access:?} {causality:?}", desc.model_name))
        .vr
}

/// Calls `function` on `c` with valid arguments. `t` is the instance's current time (for
/// fmi2DoStep). A fresh FMU state object for fmi2SetFMUstate / fmi2FreeFMUstate and the
/// serialisation calls holds the state of `args`: an FMU state is valid only in the instance
/// that made it, so it is deserialised into `c` where `c`'s state allows that; elsewhere the
/// call under test is an illegal call sequence whatever its arguments, and the helper's own
/// state object is passed.
///
/// # Safety
/// `c` is a live instance (or freed by this very call: fmi2FreeInstance).
pub unsafe fn call_valid(
    function: &str,
    c: fmi2Component,
    desc: &ModelDescription,
    t: f64,
    args: &StateArgs,
) -> Called {
    let input = first(desc, Access::Real, Causality::Input);
    let output = first(desc, Access::Real, Causality::Output);
    let integer = desc
        .variables
        .iter()
        .find(|v| v.ty.access() == Access::Integer)
        .map(|v| v.vr);
    let fresh = || {
        let mut s: fmi2FMUstate = null_mut();
        // SAFETY: `c` and the helper are live; the bytes are the helper's state.
        unsafe {
            if allowed_in_either("fmi2DeSerializeFMUstate", state_of(c)) {
                let bytes = args.bytes.as_ptr() as *const fmi2Byte;
                let st = fmi2DeSerializeFMUstate(c, bytes, args.bytes.len(), &mut s);
                assert_eq!(st, fmi2OK);
                Created { owner: c, state: s }
            } else {
                assert_eq!(fmi2GetFMUstate(args.helper, &mut s), fmi2OK);
                Created {
                    owner: args.helper,
                    state: s,
                }
            }
        }
    };
    // The continuous states (none in the controller), and room for them.
    let nx = desc.states().len();
    let mut xs = vec![0.0; nx];
    let mut created = None;
    // SAFETY: every pointer below points to live, sized, aligned local data.
    let status = unsafe {
        match function {
            "fmi2SetDebugLogging" => Some(fmi2SetDebugLogging(c, 0, 0, null())),
            "fmi2FreeInstance" => {
                fmi2FreeInstance(c);
                None
            }
            "fmi2SetupExperiment" => Some(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)),
            "fmi2EnterInitializationMode" => Some(fmi2EnterInitializationMode(c)),
            "fmi2ExitInitializationMode" => Some(fmi2ExitInitializationMode(c)),
            "fmi2Terminate" => Some(fmi2Terminate(c)),
            "fmi2Reset" => Some(fmi2Reset(c)),
            "fmi2GetReal" => {
                let mut x = 0.0;
                Some(fmi2GetReal(c, &output, 1, &mut x))
            }
            "fmi2GetInteger" => {
                let mut i = 0;
                Some(match integer {
                    Some(vr) => fmi2GetInteger(c, &vr, 1, &mut i),
                    None => fmi2GetInteger(c, null(), 0, null_mut()),
                })
            }
            // No Boolean/String variables are needed to exercise the state check: nvr = 0 is a
            // valid call.
            "fmi2GetBoolean" => Some(fmi2GetBoolean(c, null(), 0, null_mut())),
            "fmi2GetString" => Some(fmi2GetString(c, null(), 0, null_mut())),
            "fmi2SetReal" => Some(fmi2SetReal(c, &input, 1, &0.25)),
            "fmi2SetInteger" => Some(fmi2SetInteger(c, null(), 0, null())),
            "fmi2SetBoolean" => Some(fmi2SetBoolean(c, null(), 0, null())),
            "fmi2SetString" => Some(fmi2SetString(c, null(), 0, null())),
            "fmi2GetFMUstate" => {
                let mut s: fmi2FMUstate = null_mut();
                let st = fmi2GetFMUstate(c, &mut s);
                if !s.is_null() {
                    created = Some(Created { owner: c, state: s });
                }
                Some(st)
            }
            "fmi2SetFMUstate" => {
                let s = fresh();
                let st = fmi2SetFMUstate(c, s.state);
                created = Some(s);
                Some(st)
            }
            "fmi2FreeFMUstate" => {
                let mut s = fresh();
                let st = fmi2FreeFMUstate(c, &mut s.state);
                if !s.state.is_null() {
                    created = Some(s);
                }
                Some(st)
            }
            "fmi2SerializedFMUstateSize" => {
                let s = fresh();
                let mut n = 0usize;
                let st = fmi2SerializedFMUstateSize(c, s.state, &mut n);
                created = Some(s);
                Some(st)
            }
            "fmi2SerializeFMUstate" => {
                let s = fresh();
                let mut buf = vec![0 as fmi2Byte; args.bytes.len()];
                let st = fmi2SerializeFMUstate(c, s.state, buf.as_mut_ptr(), buf.len());
                created = Some(s);
                Some(st)
            }
            "fmi2DeSerializeFMUstate" => {
                let mut s: fmi2FMUstate = null_mut();
                let st = fmi2DeSerializeFMUstate(
                    c,
                    args.bytes.as_ptr() as *const fmi2Byte,
                    args.bytes.len(),
                    &mut s,
                );
                if !s.is_null() {
                    created = Some(Created { owner: c, state: s });
                }
                Some(st)
            }
            "fmi2GetDirectionalDerivative" => {
                let mut dv = 0.0;
                Some(fmi2GetDirectionalDerivative(
                    c, &output, 1, &input, 1, &1.0, &mut dv,
                ))
            }
            "fmi2SetRealInputDerivatives" => {
                Some(fmi2SetRealInputDerivatives(c, &input, 1, &1, &0.0))
            }
            "fmi2GetRealOutputDerivatives" => {
                let mut d = 0.0;
                Some(fmi2GetRealOutputDerivatives(c, &output, 1, &1, &mut d))
            }
            "fmi2DoStep" => Some(fmi2DoStep(c, t, 1e-3, 0)),
            "fmi2CancelStep" => Some(fmi2CancelStep(c)),
            "fmi2GetStatus" => {
                let mut s = fmi2OK;
                Some(fmi2GetStatus(c, fmi2DoStepStatus, &mut s))
            }
            "fmi2GetRealStatus" => {
                let mut x = 0.0;
                Some(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut x))
            }
            "fmi2GetIntegerStatus" => {
                let mut i = 0;
                Some(fmi2GetIntegerStatus(c, fmi2DoStepStatus, &mut i))
            }
            "fmi2GetBooleanStatus" => {
                let mut b = 0;
                Some(fmi2GetBooleanStatus(c, fmi2Terminated, &mut b))
            }
            "fmi2GetStringStatus" => {
                let mut s: fmi2String = null();
                Some(fmi2GetStringStatus(c, fmi2PendingStatus, &mut s))
            }
            "fmi2EnterEventMode" => Some(fmi2EnterEventMode(c)),
            "fmi2NewDiscreteStates" => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: fmi2False,
                    terminateSimulation: fmi2False,
                    nominalsOfContinuousStatesChanged: fmi2False,
                    valuesOfContinuousStatesChanged: fmi2False,
                    nextEventTimeDefined: fmi2False,
                    nextEventTime: 0.0,
                };
                Some(fmi2NewDiscreteStates(c, &mut info))
            }
            "fmi2EnterContinuousTimeMode" => Some(fmi2EnterContinuousTimeMode(c)),
            "fmi2CompletedIntegratorStep" => {
                let (mut event, mut terminate) = (fmi2False, fmi2False);
                Some(fmi2CompletedIntegratorStep(
                    c,
                    fmi2True,
                    &mut event,
                    &mut terminate,
                ))
            }
            "fmi2SetTime" => Some(fmi2SetTime(c, t)),
            "fmi2SetContinuousStates" => Some(fmi2SetContinuousStates(c, xs.as_ptr(), nx)),
            "fmi2GetEventIndicators" => Some(fmi2GetEventIndicators(c, null_mut(), 0)),
            "fmi2GetContinuousStates" => Some(fmi2GetContinuousStates(c, xs.as_mut_ptr(), nx)),
            "fmi2GetDerivatives" => Some(fmi2GetDerivatives(c, xs.as_mut_ptr(), nx)),
            "fmi2GetNominalsOfContinuousStates" => {
                Some(fmi2GetNominalsOfContinuousStates(c, xs.as_mut_ptr(), nx))
            }
            other => panic!("no call for {other}"),
        }
    };
    Called { status, created }
}

/// The status a legal call with valid arguments returns here, and the text its message must
/// hold when that status is not fmi2OK (capabilities this FMU declares absent, status kinds that
/// need a pending step).
pub fn documented(function: &str) -> (fmi2Status, &'static str) {
    match function {
        "fmi2GetDirectionalDerivative" => (fmi2Error, "providesDirectionalDerivative"),
        "fmi2SetRealInputDerivatives" => (fmi2Error, "canInterpolateInputs"),
        "fmi2GetRealOutputDerivatives" => (fmi2Error, "maxOutputDerivativeOrder"),
        "fmi2GetStatus" | "fmi2GetStringStatus" => (fmi2Discard, "fmi2Pending"),
        "fmi2GetIntegerStatus" => (fmi2Error, "defines no Integer status"),
        _ => (fmi2OK, ""),
    }
}

/// The state a legal call leads to from `from` (FMI 2.0 §4.2.4 transitions). For
/// fmi2SetFMUstate: the state the restored FMU state was taken in (StepComplete, see
/// [`StateArgs`]).
pub fn next_state(function: &str, from: State) -> State {
    match function {
        "fmi2EnterInitializationMode" => State::InitializationMode,
        "fmi2ExitInitializationMode" | "fmi2DoStep" | "fmi2SetFMUstate" => State::StepComplete,
        "fmi2Terminate" => State::Terminated,
        "fmi2Reset" => State::Instantiated,
        _ => from,
    }
}

/// The Model Exchange calling-sequence table (FMI 2.0.x §3.2.3, "State Machine of Calling
/// Sequence"), transcribed from the standard like [`TABLE`], footnoted cells counted as
/// allowed. Columns: instantiated, Initialization Mode, Event Mode, Continuous-Time Mode,
/// terminated, error, fatal. The Co-Simulation functions have no row there: never allowed.
pub const ME_COLUMNS: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
    State::Error,
    State::Fatal,
];

#[rustfmt::skip]
pub const ME_TABLE: &[(&str, &str)] = &[
    //                                    Ins Ini Evt CT  Ter Err Fat
    ("fmi2SetDebugLogging",             "x   x   x   x   x   x   ."),
    ("fmi2FreeInstance",                "x   x   x   x   x   x   ."),
    ("fmi2SetupExperiment",             "x   .   .   .   .   .   ."),
    ("fmi2EnterInitializationMode",     "x   .   .   .   .   .   ."),
    ("fmi2ExitInitializationMode",      ".   x   .   .   .   .   ."),
    ("fmi2Terminate",                   ".   .   x   x   .   .   ."),
    ("fmi2Reset",                       "x   x   x   x   x   x   ."),
    ("fmi2GetReal",                     ".   x   x   x   x   x   ."),
    ("fmi2GetInteger",                  ".   x   x   x   x   x   ."),
    ("fmi2GetBoolean",                  ".   x   x   x   x   x   ."),
    ("fmi2GetString",                   ".   x   x   x   x   x   ."),
    ("fmi2SetReal",                     "x   x   x   x   .   .   ."),
    ("fmi2SetInteger",                  "x   x   x   .   .   .   ."),
    ("fmi2SetBoolean",                  "x   x   x   .   .   .   ."),
    ("fmi2SetString",                   "x   x   x   .   .   .   ."),
    ("fmi2GetFMUstate",                 "x   x   x   x   x   x   ."),
    ("fmi2SetFMUstate",                 "x   x   x   x   x   x   ."),
    ("fmi2FreeFMUstate",                "x   x   x   x   x   x   ."),
    ("fmi2SerializedFMUstateSize",      "x   x   x   x   x   x   ."),
    ("fmi2SerializeFMUstate",           "x   x   x   x   x   x   ."),
    ("fmi2DeSerializeFMUstate",         "x   x   x   x   x   x   ."),
    ("fmi2GetDirectionalDerivative",    ".   x   x   x   x   x   ."),
    ("fmi2EnterEventMode",              ".   .   x   x   .   .   ."),
    ("fmi2NewDiscreteStates",           ".   .   x   .   .   .   ."),
    ("fmi2EnterContinuousTimeMode",     ".   .   x   .   .   .   ."),
    ("fmi2CompletedIntegratorStep",     ".   .   .   x   .   .   ."),
    ("fmi2SetTime",                     ".   .   x   x   .   .   ."),
    ("fmi2SetContinuousStates",         ".   .   .   x   .   .   ."),
    ("fmi2GetEventIndicators",          ".   x   x   x   x   x   ."),
    ("fmi2GetContinuousStates",         ".   x   x   x   x   x   ."),
    ("fmi2GetDerivatives",              ".   .   x   x   x   x   ."),
    ("fmi2GetNominalsOfContinuousStates", "x   .   x   x   x   x   ."),
];

/// The standard's verdict for a Model Exchange (`me`) or Co-Simulation instance in `state`:
/// a function without a row in its interface's table is never allowed.
pub fn standard_allows(me: bool, function: &str, state: State) -> bool {
    let (table, columns): (&[(&str, &str)], &[State]) = if me {
        (ME_TABLE, &ME_COLUMNS)
    } else {
        (TABLE, &COLUMNS)
    };
    let Some((_, row)) = table.iter().find(|(f, _)| *f == function) else {
        return false;
    };
    let cells: Vec<&str> = row.split_whitespace().collect();
    assert_eq!(cells.len(), columns.len(), "row of {function}");
    let col = columns.iter().position(|s| *s == state).unwrap();
    cells[col] == "x"
}
