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
use panic::{Message, PanicHost, panics_become_fatal};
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

    fn functions() -> Vec<&'static str> {
        TABLE
            .iter()
            .map(|(f, _)| *f)
            .filter(|f| *f != "fmi2FreeInstance")
            .inspect(|f| assert!(!allowed(f, State::Fatal), "{f} in Fatal"))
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
