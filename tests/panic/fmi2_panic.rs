//! Panic safety of the FMI 2.0 exports (needs `--features fault-injection`): the check of
//! `support/panic.rs` through fmi2 calls. A panic forced inside the model comes back as fmi2Fatal
//! with a log message; the instance refuses every call of the FMI 2.0 table (whose Fatal column
//! is empty), fmi2FreeInstance still releases it, and other instances are untouched.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support::{self, panic};

use std::ffi::c_int;
use std::ptr::null_mut;

use crf::fmi::fault::{self, Site};
use crf::fmi::model::ModelDescription;
use crf::fmi::variables::{Access, Causality};
use crf::fmi2::exports::*;
use crf::fmi2::state::State;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use panic::{MePanicHost, Message, PanicHost, me_panics_become_fatal, panics_become_fatal};
use support::fmi::Fmu;
use support::fmi2_table::*;

/// The helper instance that owns the FMU states the refused calls are handed; `StateArgs` holds
/// its raw pointer, this guard keeps it alive and frees it.
pub struct Args {
    _helper: Fmu,
    state: StateArgs,
}

impl PanicHost for Fmu {
    const ERROR: c_int = fmi2Error;
    const FATAL: c_int = fmi2Fatal;
    type Args = Args;

    fn new(desc: &'static ModelDescription) -> Self {
        Fmu::new(desc)
    }

    fn args(desc: &'static ModelDescription) -> Args {
        let helper = Fmu::new(desc);
        helper.init(None);
        assert_eq!(helper.step(0.0, 1e-3), fmi2OK);
        let state = StateArgs {
            helper: helper.c,
            bytes: serialised(&helper),
        };
        Args {
            _helper: helper,
            state,
        }
    }

    fn init(&self) {
        Fmu::init(self, None);
    }

    fn step_output(&self, t: f64) -> u64 {
        assert_eq!(self.step(t, 1e-3), fmi2OK);
        let out = first(self.desc, Access::Real, Causality::Output);
        self.get(self.desc.variable(out).unwrap().name).to_bits()
    }

    fn panic_at(&self, site: Site) -> (&'static str, c_int) {
        let out = first(self.desc, Access::Real, Causality::Output);
        // SAFETY: live instance, local buffers.
        unsafe {
            match site {
                Site::Build => {
                    assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
                    assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
                    fault::arm(site);
                    (
                        "fmi2ExitInitializationMode",
                        fmi2ExitInitializationMode(self.c),
                    )
                }
                Site::Outputs => {
                    Fmu::init(self, None);
                    fault::arm(site);
                    let mut x = 0.0;
                    ("fmi2GetReal", fmi2GetReal(self.c, &out, 1, &mut x))
                }
                Site::Step => {
                    Fmu::init(self, None);
                    fault::arm(site);
                    ("fmi2DoStep", self.step(0.0, 1e-3))
                }
                Site::Save => {
                    Fmu::init(self, None);
                    fault::arm(site);
                    let mut s: fmi2FMUstate = null_mut();
                    let status = fmi2GetFMUstate(self.c, &mut s);
                    assert!(s.is_null(), "no state object handed out on a panic");
                    ("fmi2GetFMUstate", status)
                }
            }
        }
    }

    fn messages(&self) -> Vec<Message> {
        Fmu::messages(self)
    }

    fn state(&self) -> State {
        // SAFETY: live instance.
        unsafe { state_of(self.c) }
    }

    /// Both interface types' functions: a Fatal instance refuses the other type's too.
    fn functions() -> Vec<&'static str> {
        let mut all: Vec<&'static str> = TABLE.iter().chain(ME_TABLE).map(|(f, _)| *f).collect();
        all.sort_unstable();
        all.dedup();
        all.into_iter()
            .filter(|f| *f != "fmi2FreeInstance")
            .inspect(|f| {
                let allowed = standard_allows(false, f, State::Fatal);
                assert!(
                    !allowed && !standard_allows(true, f, State::Fatal),
                    "{f} in Fatal"
                );
            })
            .collect()
    }

    fn call_valid(&self, function: &str, args: &Args) -> c_int {
        // SAFETY: live instance; FreeInstance is not among the functions.
        let called = unsafe { call_valid(function, self.c, self.desc, 0.0, &args.state) };
        if let Some(s) = called.created {
            // SAFETY: the owner is live (the helper: this instance refuses every call).
            assert_eq!(unsafe { s.free() }, fmi2OK);
        }
        called.status.expect("not fmi2FreeInstance")
    }

    fn free(&mut self) {
        // SAFETY: our instance, freed once: the guard's drop then frees NULL, a no-op.
        unsafe { fmi2FreeInstance(self.c) };
        self.c = null_mut();
    }
}

impl MePanicHost for Fmu {
    fn new_me(desc: &'static ModelDescription) -> Self {
        Fmu::new_me(desc)
    }

    fn me_args(desc: &'static ModelDescription) -> Args {
        let helper = Fmu::new_me(desc);
        helper.init(None);
        let state = StateArgs {
            helper: helper.c,
            bytes: serialised(&helper),
        };
        Args {
            _helper: helper,
            state,
        }
    }

    fn run_me(&self) {
        Fmu::init(self, None);
        self.settle_event();
        assert_eq!(fmi2EnterContinuousTimeMode(self.c), fmi2OK);
    }

    fn me_panic_at(&self, site: Site) -> (&'static str, c_int) {
        let mut dx = vec![0.0; self.desc.states().len()];
        match site {
            Site::Outputs => {
                fault::arm(site);
                // SAFETY: a sized buffer.
                let status = unsafe { fmi2GetDerivatives(self.c, dx.as_mut_ptr(), dx.len()) };
                ("fmi2GetDerivatives", status)
            }
            Site::Step => {
                assert_eq!(fmi2EnterEventMode(self.c), fmi2OK);
                fault::arm(site);
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: fmi2False,
                    terminateSimulation: fmi2False,
                    nominalsOfContinuousStatesChanged: fmi2False,
                    valuesOfContinuousStatesChanged: fmi2False,
                    nextEventTimeDefined: fmi2False,
                    nextEventTime: 0.0,
                };
                // SAFETY: a writable struct.
                let status = unsafe { fmi2NewDiscreteStates(self.c, &mut info) };
                ("fmi2NewDiscreteStates", status)
            }
            other => panic!("no Model Exchange call for {other:?}"),
        }
    }

    fn me_output(&self, t: f64) -> Vec<u64> {
        assert_eq!(fmi2SetTime(self.c, t), fmi2OK);
        let mut dx = vec![0.0; self.desc.states().len()];
        // SAFETY: a sized buffer.
        let status = unsafe { fmi2GetDerivatives(self.c, dx.as_mut_ptr(), dx.len()) };
        assert_eq!(status, fmi2OK, "{:?}", self.messages());
        let out = first(self.desc, Access::Real, Causality::Output);
        dx.push(self.get(self.desc.variable(out).unwrap().name));
        dx.into_iter().map(f64::to_bits).collect()
    }
}

fn serialised(helper: &Fmu) -> Vec<u8> {
    let mut s: fmi2FMUstate = null_mut();
    let mut n = 0usize;
    // SAFETY: live instance, sized buffer.
    unsafe {
        assert_eq!(fmi2GetFMUstate(helper.c, &mut s), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(helper.c, s, &mut n), fmi2OK);
        let mut bytes = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(helper.c, s, bytes.as_mut_ptr() as *mut fmi2Byte, n),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(helper.c, &mut s), fmi2OK);
        bytes
    }
}

#[test]
fn a_panic_in_the_plant_is_fatal_for_its_instance_only() {
    panics_become_fatal::<Fmu>(&robot::DESCRIPTION);
}

#[test]
fn a_panic_in_the_controller_is_fatal_for_its_instance_only() {
    panics_become_fatal::<Fmu>(&controller::DESCRIPTION);
}

#[test]
fn a_panic_in_the_model_exchange_plant_is_fatal_for_its_instance_only() {
    me_panics_become_fatal::<Fmu>(&robot::DESCRIPTION);
}

#[test]
fn a_panic_in_the_model_exchange_controller_is_fatal_for_its_instance_only() {
    me_panics_become_fatal::<Fmu>(&controller::DESCRIPTION);
}

/// Arming is per thread and once: an armed site that is never reached leaves other threads'
/// instances alone, and disarm clears it.
#[test]
fn arming_is_per_thread() {
    fault::arm(Site::Step);
    let other = std::thread::spawn(|| {
        let f = Fmu::new(&robot::DESCRIPTION);
        f.init(None);
        f.step(0.0, 1e-3)
    });
    assert_eq!(other.join().unwrap(), fmi2OK);
    fault::disarm();
    let f = Fmu::new(&robot::DESCRIPTION);
    f.init(None);
    assert_eq!(f.step(0.0, 1e-3), fmi2OK);
}
