//! After initialisation, fmi2DoStep, fmi2GetReal/Integer/Boolean and fmi2SetReal allocate
//! nothing: a global allocator counts this thread's allocations over a closed loop through the
//! exports, across the first bound exit (PID, 0.7 s) and the fault onset (10 s), with logging
//! off and with every log category on (event and call messages are formatted on the stack).
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ffi::{CStr, c_char, c_void};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::fmus::{controller, robot};

#[path = "support/counting_alloc.rs"]
mod counting_alloc;
#[path = "support/fmi.rs"]
mod fmi;
use counting_alloc::{Counting, allocations};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// What the logger saw, counted without allocating (it runs inside the measured calls).
#[derive(Default)]
struct Seen {
    fault_onsets: AtomicUsize,
    bound_exits: AtomicUsize,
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
        b"logCalls" if text.starts_with(b"fmi2") => &seen.calls,
        _ => &seen.errors,
    };
    let _ = status;
    n.fetch_add(1, Relaxed);
}

fn instance(desc: &'static crf::fmi2::model::ModelDescription, seen: &'static Seen) -> fmi::Fmu {
    let cb = fmi::callbacks_with(quiet_logger, seen as *const Seen as *mut c_void);
    fmi::Fmu::with_callbacks(desc, Box::leak(Box::default()), cb)
}

/// Runs 12 s of the closed loop and returns this thread's allocations during it.
fn allocations_in_loop(algorithm: i32, log_all: bool, seen: &'static Seen) -> usize {
    let plant = instance(&robot::DESCRIPTION, seen);
    let ctrl = instance(&controller::DESCRIPTION, seen);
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
    let counters = [controller::SAMPLES_OUTSIDE, controller::BARRIER_CLAMPS];
    let (mut n, mut ok) = ([0; 2], 0);
    let mut t = 0.0;
    let before = allocations();
    for _ in 0..12_000 {
        l.exchange();
        // SAFETY: arrays of the given lengths.
        unsafe {
            assert_eq!(
                fmi2GetInteger(l.ctrl.c, counters.as_ptr(), 2, n.as_mut_ptr()),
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
        assert_eq!(
            s.fault_onsets.load(Relaxed) + s.bound_exits.load(Relaxed),
            0
        );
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
    assert!(s.calls.load(Relaxed) > 12_000 * 6, "every call was traced");
    assert_eq!(s.errors.load(Relaxed), 0);
}
