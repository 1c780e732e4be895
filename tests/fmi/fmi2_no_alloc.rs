//! After initialisation, fmi2DoStep, fmi2GetReal/Integer/Boolean and fmi2SetReal allocate
//! nothing: a global allocator counts this thread's allocations over a closed loop through the
//! exports, across the first bound exit (PID, 0.7 s), the fault onset (10 s), a stuck φ
//! actuator (10.2 s to 10.5 s), the fault's end (11 s), the plant's saturation episodes on φ
//! and the controller's output-limit episodes on θ, with logging off and with every log
//! category on (event and call messages are formatted on the stack).
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ffi::{CStr, c_char, c_void};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::{controller, robot};

use crate::support::counting_alloc::allocations;
use crate::support::fmi;

/// What the logger saw, counted without allocating (it runs inside the measured calls).
#[derive(Default)]
struct Seen {
    fault_onsets: AtomicUsize,
    bound_exits: AtomicUsize,
    fault_ends: AtomicUsize,
    stuck_starts: AtomicUsize,
    stuck_ends: AtomicUsize,
    saturation_starts: AtomicUsize,
    saturation_ends: AtomicUsize,
    limit_starts: AtomicUsize,
    limit_ends: AtomicUsize,
    calls: AtomicUsize,
    errors: AtomicUsize,
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

/// A non-variadic stand-in for the C-variadic logger (see tests/support/fmi.rs on why that is
/// sound on x86-64 System V); "%s" is the only format the FMU uses.
unsafe extern "C" fn quiet_logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    _format: fmi2String,
    text: *const c_char,
) {
    // SAFETY: env is the leaked &Seen of this test; the strings are NUL-terminated.
    let (seen, category, text) = unsafe {
        (
            &*(env as *const Seen),
            CStr::from_ptr(category).to_bytes(),
            CStr::from_ptr(text).to_bytes(),
        )
    };
    let n = match category {
        b"logEvents" if text.starts_with(b"actuator faults active from t = 10 s") => {
            &seen.fault_onsets
        }
        b"logEvents" if contains(text, b"left the prescribed bounds for the first time") => {
            &seen.bound_exits
        }
        b"logEvents" if text.starts_with(b"actuator faults ended at t = 11 s") => &seen.fault_ends,
        b"logEvents" if text.starts_with(b"actuator 2 (phi) stuck from t = 10.2 s") => {
            &seen.stuck_starts
        }
        b"logEvents" if text.starts_with(b"actuator 2 (phi) no longer stuck from t = 10.5 s") => {
            &seen.stuck_ends
        }
        b"logEvents" if text.starts_with(b"actuator 2 (phi) saturated from t = ") => {
            &seen.saturation_starts
        }
        b"logEvents" if text.starts_with(b"actuator 2 (phi) back within its range +/-3 N") => {
            &seen.saturation_ends
        }
        // θ at its ±2 N, and φ at ±50 N once PID's integral winds up against the plant's 3 N.
        b"logEvents" if text.starts_with(b"output limit on u_F") => &seen.limit_starts,
        b"logEvents" if contains(text, b"back within the output range [-") => &seen.limit_ends,
        b"logCalls" if text.starts_with(b"fmi2") => &seen.calls,
        _ => &seen.errors,
    };
    let _ = status;
    n.fetch_add(1, Relaxed);
}

fn instance(desc: &'static crf::fmi::model::ModelDescription, seen: &'static Seen) -> fmi::Fmu {
    let cb = fmi::callbacks_with(quiet_logger, seen as *const Seen as *mut c_void);
    fmi::Fmu::with_callbacks(desc, Box::leak(Box::default()), cb)
}

/// Sets a Boolean or Integer parameter by name.
fn set_discrete(f: &fmi::Fmu, name: &str, x: i32) {
    let vr = f.vr(name);
    let boolean = matches!(
        f.desc.by_name(name).unwrap().ty,
        crf::fmi::variables::VarType::Boolean
    );
    // SAFETY: one element.
    let status = unsafe {
        if boolean {
            fmi2SetBoolean(f.c, &vr, 1, &x)
        } else {
            fmi2SetInteger(f.c, &vr, 1, &x)
        }
    };
    assert_eq!(status, fmi2OK, "{name}");
}

/// The events beyond the paper: a fault that ends, a stuck φ actuator, a plant range of 3 N on
/// φ (PID commands up to 7.9 N there in the first 12 s) and an output range of ±2 N on θ (PID:
/// up to 3.3 N).
fn with_every_event(plant: &fmi::Fmu, ctrl: &fmi::Fmu) {
    set_discrete(plant, "fault_recovers", 1);
    assert_eq!(plant.set("fault_end", 11.0), fmi2OK);
    set_discrete(plant, "stuck_enabled", 1);
    set_discrete(plant, "stuck_joint", 2);
    assert_eq!(plant.set("stuck_start", 10.2), fmi2OK);
    assert_eq!(plant.set("stuck_duration", 0.3), fmi2OK);
    assert_eq!(plant.set("actuator_limit2", 3.0), fmi2OK);
    assert_eq!(ctrl.set("u_F_min1", -2.0), fmi2OK);
    assert_eq!(ctrl.set("u_F_max1", 2.0), fmi2OK);
}

/// Runs 12 s of the closed loop and returns this thread's allocations during it.
fn allocations_in_loop(algorithm: i32, log_all: bool, seen: &'static Seen) -> usize {
    let plant = instance(&robot::DESCRIPTION, seen);
    let ctrl = instance(&controller::DESCRIPTION, seen);
    with_every_event(&plant, &ctrl);
    if log_all {
        for f in [&plant, &ctrl] {
            // SAFETY: no category list: every category.
            assert_eq!(
                unsafe { fmi2SetDebugLogging(f.c, fmi2True, 0, std::ptr::null()) },
                fmi2OK
            );
        }
    }
    let mut l = fmi::Loop::of(plant, ctrl, algorithm);
    let counters = [
        controller::SAMPLES_OUTSIDE,
        controller::BARRIER_CLAMPS,
        controller::SAMPLES_LIMITED,
    ];
    let (mut n, mut ok) = ([0; 3], 0);
    let mut t = 0.0;
    let before = allocations();
    for _ in 0..12_000 {
        l.exchange();
        // SAFETY: arrays of the given lengths.
        unsafe {
            assert_eq!(
                fmi2GetInteger(l.ctrl.c, counters.as_ptr(), 3, n.as_mut_ptr()),
                fmi2OK
            );
            assert_eq!(
                fmi2GetBoolean(l.ctrl.c, &controller::BOUND_OK, 1, &mut ok),
                fmi2OK
            );
        }
        l.step(t, 1e-3);
        t += 1e-3;
    }
    let during = allocations() - before;
    assert!(t > 11.9);
    assert!(n[2] > 0, "the output limit clamped samples: {n:?}");
    // The counter sees allocations made inside the exports: fmi2GetFMUstate allocates a state.
    let after = allocations();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: a NULL slot asks for a new state, freed right after.
    unsafe {
        assert_eq!(fmi2GetFMUstate(l.plant.c, &mut state), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(l.plant.c, &mut state), fmi2OK);
    }
    assert!(
        allocations() > after,
        "the counter counts the FMU's allocations"
    );
    during
}

fn seen() -> &'static Seen {
    Box::leak(Box::default())
}

#[test]
fn the_loop_allocates_nothing_with_logging_off() {
    for algorithm in [1, 2] {
        let s = seen();
        assert_eq!(
            allocations_in_loop(algorithm, false, s),
            0,
            "algorithm {algorithm}"
        );
        let logged = [
            &s.fault_onsets,
            &s.bound_exits,
            &s.fault_ends,
            &s.stuck_starts,
            &s.saturation_starts,
            &s.limit_starts,
        ];
        assert_eq!(logged.iter().map(|n| n.load(Relaxed)).sum::<usize>(), 0);
        assert_eq!(s.errors.load(Relaxed), 0);
    }
}

#[test]
fn the_loop_allocates_nothing_with_every_category_logged() {
    // PID leaves the bounds at 0.7 s, so both events fire inside the measured loop.
    let s = seen();
    assert_eq!(allocations_in_loop(2, true, s), 0);
    assert_eq!(
        s.fault_onsets.load(Relaxed),
        1,
        "the plant logged the fault onset"
    );
    assert_eq!(
        s.bound_exits.load(Relaxed),
        1,
        "the controller logged the bound exit"
    );
    for (what, n) in [
        ("fault end", &s.fault_ends),
        ("stuck start", &s.stuck_starts),
        ("stuck end", &s.stuck_ends),
    ] {
        assert_eq!(n.load(Relaxed), 1, "the plant logged the {what}");
    }
    for (what, n) in [
        ("plant saturation starts", &s.saturation_starts),
        ("plant saturation ends", &s.saturation_ends),
        ("output-limit starts", &s.limit_starts),
        ("output-limit ends", &s.limit_ends),
    ] {
        assert!(n.load(Relaxed) >= 1, "{what}: {}", n.load(Relaxed));
    }
    assert!(s.calls.load(Relaxed) > 12_000 * 6, "every call was traced");
    assert_eq!(s.errors.load(Relaxed), 0);
}
