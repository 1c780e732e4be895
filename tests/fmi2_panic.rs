//! Panic safety (needs `--features fault-injection`): a panic forced inside the model at each
//! place the FMI layer enters it comes back to the host as fmi2Fatal with a log message; the
//! process goes on, the instance is Fatal and refuses every call of the FMI 2.0 table (whose
//! Fatal column is empty), fmi2FreeInstance still releases it, and other instances are
//! untouched.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

mod support;

use std::ptr::null_mut;

use crf::fmi2::exports::*;
use crf::fmi2::fault::{self, MARKER, Site};
use crf::fmi2::model::ModelDescription;
use crf::fmi2::state::State;
use crf::fmi2::types::*;
use crf::fmi2::variables::{Access, Causality};
use crf::fmus::{controller, robot};
use support::fmi::Fmu;
use support::fmi2_table::*;

const SITES: [Site; 4] = [Site::Build, Site::Outputs, Site::Step, Site::Save];

/// Drives `f` to just before the model is entered at `site`, arms it, and makes that call.
fn panic_at(f: &Fmu, site: Site) -> (&'static str, fmi2Status) {
    let out = first(f.desc, Access::Real, Causality::Output);
    // SAFETY: live instance, local buffers.
    unsafe {
        match site {
            Site::Build => {
                assert_eq!(fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
                assert_eq!(fmi2EnterInitializationMode(f.c), fmi2OK);
                fault::arm(site);
                (
                    "fmi2ExitInitializationMode",
                    fmi2ExitInitializationMode(f.c),
                )
            }
            Site::Outputs => {
                f.init(None);
                fault::arm(site);
                let mut x = 0.0;
                ("fmi2GetReal", fmi2GetReal(f.c, &out, 1, &mut x))
            }
            Site::Step => {
                f.init(None);
                fault::arm(site);
                ("fmi2DoStep", f.step(0.0, 1e-3))
            }
            Site::Save => {
                f.init(None);
                fault::arm(site);
                let mut s: fmi2FMUstate = null_mut();
                let status = fmi2GetFMUstate(f.c, &mut s);
                assert!(s.is_null(), "no state object handed out on a panic");
                ("fmi2GetFMUstate", status)
            }
        }
    }
}

/// A bystander's output after each of steps k0..k0 + n (at t = k·1 ms), as bits.
fn run(f: &Fmu, k0: usize, n: usize) -> Vec<u64> {
    let out = first(f.desc, Access::Real, Causality::Output);
    let name = f.desc.variable(out).unwrap().name;
    (k0..k0 + n)
        .map(|k| {
            assert_eq!(f.step(k as f64 * 1e-3, 1e-3), fmi2OK);
            f.get(name).to_bits()
        })
        .collect()
}

fn panics_become_fatal(desc: &'static ModelDescription) {
    let clean = Fmu::new(desc);
    clean.init(None);
    let expected = run(&clean, 0, 40);
    for site in SITES {
        let bystander = Fmu::new(desc);
        bystander.init(None);
        let first_half = run(&bystander, 0, 20);

        let f = Fmu::new(desc);
        let (function, status) = panic_at(&f, site);
        let at = format!("{} {site:?}", desc.model_name);
        assert_eq!(status, fmi2Fatal, "{at}: {:?}", f.messages());
        let (st, category, text) = f.messages().last().cloned().unwrap();
        assert_eq!(
            (st, category.as_str()),
            (fmi2Fatal, "logStatusError"),
            "{at}"
        );
        assert!(
            text.starts_with(&format!("{function}: internal error, instance unusable"))
                && text.contains(MARKER),
            "{at}: {text}"
        );
        // SAFETY: live instance.
        assert_eq!(unsafe { state_of(f.c) }, State::Fatal, "{at}");

        // Every function of the table is refused in Fatal, and the instance stays Fatal.
        let helper = Fmu::new(desc);
        helper.init(None);
        assert_eq!(helper.step(0.0, 1e-3), fmi2OK);
        let args = StateArgs {
            helper: helper.c,
            bytes: serialised(&helper),
        };
        for (function, _) in TABLE {
            if *function == "fmi2FreeInstance" {
                continue;
            }
            assert!(!allowed(function, State::Fatal));
            let before = f.messages().len();
            // SAFETY: live instance.
            let called = unsafe { call_valid(function, f.c, desc, 0.0, &args) };
            assert_eq!(called.status, Some(fmi2Error), "{at}: {function}");
            let new = &f.messages()[before..];
            assert!(
                new.len() == 1 && new[0].2.starts_with(&format!("{function}: illegal call")),
                "{at}: {function}: {new:?}"
            );
            // SAFETY: live instance.
            assert_eq!(unsafe { state_of(f.c) }, State::Fatal, "{at}: {function}");
            if let Some(mut s) = called.created {
                // SAFETY: a state of this model, live helper.
                assert_eq!(unsafe { fmi2FreeFMUstate(helper.c, &mut s) }, fmi2OK);
            }
        }

        // Another instance of the same model is untouched: its run is that of a clean one.
        let mut whole = first_half;
        whole.extend(run(&bystander, 20, 20));
        assert_eq!(whole, expected, "{at}: bystander");
        // The support guard frees `f` on drop: fmi2FreeInstance releases a Fatal instance.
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
    panics_become_fatal(&robot::DESCRIPTION);
}

#[test]
fn a_panic_in_the_controller_is_fatal_for_its_instance_only() {
    panics_become_fatal(&controller::DESCRIPTION);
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
