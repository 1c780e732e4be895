//! Every (state × function) pair of the FMI 2.0 co-simulation state machine, for both FMUs, each
//! on a fresh instance: a legal call does what the standard's transition says (or returns the
//! status this FMU documents), an illegal one returns fmi2Error, logs "<function>: illegal call
//! sequence", puts the instance into Error, and the instance (and the process) goes on: Reset
//! recovers it, or fmi2SetFMUstate does. The expected table is `support::fmi2_table`, written from
//! the standard, not from `src/fmi2/state.rs`.
//!
//! The same for instances of fmi2ModelExchange (§3.2.3: Event and Continuous-Time Mode) against
//! `ME_TABLE`, every function of the API in every state, the Co-Simulation ones included (an
//! illegal call there).
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use std::ptr::null_mut;

use crf::fmi::Interface;
use crf::fmi::model::ModelDescription;
use crf::fmi2::exports::*;
use crf::fmi2::state::{Function, State};
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use support::fmi::Fmu;
use support::fmi2_table::*;

/// The ways into the states this FMU can reach. StepInProgress (no asynchronous steps),
/// StepFailed and StepCanceled (fmi2DoStep never returns fmi2Discard, so there is no failed or
/// cancelled step) are unreachable; Fatal needs a panic, `tests/panic/fmi2_panic.rs` covers it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reach {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    ErrorAfterIllegalCall,
    ErrorAfterFailedStep,
}

const REACHES: [Reach; 6] = [
    Reach::Instantiated,
    Reach::InitializationMode,
    Reach::StepComplete,
    Reach::Terminated,
    Reach::ErrorAfterIllegalCall,
    Reach::ErrorAfterFailedStep,
];

/// A finite input that makes the next step fail: a force beyond any physical one into the plant
/// with its actuator limit off; 10³⁰⁸ rad into the controller, whose error terms then overflow
/// (at 10³⁰⁰ rad AFTC still commands a finite force, by its guards outside the bounds).
fn step_breaking_input(is_plant: bool) -> (&'static str, f64) {
    if is_plant {
        ("u_F1", 1e300)
    } else {
        ("theta", 1e308)
    }
}

/// Makes the model's next step fail (see `step_breaking_input`).
fn fail_a_step(f: &Fmu) {
    let is_plant = std::ptr::eq(f.desc, &robot::DESCRIPTION);
    if is_plant {
        let vr = f.vr("actuator_limit_enabled");
        // SAFETY: one element each.
        assert_eq!(unsafe { fmi2SetBoolean(f.c, &vr, 1, &fmi2False) }, fmi2OK);
    }
    f.init(None);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
    let (name, value) = step_breaking_input(is_plant);
    assert_eq!(f.set(name, value), fmi2OK);
    assert_eq!(f.step(1e-3, 1e-3), fmi2Error, "{:?}", f.messages());
    assert!(
        f.last_message().contains("fmi2DoStep: step from"),
        "{}",
        f.last_message()
    );
}

/// Drives a fresh instance into `reach`; returns the state and the FMU's time.
fn drive(f: &Fmu, reach: Reach) -> (State, f64) {
    match reach {
        Reach::Instantiated => (State::Instantiated, 0.0),
        Reach::InitializationMode => {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
            (State::InitializationMode, 0.0)
        }
        Reach::StepComplete => {
            f.init(None);
            assert_eq!(f.step(0.0, 1e-3), fmi2OK);
            (State::StepComplete, 1e-3)
        }
        Reach::Terminated => {
            f.init(None);
            assert_eq!(f.step(0.0, 1e-3), fmi2OK);
            assert_eq!(fmi2Terminate(f.c), fmi2OK);
            (State::Terminated, 1e-3)
        }
        Reach::ErrorAfterIllegalCall => {
            assert_eq!(f.step(0.0, 1e-3), fmi2Error);
            (State::Error, 0.0)
        }
        Reach::ErrorAfterFailedStep => {
            fail_a_step(f);
            (State::Error, 1e-3)
        }
    }
}

/// An FMU state of the model taken in StepComplete, and its bytes.
fn state_args(helper: &Fmu) -> StateArgs {
    helper.init(None);
    assert_eq!(helper.step(0.0, 1e-3), fmi2OK);
    let mut s: fmi2FMUstate = null_mut();
    let mut n = 0usize;
    // SAFETY: a live instance, sized buffers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(helper.c, &mut s), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(helper.c, s, &mut n), fmi2OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(helper.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(helper.c, &mut s), fmi2OK);
        StateArgs {
            helper: helper.c,
            bytes,
        }
    }
}

/// What a legal call returns here; after a failed step the outputs are not finite and a getter
/// that reads them says so instead of handing them out with fmi2OK.
fn expected_status(function: &str, reach: Reach) -> (fmi2Status, &'static str) {
    if reach == Reach::ErrorAfterFailedStep && function == "fmi2GetReal" {
        return (fmi2Error, "not finite");
    }
    documented(function)
}

fn check_pair(desc: &'static ModelDescription, reach: Reach, function: &str) {
    let helper = Fmu::new(desc);
    let args = state_args(&helper);
    let f = Fmu::new(desc);
    let (state, t) = drive(&f, reach);
    let at = format!("{} in {reach:?}: {function}", desc.model_name);
    // SAFETY: a live instance.
    assert_eq!(unsafe { state_of(f.c) }, state, "{at}: driver");
    let before = f.messages().len();
    // SAFETY: a live instance; FreeInstance frees it, after which it is not touched again.
    let called = unsafe { call_valid(function, f.c, desc, t, &args) };
    let free_created = |created: Option<Created>| {
        if let Some(s) = created {
            // SAFETY: the owner, `f` or the helper, is live.
            assert_eq!(unsafe { s.free() }, fmi2OK, "{at}");
        }
    };
    if function == "fmi2FreeInstance" {
        // Freed: the guard must not free it again. What is left to check is that the process
        // survived and that the helper, another instance, still works.
        std::mem::forget(f);
        free_created(called.created);
        assert_eq!(helper.step(1e-3, 1e-3), fmi2OK, "{at}");
        return;
    }
    let new: Vec<_> = f.messages()[before..].to_vec();
    // SAFETY: a live instance.
    let after = unsafe { state_of(f.c) };
    if allowed(function, state) {
        let (status, text) = expected_status(function, reach);
        assert_eq!(called.status, Some(status), "{at}: {new:?}");
        if status == fmi2OK {
            assert!(new.is_empty(), "{at}: {new:?}");
        } else {
            assert_eq!(new.len(), 1, "{at}: {new:?}");
            assert!(
                new[0].2.starts_with(function)
                    && new[0].2.contains(text)
                    && !new[0].2.contains("illegal call sequence"),
                "{at}: {new:?}"
            );
        }
        assert_eq!(after, next_state(function, state), "{at}: transition");
    } else {
        assert_eq!(called.status, Some(fmi2Error), "{at}: an illegal call");
        assert_eq!(new.len(), 1, "{at}: {new:?}");
        let (status, category, text) = &new[0];
        assert_eq!((*status, category.as_str()), (fmi2Error, "logStatusError"));
        assert!(
            text.starts_with(&format!("{function}: illegal call sequence")),
            "{at}: {text}"
        );
        assert_eq!(after, State::Error, "{at}: an illegal call leads to Error");
    }
    free_created(called.created);

    // The instance goes on: Reset is legal in every state reached here and gives a working
    // instance again.
    assert_eq!(fmi2Reset(f.c), fmi2OK, "{at}: {:?}", f.messages());
    f.init(None);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK, "{at}: {:?}", f.messages());
}

fn every_pair(desc: &'static ModelDescription) {
    for reach in REACHES {
        for (function, _) in TABLE {
            check_pair(desc, reach, function);
        }
    }
}

#[test]
fn every_state_and_function_of_the_plant() {
    every_pair(&robot::DESCRIPTION);
}

#[test]
fn every_state_and_function_of_the_controller() {
    every_pair(&controller::DESCRIPTION);
}

/// The standard's way out of Error besides Reset: a state saved before the error.
#[test]
fn a_state_saved_before_an_error_restores_the_run() {
    for desc in [&robot::DESCRIPTION, &controller::DESCRIPTION] {
        let f = Fmu::new(desc);
        let reference = Fmu::new(desc);
        let is_plant = std::ptr::eq(desc, &robot::DESCRIPTION);
        for g in [&f, &reference] {
            if is_plant {
                let vr = g.vr("actuator_limit_enabled");
                // SAFETY: one element each.
                assert_eq!(unsafe { fmi2SetBoolean(g.c, &vr, 1, &fmi2False) }, fmi2OK);
            }
            g.init(None);
            assert_eq!(g.step(0.0, 1e-3), fmi2OK);
        }
        let mut saved: fmi2FMUstate = null_mut();
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2GetFMUstate(f.c, &mut saved) }, fmi2OK);
        let (name, value) = step_breaking_input(is_plant);
        assert_eq!(f.set(name, value), fmi2OK);
        assert_eq!(f.step(1e-3, 1e-3), fmi2Error);
        // SAFETY: live instance.
        assert_eq!(unsafe { state_of(f.c) }, State::Error);
        assert_eq!(f.step(1e-3, 1e-3), fmi2Error, "DoStep is illegal in Error");
        // SAFETY: our state, live instance.
        unsafe {
            assert_eq!(fmi2SetFMUstate(f.c, saved), fmi2OK);
            assert_eq!(state_of(f.c), State::StepComplete);
            assert_eq!(fmi2FreeFMUstate(f.c, &mut saved), fmi2OK);
        }
        let out = support::fmi2_table::first(
            desc,
            crf::fmi::variables::Access::Real,
            crf::fmi::variables::Causality::Output,
        );
        let name = desc.variable(out).unwrap().name;
        let mut t = 1e-3;
        for _ in 0..50 {
            assert_eq!(f.step(t, 1e-3), fmi2OK);
            assert_eq!(reference.step(t, 1e-3), fmi2OK);
            t += 1e-3;
            assert_eq!(
                f.get(name).to_bits(),
                reference.get(name).to_bits(),
                "{}: the restored run continues as if the error never happened",
                desc.model_name
            );
        }
    }
}

/// Where `src` differs from the standard's two tables (§3.2.3 Model Exchange, §4.2.4
/// Co-Simulation): (Model Exchange instance?, function, state). None: a difference found later
/// is listed here with its reason, and the test fails when a listed one is fixed until it
/// leaves the list.
const DEVIATIONS: &[(bool, &str, State)] = &[];

/// What `src` allows an instance of the interface type `me` in `state`: the function's states
/// and its interface type (`ffi::call` refuses the other interface type's functions).
fn src_allows(f: Function, me: bool, state: State) -> bool {
    let interface = if me {
        Interface::ModelExchange
    } else {
        Interface::CoSimulation
    };
    f.allowed_in(state) && f.interface().is_none_or(|i| i == interface)
}

/// Both interface types' tables against `src/fmi2/state.rs`, every function of the FMI 2.0 API.
#[test]
fn every_function_is_allowed_exactly_where_the_standard_allows_it() {
    let functions: Vec<&str> = TABLE.iter().chain(ME_TABLE).map(|(f, _)| *f).collect();
    let mut wrong = Vec::new();
    for name in &functions {
        let f = ALL_FUNCTIONS
            .iter()
            .find(|f| f.name() == *name)
            .unwrap_or_else(|| panic!("{name} is not a Function"));
        for (me, columns) in [(false, &COLUMNS[..]), (true, &ME_COLUMNS[..])] {
            for state in columns {
                let want = standard_allows(me, name, *state);
                let deviation = DEVIATIONS.contains(&(me, *name, *state));
                if (src_allows(*f, me, *state) != want) != deviation {
                    let kind = if deviation {
                        "listed deviation is gone"
                    } else {
                        "standard says"
                    };
                    wrong.push(format!(
                        "{name} in {state:?} (Model Exchange: {me}): {kind} {want}"
                    ));
                }
            }
        }
    }
    // Every Function has a row in one of the tables.
    for f in ALL_FUNCTIONS {
        assert!(functions.contains(&f.name()), "{} has no row", f.name());
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Every `crf::fmi2::state::Function` (the enum has no list of its own).
const ALL_FUNCTIONS: &[crf::fmi2::state::Function] = {
    use crf::fmi2::state::Function::*;
    &[
        SetDebugLogging,
        FreeInstance,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFMUstate,
        SetFMUstate,
        FreeFMUstate,
        SerializedFMUstateSize,
        SerializeFMUstate,
        DeSerializeFMUstate,
        GetDirectionalDerivative,
        EnterEventMode,
        NewDiscreteStates,
        EnterContinuousTimeMode,
        CompletedIntegratorStep,
        SetTime,
        SetContinuousStates,
        GetDerivatives,
        GetEventIndicators,
        GetContinuousStates,
        GetNominalsOfContinuousStates,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
    ]
};

// ---------------------------------------------------------------------------------------------
// Model Exchange: every (state × function) pair on an instance of fmi2ModelExchange
// ---------------------------------------------------------------------------------------------

/// The ways into the states of a Model Exchange instance. Error is entered by an illegal call
/// only: FMI 2.0 lets a refused argument keep the state (docs/reliability.md §1), and neither
/// model's event update fails. Fatal needs a panic (`tests/panic/fmi2_panic.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum MeReach {
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    /// An illegal call before any model is built.
    ErrorFromInstantiated,
    /// An illegal call on a running model.
    ErrorFromContinuousTimeMode,
}

const ME_REACHES: [MeReach; 7] = [
    MeReach::Instantiated,
    MeReach::InitializationMode,
    MeReach::EventMode,
    MeReach::ContinuousTimeMode,
    MeReach::Terminated,
    MeReach::ErrorFromInstantiated,
    MeReach::ErrorFromContinuousTimeMode,
];

/// Drives a fresh Model Exchange instance into `reach`; returns the state and the FMU's time.
fn drive_me(f: &Fmu, reach: MeReach) -> (State, f64) {
    match reach {
        MeReach::Instantiated => (State::Instantiated, 0.0),
        MeReach::InitializationMode => {
            assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
            (State::InitializationMode, 0.0)
        }
        MeReach::ErrorFromInstantiated => {
            assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2Error);
            (State::Error, 0.0)
        }
        MeReach::EventMode => {
            f.init(None);
            f.settle_event();
            (State::EventMode, 0.0)
        }
        MeReach::ContinuousTimeMode
        | MeReach::Terminated
        | MeReach::ErrorFromContinuousTimeMode => {
            f.init(None);
            f.settle_event();
            assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2OK);
            assert_eq!(fmi2SetTime(f.c, 1e-3), fmi2OK);
            match reach {
                MeReach::ContinuousTimeMode => (State::ContinuousTimeMode, 1e-3),
                MeReach::Terminated => {
                    assert_eq!(fmi2Terminate(f.c), fmi2OK);
                    (State::Terminated, 1e-3)
                }
                _ => {
                    assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2Error);
                    (State::Error, 1e-3)
                }
            }
        }
    }
}

/// An FMU state of a Model Exchange instance taken in Event Mode after initialisation, and its
/// bytes.
fn me_state_args(helper: &Fmu) -> StateArgs {
    helper.init(None);
    let mut s: fmi2FMUstate = null_mut();
    let mut n = 0usize;
    // SAFETY: a live instance, sized buffers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(helper.c, &mut s), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(helper.c, s, &mut n), fmi2OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(helper.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(helper.c, &mut s), fmi2OK);
        StateArgs {
            helper: helper.c,
            bytes,
        }
    }
}

/// The state a legal call leads to on a Model Exchange instance (FMI 2.0 §3.2.3 transitions);
/// fmi2SetFMUstate: the state the restored FMU state was taken in (Event Mode, see
/// [`me_state_args`]).
fn next_state_me(function: &str, from: State) -> State {
    match function {
        "fmi2EnterInitializationMode" => State::InitializationMode,
        "fmi2ExitInitializationMode" | "fmi2EnterEventMode" | "fmi2SetFMUstate" => State::EventMode,
        "fmi2EnterContinuousTimeMode" => State::ContinuousTimeMode,
        "fmi2Terminate" => State::Terminated,
        "fmi2Reset" => State::Instantiated,
        _ => from,
    }
}

fn check_me_pair(desc: &'static ModelDescription, reach: MeReach, function: &str) {
    let helper = Fmu::new_me(desc);
    let args = me_state_args(&helper);
    let f = Fmu::new_me(desc);
    let (state, t) = drive_me(&f, reach);
    let at = format!(
        "{} (Model Exchange) in {reach:?}: {function}",
        desc.model_name
    );
    // SAFETY: a live instance.
    assert_eq!(unsafe { state_of(f.c) }, state, "{at}: driver");
    let before = f.messages().len();
    // SAFETY: a live instance; FreeInstance frees it, after which it is not touched again.
    let called = unsafe { call_valid(function, f.c, desc, t, &args) };
    let free_created = |created: Option<Created>| {
        if let Some(s) = created {
            // SAFETY: the owner, `f` or the helper, is live.
            assert_eq!(unsafe { s.free() }, fmi2OK, "{at}");
        }
    };
    if function == "fmi2FreeInstance" {
        // Freed: what is left to check is that the process survived and that the helper,
        // another instance, still works.
        std::mem::forget(f);
        free_created(called.created);
        helper.settle_event();
        assert_eq!(fmi2EnterContinuousTimeMode(helper.c), fmi2OK, "{at}");
        return;
    }
    let new: Vec<_> = f.messages()[before..].to_vec();
    // SAFETY: a live instance.
    let after = unsafe { state_of(f.c) };
    if standard_allows(true, function, state) {
        let (status, text) = documented(function);
        assert_eq!(called.status, Some(status), "{at}: {new:?}");
        if status == fmi2OK {
            assert!(new.is_empty(), "{at}: {new:?}");
        } else {
            assert_eq!(new.len(), 1, "{at}: {new:?}");
            assert!(
                new[0].2.starts_with(function)
                    && new[0].2.contains(text)
                    && !new[0].2.contains("illegal call sequence"),
                "{at}: {new:?}"
            );
        }
        assert_eq!(after, next_state_me(function, state), "{at}: transition");
    } else {
        assert_eq!(called.status, Some(fmi2Error), "{at}: an illegal call");
        assert_eq!(new.len(), 1, "{at}: {new:?}");
        let (status, category, text) = &new[0];
        assert_eq!((*status, category.as_str()), (fmi2Error, "logStatusError"));
        assert!(
            text.starts_with(&format!("{function}: illegal call sequence")),
            "{at}: {text}"
        );
        assert_eq!(after, State::Error, "{at}: an illegal call leads to Error");
    }
    free_created(called.created);

    // The instance goes on: Reset is legal in every state reached here and gives a working
    // instance again.
    assert_eq!(fmi2Reset(f.c), fmi2OK, "{at}: {:?}", f.messages());
    f.init(None);
    f.settle_event();
    assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2OK, "{at}");
}

/// Every function of the FMI 2.0 API, both interface types' (a Co-Simulation function on a
/// Model Exchange instance is an illegal call).
fn every_me_pair(desc: &'static ModelDescription) {
    let mut n = 0;
    for reach in ME_REACHES {
        for function in ALL_FUNCTIONS {
            check_me_pair(desc, reach, function.name());
            n += 1;
        }
    }
    let functions: std::collections::HashSet<_> =
        TABLE.iter().chain(ME_TABLE).map(|(f, _)| *f).collect();
    assert_eq!(n, ME_REACHES.len() * functions.len());
}

#[test]
fn every_model_exchange_state_and_function_of_the_plant() {
    every_me_pair(&robot::DESCRIPTION);
}

#[test]
fn every_model_exchange_state_and_function_of_the_controller() {
    every_me_pair(&controller::DESCRIPTION);
}
