//! Error behaviour of the C API, called from Rust exactly as C would call it: NULL handles,
//! NULL and misaligned pointers, NaN/Inf inputs, invalid parameters, handles of the wrong kind,
//! advance without sample, divergence, and where each message ends up.

use std::ffi::CStr;
use std::ptr::{null, null_mut};

use crf::capi::CrfStatus::{self, *};
use crf::capi::*;
use crf::robot::integrator::Integrator;

fn text(p: *const std::ffi::c_char) -> String {
    assert!(!p.is_null(), "message pointers are never NULL");
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_owned()
}

fn last() -> String {
    text(unsafe { crf_last_error() })
}

fn controller_params() -> CrfControllerParams {
    let mut p = std::mem::MaybeUninit::uninit();
    assert_eq!(
        unsafe { crf_controller_default_params(p.as_mut_ptr()) },
        CRF_OK
    );
    unsafe { p.assume_init() }
}

fn plant_params() -> CrfPlantParams {
    let mut p = std::mem::MaybeUninit::uninit();
    assert_eq!(unsafe { crf_plant_default_params(p.as_mut_ptr()) }, CRF_OK);
    unsafe { p.assume_init() }
}

fn controller(p: &CrfControllerParams) -> Result<*mut CrfController, (CrfStatus, String)> {
    // A non-NULL sentinel shows that a failed create stores NULL.
    let mut c = std::ptr::dangling_mut::<CrfController>();
    match unsafe { crf_controller_create(p, &mut c) } {
        CRF_OK => Ok(c),
        s => {
            assert!(c.is_null(), "a failed create leaves *out NULL");
            Err((s, last()))
        }
    }
}

fn plant(p: &CrfPlantParams) -> Result<*mut CrfPlant, (CrfStatus, String)> {
    let mut h = std::ptr::dangling_mut::<CrfPlant>();
    match unsafe { crf_plant_create(p, &mut h) } {
        CRF_OK => Ok(h),
        s => {
            assert!(h.is_null());
            Err((s, last()))
        }
    }
}

fn c_error(c: *const CrfController) -> String {
    text(unsafe { crf_controller_last_error(c) })
}

/// Two doubles at an odd address inside an aligned buffer.
struct Misaligned {
    buf: [f64; 4],
}

impl Misaligned {
    fn ptr(&mut self) -> *mut f64 {
        self.buf.as_mut_ptr().cast::<u8>().wrapping_add(1).cast()
    }
}

#[test]
fn null_handles_are_rejected_and_explained() {
    let q = [0.0; 2];
    let mut u = [0.0; 2];
    let nc: *mut CrfController = null_mut();
    let np: *mut CrfPlant = null_mut();
    unsafe {
        assert_eq!(
            crf_controller_sample(nc, 0.0, q.as_ptr(), q.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(last(), "CrfController handle is NULL");
        assert_eq!(crf_controller_advance(nc, 1e-3), CRF_ERR_NULL_POINTER);
        assert_eq!(crf_controller_reset(nc), CRF_ERR_NULL_POINTER);
        assert_eq!(
            crf_controller_step(
                nc,
                0.0,
                q.as_ptr(),
                q.as_ptr(),
                1e-3,
                u.as_mut_ptr(),
                null_mut()
            ),
            CRF_ERR_NULL_POINTER
        );
        let mut counters = CrfCounters::default();
        assert_eq!(
            crf_controller_counters(nc, &mut counters),
            CRF_ERR_NULL_POINTER
        );
        let mut size = 0usize;
        assert_eq!(
            crf_controller_state_size(nc, &mut size),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(
            crf_plant_step(np, 0.0, 1e-3, u.as_ptr(), null_mut()),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(last(), "CrfPlant handle is NULL");
        let mut state = CrfPlantState::default();
        assert_eq!(crf_plant_state(np, &mut state), CRF_ERR_NULL_POINTER);
        assert_eq!(
            crf_plant_load_state(np, [0u8; 4].as_ptr(), 4),
            CRF_ERR_NULL_POINTER
        );
        // The per-handle getter of a NULL handle explains instead of returning NULL.
        assert_eq!(c_error(nc), "CrfController handle is NULL");
        assert_eq!(text(crf_plant_last_error(np)), "CrfPlant handle is NULL");
        crf_controller_free(nc);
        crf_plant_free(np);
    }
}

#[test]
fn null_and_misaligned_pointers_are_rejected_without_touching_outputs() {
    let c = controller(&controller_params()).unwrap();
    let q = [0.0; 2];
    let mut u = [7.0; 2];
    let mut odd = Misaligned { buf: [0.0; 4] };
    unsafe {
        let s = crf_controller_sample(c, 0.0, null(), q.as_ptr(), u.as_mut_ptr(), null_mut());
        assert_eq!(s, CRF_ERR_NULL_POINTER);
        assert_eq!(c_error(c), "q is NULL");
        let s = crf_controller_sample(c, 0.0, q.as_ptr(), odd.ptr(), u.as_mut_ptr(), null_mut());
        assert_eq!(s, CRF_ERR_MISALIGNED_POINTER);
        let m = c_error(c);
        assert!(
            m.starts_with("q_dot = 0x") && m.ends_with("is not aligned to 8 bytes"),
            "{m}"
        );
        let s = crf_controller_sample(c, 0.0, q.as_ptr(), q.as_ptr(), null_mut(), null_mut());
        assert_eq!(s, CRF_ERR_NULL_POINTER);
        assert_eq!(c_error(c), "u_f is NULL");
        let s = crf_controller_sample(c, 0.0, q.as_ptr(), q.as_ptr(), odd.ptr(), null_mut());
        assert_eq!(s, CRF_ERR_MISALIGNED_POINTER);
        let diag = odd.ptr().cast::<CrfDiagnostics>();
        let s = crf_controller_sample(c, 0.0, q.as_ptr(), q.as_ptr(), u.as_mut_ptr(), diag);
        assert_eq!(s, CRF_ERR_MISALIGNED_POINTER);
        assert!(c_error(c).starts_with("diag = "));
        assert_eq!(u, [7.0; 2], "outputs untouched on error");
        assert_eq!(odd.buf, [0.0; 4]);

        let mut size = 0usize;
        let odd_size = odd.ptr().cast::<usize>();
        assert_eq!(
            crf_controller_state_size(c, odd_size),
            CRF_ERR_MISALIGNED_POINTER
        );
        assert_eq!(crf_controller_counters(c, null_mut()), CRF_ERR_NULL_POINTER);
        assert_eq!(
            crf_controller_set_reference(c, null()),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(crf_controller_state_size(c, &mut size), CRF_OK);
        assert!(size > 100);

        // A misaligned handle is caught before it is read.
        let bad = c.cast::<u8>().wrapping_add(3).cast::<CrfController>();
        assert_eq!(crf_controller_reset(bad), CRF_ERR_MISALIGNED_POINTER);
        assert!(last().contains("CrfController handle = 0x"));

        assert_eq!(
            crf_controller_default_params(null_mut()),
            CRF_ERR_NULL_POINTER
        );
        let mut out = null_mut();
        assert_eq!(
            crf_controller_create(null(), &mut out),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(last(), "params is NULL");
        assert_eq!(
            crf_plant_create(&plant_params(), null_mut()),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(last(), "out is NULL");
        crf_controller_free(c);
    }
}

#[test]
fn nan_and_inf_inputs_are_rejected_and_a_failed_sample_is_not_committed() {
    let c = controller(&controller_params()).unwrap();
    let ok = [0.0; 2];
    let mut u = [0.0; 2];
    unsafe {
        assert_eq!(
            crf_controller_sample(c, 0.0, ok.as_ptr(), ok.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_OK
        );
        let inf = [0.0, f64::INFINITY];
        let s = crf_controller_sample(
            c,
            0.0,
            inf.as_ptr(),
            ok.as_ptr(),
            u.as_mut_ptr(),
            null_mut(),
        );
        assert_eq!(s, CRF_ERR_NON_FINITE);
        assert_eq!(c_error(c), "q[1] = inf: must be a finite number");
        assert_eq!(
            crf_controller_advance(c, 1e-3),
            CRF_ERR_NOT_SAMPLED,
            "the failed sample discarded the earlier one"
        );
        let s = crf_controller_sample(
            c,
            f64::NAN,
            ok.as_ptr(),
            ok.as_ptr(),
            u.as_mut_ptr(),
            null_mut(),
        );
        assert_eq!(s, CRF_ERR_NON_FINITE);
        assert_eq!(c_error(c), "t = NaN: must be a finite number");

        assert_eq!(
            crf_controller_sample(c, 0.0, ok.as_ptr(), ok.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_OK
        );
        assert_eq!(crf_controller_advance(c, f64::NAN), CRF_ERR_NON_FINITE);
        assert_eq!(crf_controller_advance(c, 0.0), CRF_ERR_INVALID_ARGUMENT);
        assert_eq!(c_error(c), "h = 0: must be > 0");
        assert_eq!(crf_controller_advance(c, -1e-3), CRF_ERR_INVALID_ARGUMENT);
        assert_eq!(
            crf_controller_advance(c, 1e-3),
            CRF_OK,
            "still pending after bad h"
        );
        let s = crf_controller_step(
            c,
            1e-3,
            ok.as_ptr(),
            ok.as_ptr(),
            f64::INFINITY,
            u.as_mut_ptr(),
            null_mut(),
        );
        assert_eq!(s, CRF_ERR_NON_FINITE);

        let r = CrfReference {
            q_ddot: [f64::NAN, 0.0],
            ..CrfReference::default()
        };
        assert_eq!(crf_controller_set_reference(c, &r), CRF_ERR_NON_FINITE);
        assert_eq!(
            c_error(c),
            "reference.q_ddot[0] = NaN: must be a finite number"
        );
        crf_controller_free(c);

        let p = plant(&plant_params()).unwrap();
        let nan = [f64::NAN, 0.0];
        assert_eq!(
            crf_plant_step(p, 0.0, 1e-3, nan.as_ptr(), null_mut()),
            CRF_ERR_NON_FINITE
        );
        assert_eq!(
            text(crf_plant_last_error(p)),
            "u_f[0] = NaN: must be a finite number"
        );
        assert_eq!(
            crf_plant_step(p, f64::NEG_INFINITY, 1e-3, ok.as_ptr(), null_mut()),
            CRF_ERR_NON_FINITE
        );
        assert_eq!(
            crf_plant_step(p, 0.0, 0.0, ok.as_ptr(), null_mut()),
            CRF_ERR_INVALID_ARGUMENT
        );
        // Refused up front, not ⌈1e300 / 1e-3⌉ integrator steps that never end.
        assert_eq!(
            crf_plant_step(p, 0.0, 1e300, ok.as_ptr(), null_mut()),
            CRF_ERR_INVALID_ARGUMENT
        );
        assert!(
            text(crf_plant_last_error(p))
                .starts_with("h = 1e300: a step of 1e300 s needs 1.000e303 internal steps"),
            "{}",
            text(crf_plant_last_error(p))
        );
        let mut s = CrfPlantState::default();
        assert_eq!(crf_plant_state(p, &mut s), CRF_OK);
        assert_eq!(
            s,
            CrfPlantState::default(),
            "rejected steps changed nothing"
        );
        let bad = CrfPlantState {
            q_dot: [0.0, f64::NAN],
            ..s
        };
        assert_eq!(crf_plant_set_state(p, &bad), CRF_ERR_NON_FINITE);
        assert_eq!(
            text(crf_plant_last_error(p)),
            "state.q_dot[1] = NaN: must be a finite number"
        );
        crf_plant_free(p);
    }
}

#[test]
fn invalid_parameters_name_the_field_and_the_value() {
    let mut p = controller_params();
    p.aftc.k2[0] = f64::NAN;
    assert_eq!(
        controller(&p).unwrap_err(),
        (
            CRF_ERR_INVALID_PARAMETER,
            "invalid parameter: controller.aftc.k2[0] = NaN: must be a finite number".into()
        )
    );
    let mut p = controller_params();
    p.algorithm = 7;
    let (s, m) = controller(&p).unwrap_err();
    assert_eq!(s, CRF_ERR_INVALID_PARAMETER);
    assert_eq!(
        m,
        "invalid parameter: controller.algorithm = 7: must be one of 1 (CRF_ALGORITHM_AFTC), \
         2 (CRF_ALGORITHM_PID), 3 (CRF_ALGORITHM_AFFTC)"
    );
    let mut p = controller_params();
    p.pid.saturate = 2;
    assert!(
        controller(&p)
            .unwrap_err()
            .1
            .ends_with("controller.pid.saturate = 2: must be 0 or 1")
    );
    let mut p = controller_params();
    p.bounds.k_b.offset[1] = 0.01;
    assert!(
        controller(&p)
            .unwrap_err()
            .1
            .contains("controller.bounds.k_b.offset[1] = 0.01")
    );

    let mut p = plant_params();
    p.mass_factor = -1.0;
    assert_eq!(
        plant(&p).unwrap_err(),
        (
            CRF_ERR_INVALID_PARAMETER,
            "invalid parameter: plant.mass_factor = -1: must be > 0".into()
        )
    );
    let mut p = plant_params();
    p.robot.disks = 0;
    assert!(plant(&p).unwrap_err().1.contains("plant.robot.disks = 0"));
    let mut p = plant_params();
    p.integrator = 0;
    assert_eq!(
        plant(&p).unwrap_err(),
        (
            CRF_ERR_INVALID_PARAMETER,
            "invalid parameter: plant.integrator = 0: must be one of 1 (CRF_INTEGRATOR_RK6), \
             2 (CRF_INTEGRATOR_RK4)"
                .into()
        )
    );
}

#[test]
fn handles_give_back_the_params_they_were_made_with() {
    let c = controller(&controller_params()).unwrap();
    let p = plant(&plant_params()).unwrap();
    unsafe {
        let mut cp = std::mem::MaybeUninit::uninit();
        assert_eq!(crf_controller_params(c, cp.as_mut_ptr()), CRF_OK);
        assert_eq!(cp.assume_init(), controller_params());
        let mut pp = std::mem::MaybeUninit::uninit();
        assert_eq!(crf_plant_params(p, pp.as_mut_ptr()), CRF_OK);
        assert_eq!(pp.assume_init(), plant_params());
        crf_controller_free(c);
        crf_plant_free(p);
    }
}

#[test]
fn a_handle_of_the_other_kind_is_rejected() {
    let p = plant(&plant_params()).unwrap();
    let c = controller(&controller_params()).unwrap();
    unsafe {
        assert_eq!(crf_controller_reset(p.cast()), CRF_ERR_INVALID_HANDLE);
        assert!(
            last().ends_with(
                "is not a live CrfController handle (freed, or a handle of another kind)"
            )
        );
        assert_eq!(crf_plant_reset(c.cast()), CRF_ERR_INVALID_HANDLE);
        // Freeing through the wrong function leaves the handle alone.
        crf_controller_free(p.cast());
        assert_eq!(crf_plant_reset(p), CRF_OK);
        crf_plant_free(p);
        crf_controller_free(c);
    }
}

#[test]
fn advance_needs_a_pending_sample() {
    let c = controller(&controller_params()).unwrap();
    let q = [0.0; 2];
    let mut u = [0.0; 2];
    unsafe {
        assert_eq!(crf_controller_advance(c, 1e-3), CRF_ERR_NOT_SAMPLED);
        assert!(c_error(c).starts_with("advance without a pending sample"));
        assert_eq!(
            crf_controller_sample(c, 0.0, q.as_ptr(), q.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_OK
        );
        assert_eq!(crf_controller_advance(c, 1e-3), CRF_OK);
        assert_eq!(
            crf_controller_advance(c, 1e-3),
            CRF_ERR_NOT_SAMPLED,
            "committed once"
        );
        assert_eq!(
            crf_controller_sample(c, 1e-3, q.as_ptr(), q.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_OK
        );
        assert_eq!(crf_controller_reset(c), CRF_OK);
        assert_eq!(
            crf_controller_advance(c, 1e-3),
            CRF_ERR_NOT_SAMPLED,
            "reset discards it"
        );
        let mut n = CrfCounters::default();
        assert_eq!(crf_controller_counters(c, &mut n), CRF_OK);
        assert_eq!(n.samples, 0);
        crf_controller_free(c);
    }
}

#[test]
fn divergence_is_reported_not_passed_on() {
    let mut pp = plant_params();
    pp.actuator_limit_enabled = 0;
    let p = plant(&pp).unwrap();
    let huge = [1e300, -1e300];
    unsafe {
        assert_eq!(
            crf_plant_step(p, 0.0, 1e-3, huge.as_ptr(), null_mut()),
            CRF_ERR_DIVERGED
        );
        assert!(text(crf_plant_last_error(p)).contains("is not finite after the step from t0 = 0"));
        assert_eq!(crf_plant_reset(p), CRF_OK);
        crf_plant_free(p);

        let c = controller(&controller_params()).unwrap();
        let far = [1e300, 1e300];
        let mut u = [5.0; 2];
        let s = crf_controller_sample(
            c,
            0.0,
            far.as_ptr(),
            far.as_ptr(),
            u.as_mut_ptr(),
            null_mut(),
        );
        assert_eq!(s, CRF_ERR_DIVERGED);
        assert_eq!(u, [5.0; 2]);
        assert_eq!(crf_controller_advance(c, 1e-3), CRF_ERR_NOT_SAMPLED);
        crf_controller_free(c);
    }
}

#[test]
fn messages_belong_to_their_handle_and_thread_and_survive_success() {
    let a = controller(&controller_params()).unwrap();
    let b = controller(&controller_params()).unwrap();
    let q = [0.0; 2];
    let mut u = [0.0; 2];
    unsafe {
        assert_eq!(c_error(a), "");
        assert_eq!(crf_controller_advance(a, 1e-3), CRF_ERR_NOT_SAMPLED);
        assert!(c_error(a).starts_with("advance without"));
        assert_eq!(c_error(b), "", "b is not affected by a's error");
        assert_eq!(
            crf_controller_sample(a, 0.0, q.as_ptr(), q.as_ptr(), u.as_mut_ptr(), null_mut()),
            CRF_OK
        );
        assert!(
            c_error(a).starts_with("advance without"),
            "success does not clear it"
        );
        assert!(last().starts_with("advance without"));
        let other = std::thread::spawn(last).join().unwrap();
        assert_eq!(other, "", "another thread has its own message");
        // A handle may move to another thread (used by one thread at a time).
        let b_addr = b as usize;
        let status = std::thread::spawn(move || {
            let b = b_addr as *mut CrfController;
            let q = [0.0; 2];
            let mut u = [0.0; 2];
            crf_controller_step(
                b,
                0.0,
                q.as_ptr(),
                q.as_ptr(),
                1e-3,
                u.as_mut_ptr(),
                null_mut(),
            )
        })
        .join()
        .unwrap();
        assert_eq!(status, CRF_OK);
        crf_controller_free(a);
        crf_controller_free(b);
    }
}

#[test]
fn status_names_and_versions() {
    for s in CrfStatus::ALL {
        assert_eq!(text(unsafe { crf_status_name(s as i32) }), s.c_name());
    }
    assert_eq!(text(unsafe { crf_status_name(-1) }), "CRF_ERR_NULL_POINTER");
    assert_eq!(text(unsafe { crf_status_name(42) }), "CRF_UNKNOWN_STATUS");
    assert_eq!(text(unsafe { crf_version() }), env!("CARGO_PKG_VERSION"));
    assert_eq!(unsafe { crf_api_version() }, CRF_API_VERSION);
}

/// Every (C name, name, value) `crf_enumeration_item` lists, until its first error.
fn enumeration_items(e: u32) -> Vec<(String, String, i32)> {
    let mut items = Vec::new();
    for i in 0.. {
        let (mut c_name, mut name, mut value) = (null(), null(), 0);
        match unsafe { crf_enumeration_item(e, i, &mut c_name, &mut name, &mut value) } {
            CRF_OK => items.push((text(c_name), text(name), value)),
            status => {
                assert_eq!(status, CRF_ERR_INVALID_ARGUMENT);
                assert!(last().contains(&format!("item = {i}")), "{}", last());
                break;
            }
        }
    }
    items
}

/// The enumerations the library lists are the header's enums with the numbers the functions
/// take and return: each listed status is what `crf_status_name` names, each listed algorithm
/// and integrator is accepted by create and the numbers between them are rejected.
#[test]
fn enumerations_list_the_numbers_the_functions_use() {
    let names: Vec<String> = (0..)
        .map(|e| unsafe { crf_enumeration_name(e) })
        .take_while(|p| !p.is_null())
        .map(text)
        .collect();
    let header =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/include/crf.h")).unwrap();
    let in_header: Vec<&str> = header
        .lines()
        .filter_map(|l| l.strip_prefix("enum "))
        .collect();
    assert_eq!(names, in_header);
    let index = |name: &str| names.iter().position(|n| n == name).unwrap() as u32;

    let statuses = enumeration_items(index("CrfStatus"));
    assert_eq!(statuses.len(), CrfStatus::ALL.len());
    for (c_name, name, value) in &statuses {
        assert_eq!(&text(unsafe { crf_status_name(*value) }), c_name);
        assert_eq!(c_name.strip_prefix("CRF_"), Some(name.as_str()));
    }

    let algorithms = enumeration_items(index("CrfAlgorithm"));
    let values: Vec<i32> = algorithms.iter().map(|a| a.2).collect();
    for v in values[0] - 1..=values[values.len() - 1] + 1 {
        let mut p = controller_params();
        p.algorithm = v;
        match controller(&p) {
            Ok(c) => unsafe { crf_controller_free(c) },
            Err((status, message)) => {
                assert!(!values.contains(&v), "{v}: {message}");
                assert_eq!(status, CRF_ERR_INVALID_PARAMETER);
                for (c_name, _, value) in &algorithms {
                    assert!(
                        message.contains(&format!("{value} ({c_name})")),
                        "{message}"
                    );
                }
            }
        }
    }
    // The name is the scenario files' spelling, in any case.
    for (_, name, value) in &algorithms {
        let a = crf::control::Algorithm::from_name(name);
        assert_eq!(a.map(|a| a as i32), Some(*value), "{name}");
    }
    let integrators = enumeration_items(index("CrfIntegrator"));
    for (_, _, v) in &integrators {
        let mut p = plant_params();
        p.integrator = *v;
        let mut plant = null_mut();
        assert_eq!(unsafe { crf_plant_create(&p, &mut plant) }, CRF_OK, "{v}");
        unsafe { crf_plant_free(plant) };
    }
    for (_, name, value) in &integrators {
        let i = Integrator::from_name(name);
        assert_eq!(i.map(|i| i as i32), Some(*value), "{name}");
    }
}

#[test]
fn enumeration_functions_reject_bad_arguments() {
    assert!(unsafe { crf_enumeration_name(u32::MAX) }.is_null());
    let count = (0..)
        .take_while(|e| !unsafe { crf_enumeration_name(*e) }.is_null())
        .count() as u32;
    let sentinel = 0x5a5a as *const std::ffi::c_char;
    let (mut c_name, mut name, mut value) = (sentinel, sentinel, 77);
    for e in [count, u32::MAX] {
        let status = unsafe { crf_enumeration_item(e, 0, &mut c_name, &mut name, &mut value) };
        assert_eq!(status, CRF_ERR_INVALID_ARGUMENT);
        assert!(last().contains(&format!("enumeration = {e}")), "{}", last());
    }
    let status = unsafe { crf_enumeration_item(0, u32::MAX, &mut c_name, &mut name, &mut value) };
    assert_eq!(status, CRF_ERR_INVALID_ARGUMENT);
    assert_eq!(
        (c_name, name, value),
        (sentinel, sentinel, 77),
        "written on error"
    );
    unsafe {
        assert_eq!(
            crf_enumeration_item(0, 0, null_mut(), &mut name, &mut value),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(
            crf_enumeration_item(0, 0, &mut c_name, null_mut(), &mut value),
            CRF_ERR_NULL_POINTER
        );
        assert_eq!(
            crf_enumeration_item(0, 0, &mut c_name, &mut name, null_mut()),
            CRF_ERR_NULL_POINTER
        );
        let mut words = [0i32; 2];
        let odd = words.as_mut_ptr().cast::<u8>().add(1).cast::<i32>();
        assert_eq!(
            crf_enumeration_item(0, 0, &mut c_name, &mut name, odd),
            CRF_ERR_MISALIGNED_POINTER
        );
    }
    assert_eq!(
        (c_name, name, value),
        (sentinel, sentinel, 77),
        "written on error"
    );
}
