//! Panic safety of the FMI 3.0 exports (needs `--features fault-injection`): the check of
//! `support/panic.rs` through fmi3 calls. A panic forced inside the model comes back as
//! fmi3Fatal with a log message. FMI 3.0 §2.3: a function returning fmi3Fatal leaves the super
//! state FMU State Settable, and with it every allowed call (§2.2.3: "it is not possible to call
//! any other function"), so the instance refuses the 70 other instance functions;
//! fmi3FreeInstance still releases it (the harmless exception, docs/panics-and-threads.md §1),
//! and other instances are untouched.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support::fmi3 as host3;
use crate::support::fmi3_calls as calls;
use crate::support::panic;

use std::ffi::c_int;
use std::ptr::null_mut;

use calls::{StateArgs, call_valid, first};
use crf::fmi::fault::{self, Site};
use crf::fmi::model::ModelDescription;
use crf::fmi::state::State;
use crf::fmi::variables::{Causality, VarType};
use crf::fmi3::exports::*;
use crf::fmi3::state::Function;
use crf::fmi3::types::*;
use crf::models::{controller, robot};
use host3::Host3;
use panic::{MePanicHost, Message, PanicHost, me_panics_become_fatal, panics_become_fatal};

fn output(desc: &ModelDescription) -> u32 {
    first(desc, VarType::Real, Causality::Output)
}

impl PanicHost for Host3 {
    const ERROR: c_int = fmi3Error;
    const FATAL: c_int = fmi3Fatal;
    type Args = StateArgs;

    fn new(desc: &'static ModelDescription) -> Self {
        Host3::new(desc, "panic")
    }

    fn args(desc: &'static ModelDescription) -> StateArgs {
        StateArgs::new(desc)
    }

    fn init(&self) {
        Host3::init(self);
    }

    fn step_output(&self, t: f64) -> u64 {
        assert_eq!(self.step(t, 1e-3).0, fmi3OK);
        let mut x = [f64::NAN];
        assert_eq!(self.get_float64(&[output(self.desc)], &mut x), fmi3OK);
        x[0].to_bits()
    }

    fn panic_at(&self, site: Site) -> (&'static str, c_int) {
        let out = output(self.desc);
        match site {
            Site::Build => {
                assert_eq!(
                    fmi3EnterInitializationMode(self.c, false, 0.0, 0.0, false, 0.0),
                    fmi3OK
                );
                fault::arm(site);
                (
                    "fmi3ExitInitializationMode",
                    fmi3ExitInitializationMode(self.c),
                )
            }
            Site::Outputs => {
                Host3::init(self);
                fault::arm(site);
                let mut x = [0.0];
                ("fmi3GetFloat64", self.get_float64(&[out], &mut x))
            }
            Site::Step => {
                Host3::init(self);
                fault::arm(site);
                // Not `Host3::step`: what a Fatal step leaves in its out-arguments is undefined.
                let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
                // SAFETY: four writable out-arguments.
                let status = unsafe {
                    fmi3DoStep(
                        self.c, 0.0, 1e-3, false, &mut ev, &mut term, &mut early, &mut last,
                    )
                };
                ("fmi3DoStep", status)
            }
            Site::Save => {
                Host3::init(self);
                fault::arm(site);
                let mut s: fmi3FMUState = null_mut();
                // SAFETY: live instance, a fresh slot.
                let status = unsafe { fmi3GetFMUState(self.c, &mut s) };
                assert!(s.is_null(), "no state object handed out on a panic");
                ("fmi3GetFMUState", status)
            }
        }
    }

    fn messages(&self) -> Vec<Message> {
        self.records()
            .into_iter()
            .map(|r| (r.status, r.category, r.text))
            .collect()
    }

    fn state(&self) -> State {
        Host3::state(self)
    }

    fn functions() -> Vec<&'static str> {
        Function::ALL
            .iter()
            .filter(|f| **f != Function::FreeInstance)
            .map(|f| f.name())
            .collect()
    }

    fn call_valid(&self, function: &str, args: &StateArgs) -> c_int {
        // SAFETY: live instance; FreeInstance is not among the functions.
        let (status, created) =
            unsafe { call_valid(function, self.c, self.desc, 0.0, State::Fatal, args) };
        if let Some(s) = created {
            // SAFETY: the owner is live (the helper: this instance refuses every call).
            assert_eq!(unsafe { s.free() }, fmi3OK);
        }
        status.expect("not fmi3FreeInstance")
    }

    fn free(&mut self) {
        Host3::free(self);
    }
}

impl MePanicHost for Host3 {
    fn new_me(desc: &'static ModelDescription) -> Self {
        Host3::new_me(desc, "panic")
    }

    fn me_args(desc: &'static ModelDescription) -> StateArgs {
        StateArgs::new_me(desc)
    }

    fn run_me(&self) {
        Host3::init(self);
        assert_eq!(update(self), fmi3OK, "{:?}", self.records());
        assert_eq!(fmi3EnterContinuousTimeMode(self.c), fmi3OK);
    }

    fn me_panic_at(&self, site: Site) -> (&'static str, c_int) {
        let mut dx = vec![0.0; self.desc.states().len()];
        match site {
            Site::Outputs => {
                fault::arm(site);
                // SAFETY: a sized buffer.
                let status =
                    unsafe { fmi3GetContinuousStateDerivatives(self.c, dx.as_mut_ptr(), dx.len()) };
                ("fmi3GetContinuousStateDerivatives", status)
            }
            Site::Step => {
                assert_eq!(fmi3EnterEventMode(self.c), fmi3OK);
                fault::arm(site);
                ("fmi3UpdateDiscreteStates", update(self))
            }
            other => panic!("no Model Exchange call for {other:?}"),
        }
    }

    fn me_output(&self, t: f64) -> Vec<u64> {
        assert_eq!(fmi3SetTime(self.c, t), fmi3OK);
        let mut dx = vec![0.0; self.desc.states().len()];
        // SAFETY: a sized buffer.
        let status =
            unsafe { fmi3GetContinuousStateDerivatives(self.c, dx.as_mut_ptr(), dx.len()) };
        assert_eq!(status, fmi3OK, "{:?}", self.records());
        let mut x = [f64::NAN];
        assert_eq!(self.get_float64(&[output(self.desc)], &mut x), fmi3OK);
        dx.push(x[0]);
        dx.into_iter().map(f64::to_bits).collect()
    }
}

/// One fmi3UpdateDiscreteStates; what it leaves in its out-arguments is not looked at (a Fatal
/// call leaves them undefined).
fn update(h: &Host3) -> fmi3Status {
    let (mut need, mut terminate, mut nominals, mut values) = (false, false, false, false);
    let (mut defined, mut next) = (false, 0.0);
    // SAFETY: six writable out-arguments.
    unsafe {
        fmi3UpdateDiscreteStates(
            h.c,
            &mut need,
            &mut terminate,
            &mut nominals,
            &mut values,
            &mut defined,
            &mut next,
        )
    }
}

#[test]
fn a_panic_in_the_model_exchange_plant_is_fatal_for_its_instance_only() {
    me_panics_become_fatal::<Host3>(&robot::DESCRIPTION);
}

#[test]
fn a_panic_in_the_model_exchange_controller_is_fatal_for_its_instance_only() {
    me_panics_become_fatal::<Host3>(&controller::DESCRIPTION);
}

#[test]
fn a_panic_in_the_plant_is_fatal_for_its_instance_only() {
    panics_become_fatal::<Host3>(&robot::DESCRIPTION);
}

#[test]
fn a_panic_in_the_controller_is_fatal_for_its_instance_only() {
    panics_become_fatal::<Host3>(&controller::DESCRIPTION);
}
