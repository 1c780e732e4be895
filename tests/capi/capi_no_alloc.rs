//! After create, the C API's loop calls allocate nothing, on their success and their error
//! paths: a global allocator that counts this thread's allocations, around sample, advance,
//! step, the getters and rejected calls.

use std::ptr::{null, null_mut};

use crf::capi::CrfStatus::*;
use crf::capi::*;

use crate::support::counting_alloc::allocations;

#[test]
fn loop_calls_allocate_nothing_after_create() {
    unsafe {
        let mut pp = std::mem::MaybeUninit::uninit();
        let mut cp = std::mem::MaybeUninit::uninit();
        assert_eq!(crf_plant_default_params(pp.as_mut_ptr()), CRF_OK);
        assert_eq!(crf_controller_default_params(cp.as_mut_ptr()), CRF_OK);
        let (mut plant, mut controller) = (null_mut(), null_mut());
        assert_eq!(crf_plant_create(pp.as_ptr(), &mut plant), CRF_OK);
        assert_eq!(crf_controller_create(cp.as_ptr(), &mut controller), CRF_OK);
        let mut x = CrfPlantState::default();
        let mut d = CrfDiagnostics::default();
        let mut o = CrfPlantOutputs::default();
        let mut n = CrfCounters::default();
        let mut u = [0.0; 2];
        let nan = [f64::NAN; 2];

        let before = allocations();
        // Across the fault onset at 10 s; both sample + advance and the one-call step.
        for k in 0..12_000u32 {
            let t = f64::from(k) * 1e-3;
            assert_eq!(crf_plant_state(plant, &mut x), CRF_OK);
            let (q, qd) = (x.q.as_ptr(), x.q_dot.as_ptr());
            if k % 2 == 0 {
                assert_eq!(
                    crf_controller_sample(controller, t, q, qd, u.as_mut_ptr(), &mut d),
                    CRF_OK
                );
                assert_eq!(crf_controller_advance(controller, 1e-3), CRF_OK);
            } else {
                let s = crf_controller_step(controller, t, q, qd, 1e-3, u.as_mut_ptr(), &mut d);
                assert_eq!(s, CRF_OK);
            }
            assert_eq!(crf_plant_step(plant, t, 1e-3, u.as_ptr(), &mut x), CRF_OK);
            assert_eq!(crf_plant_outputs(plant, &mut o), CRF_OK);
            assert_eq!(crf_controller_counters(controller, &mut n), CRF_OK);
            if k % 1000 == 0 {
                // Error paths format their messages into fixed buffers.
                let s = crf_controller_sample(
                    controller,
                    t,
                    nan.as_ptr(),
                    qd,
                    u.as_mut_ptr(),
                    null_mut(),
                );
                assert_eq!(s, CRF_ERR_NON_FINITE);
                assert_eq!(
                    crf_controller_advance(controller, 1e-3),
                    CRF_ERR_NOT_SAMPLED
                );
                assert_eq!(
                    crf_plant_step(plant, t, 1e-3, null(), null_mut()),
                    CRF_ERR_NULL_POINTER
                );
                assert_eq!(crf_controller_reset(null_mut()), CRF_ERR_NULL_POINTER);
                std::hint::black_box(crf_controller_last_error(controller));
                std::hint::black_box(crf_last_error());
            }
        }
        let after = allocations();
        assert_eq!(after - before, 0, "allocations in the loop calls");
        assert_eq!(n.samples, 12_000);
        assert!(x.q.iter().all(|v| v.is_finite()));

        // The counter works: the state functions do allocate.
        let mut size = 0usize;
        assert_eq!(crf_controller_state_size(controller, &mut size), CRF_OK);
        assert!(allocations() > after);

        crf_controller_free(controller);
        crf_plant_free(plant);
    }
}
