//! The FMI 3.0 co-simulation calling sequence, transcribed from the standard's state sections
//! ("Allowed Function Calls" of FMI 3.0 §2.3 Instantiated, Initialization Mode, the super
//! states Initialized and FMU State Settable, Terminated, and §4.2 Step Mode), NOT derived from
//! `src/fmi3/state.rs`, so a wrong cell there fails here. Columns are the states this FMU can
//! be in (no event mode, clocks, structural parameters or intermediate update); functions only
//! legal in other states (Event, Configuration, Reconfiguration, Intermediate Update Mode, Model
//! Exchange or Scheduled Execution) have an empty row.
//!
//! Then every function is called through its export, with valid arguments, in every state this
//! FMU can be in (the four columns, and Terminated entered by each kind of fmi3Error), for both
//! FMUs, each pair on a fresh instance: a legal call returns what this FMU documents (fmi3OK,
//! or fmi3Error naming the capability it declares absent) and makes the standard's transition;
//! an illegal one returns fmi3Error with "illegal call sequence" logged; every fmi3Error leaves
//! the instance in Terminated (§2.3: there is no Error state), from where fmi3Reset recovers it.
//!
//! The same for Model Exchange (FMI 3.0 §3.2: Event and Continuous-Time Mode) on instances of
//! the models that provide it, against its own table. `src/fmi3/state.rs` serves both
//! interface types with one table of states and refuses the other interface type's functions
//! (`Function::interface`); where that differs from the standard's two, the pair would be in
//! `DEVIATIONS`.

#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ptr::null_mut;

use crf::fmi::Interface;
use crf::fmi::model::ModelDescription;
use crf::fmi::variables::{Causality, VarType};
use crf::fmi3::exports::*;
use crf::fmi3::state::{Function, State};
use crf::fmi3::types::*;
use crf::models::{controller, robot};

use crate::support::fmi3 as host3;
use crate::support::fmi3_calls as calls;
use calls::{StateArgs, call_valid, first};
use host3::Host3;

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

/// The Model Exchange state machine (FMI 3.0 §3.2, with the common states of §2.3): `x`
/// allowed, `.` not, in Instantiated, Initialization Mode, Event Mode, Continuous-Time Mode,
/// Terminated. The clock rows follow the standard's Event Mode (clocks are activated there):
/// the calls are legal in that state, and this FMU, having no clocks, refuses them for that.
const ME_COLUMNS: [State; 5] = [
    State::Instantiated,
    State::InitializationMode,
    State::EventMode,
    State::ContinuousTimeMode,
    State::Terminated,
];

#[rustfmt::skip]
const ME_TABLE: &[(&str, &str)] = &[
    ("fmi3SetDebugLogging",                 "x x x x x"),
    ("fmi3FreeInstance",                    "x x x x x"),
    ("fmi3Reset",                           "x x x x x"),
    ("fmi3GetFMUState",                     "x x x x x"),
    ("fmi3SetFMUState",                     "x x x x x"),
    ("fmi3FreeFMUState",                    "x x x x x"),
    ("fmi3SerializedFMUStateSize",          "x x x x x"),
    ("fmi3SerializeFMUState",               "x x x x x"),
    ("fmi3DeserializeFMUState",             "x x x x x"),
    ("fmi3EnterInitializationMode",         "x . . . ."),
    ("fmi3ExitInitializationMode",          ". x . . ."),
    ("fmi3EnterConfigurationMode",          "x . x . ."),
    ("fmi3ExitConfigurationMode",           ". . . . ."),
    ("fmi3EnterEventMode",                  ". . . x ."),
    ("fmi3Terminate",                       ". . x x ."),
    ("fmi3DoStep",                          ". . . . ."),
    ("fmi3EnterStepMode",                   ". . . . ."),
    ("fmi3GetOutputDerivatives",            ". . . . ."),
    ("fmi3GetDirectionalDerivative",        ". x x x x"),
    ("fmi3GetAdjointDerivative",            ". x x x x"),
    ("fmi3GetNumberOfVariableDependencies", "x x x x x"),
    ("fmi3GetVariableDependencies",         "x x x x x"),
    ("fmi3GetIntervalDecimal",              ". x x . ."),
    ("fmi3GetIntervalFraction",             ". x x . ."),
    ("fmi3GetShiftDecimal",                 ". x x . ."),
    ("fmi3GetShiftFraction",                ". x x . ."),
    ("fmi3SetIntervalDecimal",              ". x x . ."),
    ("fmi3SetIntervalFraction",             ". x x . ."),
    ("fmi3SetShiftDecimal",                 ". x x . ."),
    ("fmi3SetShiftFraction",                ". x x . ."),
    ("fmi3GetClock",                        ". . x . ."),
    ("fmi3SetClock",                        ". . x . ."),
    ("fmi3EvaluateDiscreteStates",          ". . . . ."),
    ("fmi3UpdateDiscreteStates",            ". . x . ."),
    ("fmi3EnterContinuousTimeMode",         ". . x . ."),
    ("fmi3CompletedIntegratorStep",         ". . . x ."),
    ("fmi3SetTime",                         ". . x x ."),
    ("fmi3SetContinuousStates",             ". . . x ."),
    ("fmi3GetContinuousStateDerivatives",   ". x x x x"),
    ("fmi3GetEventIndicators",              ". x x x x"),
    ("fmi3GetContinuousStates",             ". x x x x"),
    ("fmi3GetNominalsOfContinuousStates",   ". x x x x"),
    ("fmi3GetNumberOfEventIndicators",      "x x x x x"),
    ("fmi3GetNumberOfContinuousStates",     "x x x x x"),
    ("fmi3ActivateModelPartition",          ". . . . ."),
];

/// Where `src` differs from the standard's tables above: (Model Exchange instance?, function,
/// state). None: a difference found later is listed here with its reason, and the test fails
/// when a listed one is fixed until it leaves the list.
const DEVIATIONS: &[(bool, &str, State)] = &[];

/// What `src` allows an instance of the interface type `me` in `state`: the function's states
/// and its interface type (`ffi::call` refuses the other interface type's functions).
fn allowed(f: Function, me: bool, state: State) -> bool {
    let interface = if me {
        Interface::ModelExchange
    } else {
        Interface::CoSimulation
    };
    f.allowed_in(state) && f.interface().is_none_or(|i| i == interface)
}

/// fmi3Get{VariableType} (start values in Instantiated) and fmi3Set{VariableType}.
const GETTERS: &str = "x x x x";
const SETTERS: &str = "x x x .";
const ME_GETTERS: &str = "x x x x x";
const ME_SETTERS: &str = "x x x . .";
/// fmi3SetFloat64 also sets continuous inputs in Continuous-Time Mode (FMI 3.0 §3.2.2).
const ME_SET_FLOAT64: &str = "x x x x .";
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

fn expected_me(name: &str) -> Option<String> {
    if let Some((_, row)) = ME_TABLE.iter().find(|(n, _)| *n == name) {
        return Some(row.to_string());
    }
    if name == "fmi3SetFloat64" {
        return Some(ME_SET_FLOAT64.into());
    }
    for ty in TYPES.iter().filter(|t| **t != "Clock") {
        if name == format!("fmi3Get{ty}") {
            return Some(ME_GETTERS.into());
        }
        if name == format!("fmi3Set{ty}") {
            return Some(ME_SETTERS.into());
        }
    }
    None
}

/// The standard's verdict for an instance of the interface type `me` in `state`.
fn standard_allows(me: bool, function: &str, state: State) -> bool {
    let (row, columns): (_, &[State]) = if me {
        (expected_me(function), &ME_COLUMNS)
    } else {
        (expected(function), &COLUMNS)
    };
    let row = row.unwrap_or_else(|| panic!("{function} not in the table"));
    let col = columns.iter().position(|s| *s == state).unwrap();
    row.split(' ').nth(col) == Some("x")
}

fn deviates(me: bool, function: &str, state: State) -> bool {
    DEVIATIONS.contains(&(me, function, state))
}

/// What this FMU does: the standard, but for the listed deviations.
fn fmu_allows(me: bool, function: &str, state: State) -> bool {
    standard_allows(me, function, state) != deviates(me, function, state)
}

#[test]
fn every_function_is_allowed_exactly_where_the_standard_allows_it() {
    let mut wrong = Vec::new();
    for f in Function::ALL {
        for (me, columns) in [(false, &COLUMNS[..]), (true, &ME_COLUMNS[..])] {
            for state in columns {
                let want = standard_allows(me, f.name(), *state);
                let deviation = deviates(me, f.name(), *state);
                if (allowed(*f, me, *state) != want) != deviation {
                    let kind = if deviation {
                        "listed deviation is gone"
                    } else {
                        "standard says"
                    };
                    wrong.push(format!(
                        "{} in {state:?} (Model Exchange: {me}): {kind} {want}",
                        f.name()
                    ));
                }
            }
            // Fatal: nothing (the state FMU State Settable is left).
            assert!(!f.allowed_in(State::Fatal), "{} in Fatal", f.name());
        }
    }
    // Every instance function of the tables is one of ours (none missing).
    for (name, _) in TABLE.iter().chain(ME_TABLE) {
        assert!(
            Function::ALL.iter().any(|f| f.name() == *name),
            "{name} missing"
        );
    }
    assert_eq!(Function::ALL.len(), TABLE.len() + 2 * (TYPES.len() - 1));
    assert_eq!(ME_TABLE.len(), TABLE.len());
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// Every function, called through its export in every state this FMU can be in
// ---------------------------------------------------------------------------------------------

/// The ways into the states: the four of the table, and Terminated entered by an fmi3Error of
/// each kind (FMI 3.0 §2.3: "If any function called in super state FMU State Settable returns
/// fmi3Error, the FMU enters state Terminated"). Fatal needs a panic (`tests/panic/fmi3_panic.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reach {
    Instantiated,
    InitializationMode,
    StepMode,
    Terminated,
    TerminatedByIllegalCall,
    TerminatedByFailedStep,
    TerminatedByRefusedArgument,
    MeInstantiated,
    MeInitializationMode,
    MeEventMode,
    MeContinuousTimeMode,
    MeTerminated,
    MeTerminatedByIllegalCall,
    MeTerminatedByRefusedArgument,
}

impl Reach {
    fn me(self) -> bool {
        format!("{self:?}").starts_with("Me")
    }
}

/// The Model Exchange states, for the models that provide it.
const ME_REACHES: [Reach; 7] = [
    Reach::MeInstantiated,
    Reach::MeInitializationMode,
    Reach::MeEventMode,
    Reach::MeContinuousTimeMode,
    Reach::MeTerminated,
    Reach::MeTerminatedByIllegalCall,
    Reach::MeTerminatedByRefusedArgument,
];

const REACHES: [Reach; 7] = [
    Reach::Instantiated,
    Reach::InitializationMode,
    Reach::StepMode,
    Reach::Terminated,
    Reach::TerminatedByIllegalCall,
    Reach::TerminatedByFailedStep,
    Reach::TerminatedByRefusedArgument,
];

fn is_plant(h: &Host3) -> bool {
    std::ptr::eq(h.desc, &robot::DESCRIPTION)
}

/// Makes the next step fail: a force beyond any physical one into the plant with its actuator
/// limit off, 10³⁰⁸ rad into the controller (its error terms overflow).
fn fail_a_step(h: &Host3) {
    if is_plant(h) {
        let vr = h.vr("actuator_limit_enabled");
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi3SetBoolean(h.c, &vr, 1, &false, 1) }, fmi3OK);
    }
    h.init();
    assert_eq!(h.step(0.0, 1e-3), (fmi3OK, 1e-3));
    let (name, x) = if is_plant(h) {
        ("u_F1", 1e300)
    } else {
        ("theta", 1e308)
    };
    assert_eq!(h.set(name, x), fmi3OK);
    // A failed step reports where the FMU is: still the step's start.
    assert_eq!(h.step(1e-3, 1e-3), (fmi3Error, 1e-3), "{:?}", h.records());
}

/// Drives a fresh instance into `reach`; returns the state and the FMU's time.
fn drive(h: &Host3, reach: Reach) -> (State, f64) {
    match reach {
        Reach::MeInstantiated => (State::Instantiated, 0.0),
        Reach::MeInitializationMode => {
            assert_eq!(
                fmi3EnterInitializationMode(h.c, false, 0.0, 0.0, false, 0.0),
                fmi3OK
            );
            (State::InitializationMode, 0.0)
        }
        Reach::MeTerminatedByIllegalCall => {
            assert_eq!(fmi3EnterContinuousTimeMode(h.c), fmi3Error);
            (State::Terminated, 0.0)
        }
        Reach::MeEventMode
        | Reach::MeContinuousTimeMode
        | Reach::MeTerminated
        | Reach::MeTerminatedByRefusedArgument => {
            h.init();
            let (mut b, mut next) = ([false; 5], 0.0);
            let [b0, b1, b2, b3, b4] = &mut b;
            // SAFETY: six writable out-arguments.
            let s = unsafe { fmi3UpdateDiscreteStates(h.c, b0, b1, b2, b3, b4, &mut next) };
            assert_eq!(s, fmi3OK, "{:?}", h.records());
            if reach == Reach::MeEventMode {
                return (State::EventMode, 0.0);
            }
            assert_eq!(fmi3EnterContinuousTimeMode(h.c), fmi3OK);
            assert_eq!(fmi3SetTime(h.c, 1e-3), fmi3OK);
            match reach {
                Reach::MeContinuousTimeMode => return (State::ContinuousTimeMode, 1e-3),
                Reach::MeTerminated => assert_eq!(fmi3Terminate(h.c), fmi3OK),
                _ => {
                    let x = [f64::NAN, 0.0, 0.0, 0.0];
                    // SAFETY: four values.
                    let s = unsafe { fmi3SetContinuousStates(h.c, x.as_ptr(), 4) };
                    assert_eq!(s, fmi3Error);
                }
            }
            (State::Terminated, 1e-3)
        }
        Reach::Instantiated => (State::Instantiated, 0.0),
        Reach::InitializationMode => {
            assert_eq!(
                fmi3EnterInitializationMode(h.c, false, 0.0, 0.0, false, 0.0),
                fmi3OK
            );
            (State::InitializationMode, 0.0)
        }
        Reach::StepMode | Reach::Terminated | Reach::TerminatedByRefusedArgument => {
            h.init();
            assert_eq!(h.step(0.0, 1e-3), (fmi3OK, 1e-3));
            match reach {
                Reach::Terminated => assert_eq!(fmi3Terminate(h.c), fmi3OK),
                Reach::TerminatedByRefusedArgument => {
                    let mut x = 0.0;
                    // SAFETY: one element each; vr 9999 names no variable.
                    assert_eq!(
                        unsafe { fmi3GetFloat64(h.c, &9999, 1, &mut x, 1) },
                        fmi3Error
                    );
                }
                _ => return (State::StepComplete, 1e-3),
            }
            (State::Terminated, 1e-3)
        }
        Reach::TerminatedByIllegalCall => {
            assert_eq!(h.step(0.0, 1e-3).0, fmi3Error);
            (State::Terminated, 0.0)
        }
        Reach::TerminatedByFailedStep => {
            fail_a_step(h);
            (State::Terminated, 1e-3)
        }
    }
}

/// The status of a legal call with valid arguments, and the text its message must hold when
/// that is not fmi3OK: what this FMU declares absent is refused with the declaration's name.
fn documented(function: &str, reach: Reach) -> (fmi3Status, &'static str) {
    match function {
        // After a failed step the outputs are not finite: said, not handed out.
        "fmi3GetFloat64" if reach == Reach::TerminatedByFailedStep => (fmi3Error, "not finite"),
        "fmi3EnterEventMode" if !reach.me() => (fmi3Error, "hasEventMode"),
        "fmi3EnterConfigurationMode" => (fmi3Error, "structural parameters"),
        "fmi3GetDirectionalDerivative" => (fmi3Error, "providesDirectionalDerivatives"),
        "fmi3GetAdjointDerivative" => (fmi3Error, "providesAdjointDerivatives"),
        "fmi3GetOutputDerivatives" => (fmi3Error, "maxOutputDerivativeOrder"),
        f if f.contains("Interval") || f.contains("Shift") || f.ends_with("Clock") => {
            (fmi3Error, "no clocks")
        }
        _ => (fmi3OK, ""),
    }
}

/// The state a successful call leads to (FMI 3.0 §2.3, §4.2); fmi3SetFMUState: the state the
/// restored FMU state was taken in (Step Mode, see [`StateArgs`]).
fn next_state(function: &str, from: State, me: bool) -> State {
    match function {
        "fmi3EnterInitializationMode" => State::InitializationMode,
        "fmi3ExitInitializationMode" | "fmi3SetFMUState" if me => State::EventMode,
        "fmi3EnterEventMode" => State::EventMode,
        "fmi3EnterContinuousTimeMode" => State::ContinuousTimeMode,
        "fmi3ExitInitializationMode" | "fmi3DoStep" | "fmi3SetFMUState" => State::StepComplete,
        "fmi3Terminate" => State::Terminated,
        "fmi3Reset" => State::Instantiated,
        _ => from,
    }
}

fn check_pair(desc: &'static ModelDescription, reach: Reach, function: &str) {
    let me = reach.me();
    let (args, mut h) = if me {
        (StateArgs::new_me(desc), Host3::new_me(desc, "matrix"))
    } else {
        (StateArgs::new(desc), Host3::new(desc, "matrix"))
    };
    let (state, t) = drive(&h, reach);
    let at = format!("{} in {reach:?}: {function}", desc.model_name);
    assert_eq!(h.state(), state, "{at}: driver");
    let before = h.log_len();
    // SAFETY: a live instance; FreeInstance frees it, after which it is not touched again.
    let (status, created) = unsafe { call_valid(function, h.c, desc, t, state, &args) };
    let free_created = |created: Option<calls::Created>| {
        if let Some(s) = created {
            // SAFETY: the owner, `h` or the helper, is live.
            assert_eq!(unsafe { s.free() }, fmi3OK, "{at}");
        }
    };
    if status.is_none() {
        // Freed: nothing may free it again; another instance of the model still works.
        h.c = null_mut();
        free_created(created);
        if me {
            assert_eq!(fmi3EnterContinuousTimeMode(args.helper.c), fmi3OK, "{at}");
        } else {
            assert_eq!(args.helper.step(1e-3, 1e-3).0, fmi3OK, "{at}");
        }
        return;
    }
    let new: Vec<_> = h.records()[before..].to_vec();
    let after = h.state();
    if fmu_allows(me, function, state) {
        let (want, text) = documented(function, reach);
        assert_eq!(status, Some(want), "{at}: {new:?}");
        if want == fmi3OK {
            assert!(new.is_empty(), "{at}: {new:?}");
            assert_eq!(after, next_state(function, state, me), "{at}: transition");
        } else {
            assert_eq!(new.len(), 1, "{at}: {new:?}");
            let m = &new[0];
            assert!(
                m.status == fmi3Error
                    && m.text.starts_with(&format!("{function}: "))
                    && m.text.contains(text)
                    && !m.text.contains("illegal call sequence"),
                "{at}: {new:?}"
            );
            assert_eq!(
                after,
                State::Terminated,
                "{at}: an fmi3Error enters Terminated"
            );
        }
    } else {
        assert_eq!(status, Some(fmi3Error), "{at}: an illegal call");
        assert_eq!(new.len(), 1, "{at}: {new:?}");
        assert_eq!(
            (new[0].status, new[0].category.as_str()),
            (fmi3Error, "logStatusError"),
            "{at}"
        );
        assert!(
            new[0]
                .text
                .starts_with(&format!("{function}: illegal call sequence")),
            "{at}: {}",
            new[0].text
        );
        assert_eq!(
            after,
            State::Terminated,
            "{at}: an illegal call enters Terminated"
        );
    }
    free_created(created);

    // The instance goes on: fmi3Reset is legal in every state reached here.
    assert_eq!(fmi3Reset(h.c), fmi3OK, "{at}: {:?}", h.records());
    assert_eq!(h.state(), State::Instantiated, "{at}");
    h.init();
    if me {
        assert_eq!(h.state(), State::EventMode, "{at}");
    } else {
        assert_eq!(h.step(0.0, 1e-3), (fmi3OK, 1e-3), "{at}: {:?}", h.records());
    }
}

fn every_pair(desc: &'static ModelDescription) {
    let mut n = 0;
    let me: &[Reach] = if desc.model_exchange.is_some() {
        &ME_REACHES
    } else {
        &[]
    };
    for reach in REACHES.iter().chain(me) {
        for f in Function::ALL {
            check_pair(desc, *reach, f.name());
            n += 1;
        }
    }
    assert_eq!(n, (REACHES.len() + me.len()) * 71);
}

#[test]
fn every_state_and_function_of_the_plant() {
    every_pair(&robot::DESCRIPTION);
}

#[test]
fn every_state_and_function_of_the_controller() {
    every_pair(&controller::DESCRIPTION);
}

/// Terminated by an error, a state saved before it restores the run bit for bit (the
/// standard's way out besides fmi3Reset, FMI 3.0 §2.2.4).
#[test]
fn a_state_saved_before_an_error_restores_the_run() {
    for desc in [&robot::DESCRIPTION, &controller::DESCRIPTION] {
        let f = Host3::new(desc, "f");
        let reference = Host3::new(desc, "reference");
        for g in [&f, &reference] {
            if is_plant(g) {
                let vr = g.vr("actuator_limit_enabled");
                // SAFETY: one element each.
                assert_eq!(unsafe { fmi3SetBoolean(g.c, &vr, 1, &false, 1) }, fmi3OK);
            }
            g.init();
            assert_eq!(g.step(0.0, 1e-3).0, fmi3OK);
        }
        let mut saved: fmi3FMUState = null_mut();
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi3GetFMUState(f.c, &mut saved) }, fmi3OK);
        let (name, x) = if is_plant(&f) {
            ("u_F1", 1e300)
        } else {
            ("theta", 1e308)
        };
        assert_eq!(f.set(name, x), fmi3OK);
        assert_eq!(f.step(1e-3, 1e-3).0, fmi3Error);
        assert_eq!(f.state(), State::Terminated);
        assert_eq!(
            f.step(1e-3, 1e-3).0,
            fmi3Error,
            "DoStep is illegal in Terminated"
        );
        // SAFETY: our state, live instance.
        unsafe {
            assert_eq!(fmi3SetFMUState(f.c, saved), fmi3OK);
            assert_eq!(f.state(), State::StepComplete);
            assert_eq!(fmi3FreeFMUState(f.c, &mut saved), fmi3OK);
        }
        let out = first(desc, VarType::Real, Causality::Output);
        let name = desc.variable(out).unwrap().name;
        let mut t = 1e-3;
        for _ in 0..50 {
            assert_eq!(f.step(t, 1e-3).0, fmi3OK);
            assert_eq!(reference.step(t, 1e-3).0, fmi3OK);
            t += 1e-3;
            assert_eq!(
                f.get(name).to_bits(),
                reference.get(name).to_bits(),
                "{}",
                desc.model_name
            );
        }
    }
}
