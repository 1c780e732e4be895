//! Reproducers of the bugs the fuzzers (tests/fmi/fuzz_fmi/) found, one test each, through the
//! exported functions.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use support::host::Host;

fn running(desc: &'static crf::fmi::model::ModelDescription) -> Host {
    let h = Host::new(desc, "regression");
    assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(h.c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(h.c), fmi2OK);
    h
}

/// A communication step of 1e300 s without a stop time made the plant's RK4 loop run for
/// ever (it splits a step into ⌈h / internal_step⌉ sub-steps), hanging the host. Now a step
/// needing more sub-steps than a bound is refused with fmi2Error and a reason, and the
/// instance stays usable.
#[test]
fn a_giant_step_is_refused_not_run_for_ever() {
    for h in [1e300, f64::MAX, 1e9] {
        let p = running(&robot::DESCRIPTION);
        assert_eq!(fmi2DoStep(p.c, 0.0, h, 1), fmi2Error);
        let r = p.records();
        assert!(r.last().unwrap().text.contains("internal steps"), "{r:?}");
        assert_eq!(fmi2DoStep(p.c, 0.0, 1e-3, 1), fmi2OK, "{:?}", p.records());
    }
    // The controller takes any step in constant time (its adaptive states may blow up, which
    // is reported as a failed step, never a panic).
    let c = running(&controller::DESCRIPTION);
    assert_ne!(fmi2DoStep(c.c, 0.0, 1e300, 1), fmi2Fatal);
}

/// The controller took a step of h = f64::MAX with fmi2OK (its control had been finite at the
/// sample), after which u_F read back as inf with fmi2OK. Now no getter returns fmi2OK with a
/// non-finite value: the read fails, names the variable and writes nothing.
#[test]
fn no_infinite_output_with_ok_after_an_overflowing_step() {
    for algorithm in [1, 2, 3] {
        let c = Host::new(&controller::DESCRIPTION, "regression");
        let alg = c.vr("algorithm");
        assert_eq!(c.set_integer(&[alg], &[algorithm]), fmi2OK);
        assert_eq!(fmi2SetupExperiment(c.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c.c), fmi2OK);
        let step = fmi2DoStep(c.c, 0.0, f64::MAX, 1);
        assert_ne!(step, fmi2Fatal);
        let vrs: Vec<u32> = controller::DESCRIPTION
            .variables
            .iter()
            .filter(|v| v.ty == crf::fmi::variables::VarType::Real)
            .map(|v| v.vr)
            .collect();
        for vr in vrs {
            let mut x = 12.5;
            // SAFETY: one element each.
            let s = unsafe { fmi2GetReal(c.c, &vr, 1, &mut x) };
            if s == fmi2OK {
                assert!(
                    x.is_finite(),
                    "algorithm {algorithm}: vr {vr} = {x} with fmi2OK"
                );
            } else {
                assert_eq!(x, 12.5, "a failed get wrote its output");
                let last = c.records().last().unwrap().text.clone();
                assert!(last.contains(&format!("vr {vr} (")), "{last}");
            }
        }
    }
}

/// Two steps of h = f64::MAX on a PID controller (which steps in constant time) took its clock
/// to t = inf with fmi2OK, so fmi2GetRealStatus(fmi2LastSuccessfulTime) answered inf. Now a
/// step whose end time overflows is refused and the clock stays finite.
#[test]
fn the_clock_never_overflows_to_infinity() {
    let c = Host::new(&controller::DESCRIPTION, "regression");
    let alg = c.vr("algorithm");
    assert_eq!(c.set_integer(&[alg], &[2]), fmi2OK);
    assert_eq!(fmi2SetupExperiment(c.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c.c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c.c), fmi2OK);
    let mut t = 0.0;
    for _ in 0..2 {
        let s = fmi2DoStep(c.c, t, f64::MAX, 1);
        if s != fmi2OK {
            assert!(
                c.records().last().unwrap().text.contains("overflow"),
                "{:?}",
                c.records()
            );
            break;
        }
        t += f64::MAX;
    }
    let mut now = f64::NAN;
    // SAFETY: one writable double.
    let s = unsafe { fmi2GetRealStatus(c.c, fmi2LastSuccessfulTime, &mut now) };
    assert!(s != fmi2OK || now.is_finite(), "t = {now} with fmi2OK");
}
