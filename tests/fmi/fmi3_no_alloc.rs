//! After initialisation, fmi3DoStep and the FMI 3.0 getters and setters (Float64, Int32, Int64,
//! Boolean) allocate nothing: a global allocator counts this thread's allocations over a closed
//! loop through the FMI 3.0 exports, across PID's first bound exit (0.7 s) and the fault onset
//! (10 s), with logging off and with every log category on (messages are formatted on the
//! stack, docs/fmi3.md §2).
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use std::ffi::{CString, c_void};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

use crf::fmi::model::ModelDescription;
use crf::fmi3::exports::*;
use crf::fmi3::types::*;
use crf::models::{controller, robot};

use crate::support::counting_alloc::allocations;

/// Messages seen, counted without allocating (the logger runs inside the measured calls).
static MESSAGES: AtomicUsize = AtomicUsize::new(0);

unsafe extern "C" fn count_log(_: *mut c_void, _: fmi3Status, _: fmi3String, _: fmi3String) {
    MESSAGES.fetch_add(1, Relaxed);
}

fn instantiate(desc: &ModelDescription, logging: bool) -> fmi3Instance {
    let token = CString::new(desc.guid()).unwrap();
    // SAFETY: valid strings and callback; no intermediate variables.
    let c = unsafe {
        fmi3InstantiateCoSimulation(
            c"x".as_ptr(),
            token.as_ptr(),
            null(),
            false,
            logging,
            false,
            false,
            null(),
            0,
            null_mut(),
            Some(count_log),
            None,
        )
    };
    assert!(!c.is_null());
    c
}

fn vr(desc: &ModelDescription, name: &str) -> u32 {
    desc.by_name(name).unwrap().vr
}

/// Runs PID for 10.5 s and returns the allocations counted after initialisation.
fn closed_loop(logging: bool) -> usize {
    let (r, c) = (&robot::DESCRIPTION, &controller::DESCRIPTION);
    let plant = instantiate(r, logging);
    let ctrl = instantiate(c, logging);
    let algorithm = vr(c, "algorithm");
    // SAFETY: one element each.
    assert_eq!(unsafe { fmi3SetInt64(ctrl, &algorithm, 1, &2, 1) }, fmi3OK);
    for f in [plant, ctrl] {
        assert_eq!(
            fmi3EnterInitializationMode(f, false, 0.0, 0.0, false, 0.0),
            fmi3OK
        );
        assert_eq!(fmi3ExitInitializationMode(f), fmi3OK);
    }
    let state_names = ["theta", "phi", "theta_dot", "phi_dot"];
    let plant_state = state_names.map(|n| vr(r, n));
    let ctrl_state = state_names.map(|n| vr(c, n));
    let force = ["u_F1", "u_F2"].map(|n| vr(c, n));
    let plant_force = ["u_F1", "u_F2"].map(|n| vr(r, n));
    let bound_ok = vr(c, "bound_ok");
    let counts: Vec<u32> = c
        .outputs()
        .filter(|v| v.ty == crf::fmi::variables::VarType::Integer)
        .map(|v| v.vr)
        .collect();
    let mut count_values = vec![0i32; counts.len()];
    let (mut x, mut u, mut ok, mut alg) = ([0.0; 4], [0.0; 2], false, 0i64);
    let (mut ev, mut term, mut early, mut last) = (false, false, false, 0.0);
    let h = 1e-3;
    let before = allocations();
    let mut t = 0.0;
    // SAFETY: every array holds the number of elements passed.
    unsafe {
        for _ in 0..10_500 {
            assert_eq!(
                fmi3GetFloat64(plant, plant_state.as_ptr(), 4, x.as_mut_ptr(), 4),
                0
            );
            assert_eq!(
                fmi3SetFloat64(ctrl, ctrl_state.as_ptr(), 4, x.as_ptr(), 4),
                0
            );
            assert_eq!(
                fmi3GetFloat64(ctrl, force.as_ptr(), 2, u.as_mut_ptr(), 2),
                0
            );
            assert_eq!(fmi3GetBoolean(ctrl, &bound_ok, 1, &mut ok, 1), 0);
            let n = counts.len();
            let got = fmi3GetInt32(ctrl, counts.as_ptr(), n, count_values.as_mut_ptr(), n);
            assert_eq!(got, 0);
            assert_eq!(fmi3GetInt64(ctrl, &algorithm, 1, &mut alg, 1), 0);
            assert_eq!(
                fmi3SetFloat64(plant, plant_force.as_ptr(), 2, u.as_ptr(), 2),
                0
            );
            for f in [plant, ctrl] {
                let st = fmi3DoStep(f, t, h, true, &mut ev, &mut term, &mut early, &mut last);
                assert_eq!(st, fmi3OK);
            }
            t += h;
        }
    }
    let n = allocations() - before;
    assert_eq!(alg, 2);
    assert!(!ok, "PID has left the bounds by 10.5 s");
    unsafe {
        fmi3FreeInstance(plant);
        fmi3FreeInstance(ctrl);
    }
    n
}

#[test]
fn fmi3_step_and_getters_setters_allocate_nothing_after_initialisation() {
    assert_eq!(closed_loop(false), 0, "allocations with logging off");
    let before = MESSAGES.load(Relaxed);
    assert_eq!(closed_loop(true), 0, "allocations with every category on");
    // The loop was traced: the logger was called (so the zero above covers message building).
    assert!(MESSAGES.load(Relaxed) - before > 10_500);
}
