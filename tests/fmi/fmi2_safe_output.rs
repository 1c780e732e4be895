//! The controller FMU's output limit (parameters, outputs, validation) and the events of both
//! FMUs beyond the fault onset and the bound exit, through the exports.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use crate::support;

use std::ffi::CString;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};
use support::fmi::Fmu;

fn get_int(f: &Fmu, vr: u32) -> i32 {
    let mut x = -1;
    // SAFETY: one element.
    assert_eq!(unsafe { fmi2GetInteger(f.c, &vr, 1, &mut x) }, fmi2OK);
    x
}

fn log_events(f: &Fmu) {
    let events = CString::new("logEvents").unwrap();
    let list = [events.as_ptr()];
    // SAFETY: one category name.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(f.c, 1, 1, list.as_ptr()) },
        fmi2OK
    );
}

fn events(f: &Fmu) -> Vec<String> {
    f.messages()
        .into_iter()
        .filter(|m| m.1 == "logEvents")
        .map(|m| m.2)
        .collect()
}

/// A PID controller fed θ = `theta` for 10 samples, then θ = 0 for 10: u_F1 = −K_p θ − …
/// = −100 N beyond −50 N at first, back inside after. Returns (u_F1, u_F_raw1) per sample.
fn pid_run(c: &Fmu) -> Vec<(f64, f64)> {
    assert_eq!(c.set_int("algorithm", 2), fmi2OK);
    c.init(None);
    let mut out = Vec::new();
    let mut t = 0.0;
    for k in 0..20 {
        assert_eq!(c.set("theta", if k < 10 { 10.0 } else { 0.0 }), fmi2OK);
        out.push((c.get("u_F1"), c.get("u_F_raw1")));
        assert_eq!(c.step(t, 1e-3), fmi2OK, "{:?}", c.messages());
        t += 1e-3;
    }
    out
}

#[test]
fn the_output_limit_clamps_counts_and_logs_its_episodes() {
    let c = Fmu::new(&controller::DESCRIPTION);
    log_events(&c);
    let run = pid_run(&c);
    for (k, (u, raw)) in run.iter().enumerate() {
        if k < 10 {
            assert!(*raw < -50.0, "sample {k}: raw {raw}");
            assert_eq!(*u, -50.0, "sample {k}");
        } else {
            assert!(raw.abs() < 50.0 && u == raw, "sample {k}: {u} {raw}");
        }
    }
    assert_eq!(get_int(&c, controller::SAMPLES_LIMITED), 10);
    let ev = events(&c);
    let starts: Vec<_> = ev
        .iter()
        .filter(|m| m.starts_with("output limit on"))
        .collect();
    let ends: Vec<_> = ev
        .iter()
        .filter(|m| m.contains("back within the output range"))
        .collect();
    assert_eq!(starts.len(), 1, "{ev:?}");
    assert!(
        starts[0].starts_with("output limit on u_F1 (theta) from t = 0 s")
            && starts[0].contains("the controller emits -50 N (range [-50, 50] N)"),
        "{}",
        starts[0]
    );
    assert_eq!(ends.len(), 1, "{ev:?}");
    assert!(
        ends[0].starts_with("u_F1 (theta) back within the output range [-50, 50] N from t = 0.01"),
        "{}",
        ends[0]
    );

    // Switched off: the law's command as is, nothing counted or logged.
    let off = Fmu::new(&controller::DESCRIPTION);
    log_events(&off);
    assert_eq!(off.set_bool("output_limit_enabled", false), fmi2OK);
    for (u, raw) in pid_run(&off) {
        assert_eq!(u.to_bits(), raw.to_bits());
    }
    assert!(off.get("u_F1").abs() < 50.0);
    assert_eq!(get_int(&off, controller::SAMPLES_LIMITED), 0);
    assert!(
        !events(&off).iter().any(|m| m.contains("output")),
        "{:?}",
        events(&off)
    );

    // Without the category, nothing of it reaches the logger.
    let quiet = Fmu::new(&controller::DESCRIPTION);
    pid_run(&quiet);
    assert_eq!(get_int(&quiet, controller::SAMPLES_LIMITED), 10);
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());
}

#[test]
fn the_output_range_is_validated() {
    let c = Fmu::new(&controller::DESCRIPTION);
    // The declared bounds: min <= 0 <= max, finite.
    assert_eq!(c.set("u_F_min1", 1.0), fmi2Error);
    assert_eq!(c.set("u_F_max2", -1.0), fmi2Error);
    assert_eq!(c.set("u_F_max1", f64::NAN), fmi2Error);
    assert!(
        c.last_message().contains("u_F_max1"),
        "{}",
        c.last_message()
    );
    // An empty range passes the bounds but not the controller.
    assert_eq!(c.set("u_F_min2", 0.0), fmi2OK);
    assert_eq!(c.set("u_F_max2", 0.0), fmi2OK);
    assert_eq!(fmi2SetupExperiment(c.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c.c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c.c), fmi2Error);
    let m = c.last_message();
    assert!(m.contains("u_F_max2") && m.contains("above min[1]"), "{m}");
}

#[test]
fn the_plant_logs_fault_end_stuck_window_and_saturation_episodes() {
    let p = Fmu::new(&robot::DESCRIPTION);
    log_events(&p);
    assert_eq!(p.set("internal_step", 0.01), fmi2OK);
    assert_eq!(p.set_bool("fault_recovers", true), fmi2OK);
    assert_eq!(p.set("fault_end", 10.55), fmi2OK);
    assert_eq!(p.set_bool("stuck_enabled", true), fmi2OK);
    assert_eq!(p.set_int("stuck_joint", 2), fmi2OK);
    assert_eq!(p.set("stuck_start", 10.25), fmi2OK);
    assert_eq!(p.set("stuck_duration", 0.25), fmi2OK);
    p.init(None);
    let mut t = 0.0;
    for k in 0..1100 {
        // 60 N on θ over [10.6, 10.7): beyond the 50 N range.
        let u = if (1060..1070).contains(&k) { 60.0 } else { 0.0 };
        assert_eq!(p.set("u_F1", u), fmi2OK);
        assert_eq!(p.step(t, 0.01), fmi2OK);
        t += 0.01;
    }
    let ev = events(&p);
    let expected = [
        "actuator faults active from t = 10 s",
        "actuator 2 (phi) stuck from t = 10.25 s to t = 10.5 s: it delivers none of its command (rho2 = 0)",
        "actuator 2 (phi) no longer stuck from t = 10.5 s",
        "actuator faults ended at t = 10.55 s: rho = 1 and varsigma = 0 again",
        // The step starting at the 1060th t += 0.01, which is 10.6 up to rounding.
        "actuator 1 (theta) saturated from t = 10.59999",
        "actuator 1 (theta) back within its range +/-50 N from t = 10.69999",
    ];
    assert_eq!(ev.len(), expected.len(), "{ev:?}");
    for (got, want) in ev.iter().zip(expected) {
        assert!(got.starts_with(want), "{got:?} should start with {want:?}");
    }
    assert!(
        ev[4].contains("u_F1 = 6.000000e1 N is beyond its range +/-50 N"),
        "{}",
        ev[4]
    );

    // Without the category, nothing of it reaches the logger.
    let quiet = Fmu::new(&robot::DESCRIPTION);
    assert_eq!(quiet.set_bool("stuck_enabled", true), fmi2OK);
    quiet.init(None);
    assert_eq!(quiet.set("u_F1", 60.0), fmi2OK);
    for k in 0..1100 {
        assert_eq!(quiet.step(k as f64 * 0.01, 0.01), fmi2OK);
    }
    assert!(quiet.messages().is_empty(), "{:?}", quiet.messages());
}
