//! The plant handle: the "true" continuum robot, stepped over a communication interval with the
//! force held (the scheme of `CrfPlantParams::integrator` in sub-steps of at most
//! `internal_step`, landing exactly on the step end and the fault onset).

use std::ffi::c_char;

use nalgebra::Vector2;

use super::controller_params::invalid;
use super::ffi::{self, Result, fail};
use super::handle::{self, Access, Kind};
use super::plant_io::{CrfPlantOutputs, CrfPlantState};
use super::plant_params::CrfPlantParams;
use super::status::CrfStatus;
use crate::robot::Plant;

/// Opaque plant handle (a simulated robot with its state).
pub struct CrfPlant {
    _private: [u8; 0],
}

impl Kind for Plant {
    type Opaque = CrfPlant;
    const MAGIC: u64 = u64::from_le_bytes(*b"crfplant");
    const NAME: &'static str = "CrfPlant";
}

/// # Safety
/// Pointers as documented at `crf_plant_step`.
unsafe fn step(
    p: &mut Plant,
    t0: f64,
    h: f64,
    u_f: *const f64,
    state: *mut CrfPlantState,
) -> Result<()> {
    ffi::check_optional(state, "state")?;
    ffi::finite(t0, "t0")?;
    ffi::step_length(h, "h")?;
    p.check_step(h).map_err(|e| {
        fail(
            CrfStatus::CRF_ERR_INVALID_ARGUMENT,
            format_args!("h = {h:e}: {e}"),
        )
    })?;
    let u = unsafe { ffi::read_pair(u_f, "u_f")? };
    p.step(t0, h, Vector2::from(u));
    let (q, q_dot) = (p.q(), p.q_dot());
    if !q.iter().chain(q_dot.iter()).all(|x| x.is_finite()) {
        return Err(fail(
            CrfStatus::CRF_ERR_DIVERGED,
            format_args!(
                "plant state q = [{}, {}], q_dot = [{}, {}] is not finite after the step from t0 = {t0}; reset the plant or restore a saved state",
                q[0], q[1], q_dot[0], q_dot[1]
            ),
        ));
    }
    unsafe { ffi::write(state, (&*p).into()) };
    Ok(())
}

/// Creates a plant from `*params` and stores its handle in `*out` (NULL on failure). It starts at
/// t = 0 in the initial state `q0`, `q_dot0`.
///
/// Fails with `CRF_ERR_INVALID_PARAMETER` naming the field and value (for example
/// `plant.mass_factor = -1: must be > 0`), readable with `crf_last_error()`.
///
/// # Safety
/// `params` must point to a readable `CrfPlantParams`, `out` to a writable `CrfPlant *`; both
/// aligned. Thread-safe: the new handle shares nothing with others. Allocates; free the handle
/// with `crf_plant_free`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_create(
    params: *const CrfPlantParams,
    out: *mut *mut CrfPlant,
) -> CrfStatus {
    ffi::entry(|| {
        ffi::check_ptr(out, "out")?;
        unsafe { out.write(std::ptr::null_mut()) };
        let p = unsafe { ffi::read(params, "params")? };
        let core = p.to_core().map_err(|e| invalid(&e))?;
        let plant = Plant::new(core).map_err(|e| invalid(&e))?;
        unsafe { out.write(handle::into_raw(plant)?) };
        Ok(())
    })
}

/// Frees a plant. NULL is a no-op; an invalid handle is left alone (see `crf_last_error`).
///
/// # Safety
/// `p` must be NULL or a live handle from `crf_plant_create`, not in use by another thread; it
/// must not be used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_free(p: *mut CrfPlant) {
    unsafe { handle::free::<Plant>(p) }
}

/// Back to t = 0 and the initial state, with zero held force. Also clears a poisoned handle.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_reset(p: *mut CrfPlant) -> CrfStatus {
    unsafe {
        handle::call_mut::<Plant>(p, Access::Revive, |p| {
            p.reset();
            Ok(())
        })
    }
}

/// Advances the plant from `t0` over `h` seconds with the force `u_f` (N, two doubles) held,
/// landing exactly on `t0 + h`; if `state` is not NULL, the new state is written to it.
/// The plant takes `t0` as its current time (pass the time of the controller sample).
///
/// Errors: `CRF_ERR_NON_FINITE` for NaN/Inf `t0`, `h` or `u_f`, `CRF_ERR_INVALID_ARGUMENT` for
/// `h <= 0` or a step of more than 10^6 internal steps (`h / internal_step`; nothing is changed);
/// `CRF_ERR_DIVERGED` if the state became non-finite (the state is then stored as it is).
/// Allocation-free, lock-free; the run time grows with `h / internal_step`.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time. `u_f` must point to
/// two readable doubles (8-byte aligned); `state` must be NULL or point to a writable, aligned
/// `CrfPlantState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_step(
    p: *mut CrfPlant,
    t0: f64,
    h: f64,
    u_f: *const f64,
    state: *mut CrfPlantState,
) -> CrfStatus {
    unsafe { handle::call_mut::<Plant>(p, Access::Normal, |p| step(p, t0, h, u_f, state)) }
}

/// Copies the plant's current state (time, q, q_dot, held force) to `*out`. Allocation-free.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `out` must point to a
/// writable, aligned `CrfPlantState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_state(p: *const CrfPlant, out: *mut CrfPlantState) -> CrfStatus {
    unsafe {
        handle::call_ref::<Plant>(p, |p| {
            ffi::check_ptr(out, "out")?;
            ffi::write(out, p.into());
            Ok(())
        })
    }
}

/// Overwrites the plant's state (time, q, q_dot and the held force) with finite values.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `state` must point to
/// a readable, aligned `CrfPlantState`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_set_state(
    p: *mut CrfPlant,
    state: *const CrfPlantState,
) -> CrfStatus {
    unsafe {
        handle::call_mut::<Plant>(p, Access::Normal, |p| {
            let s = ffi::read(state, "state")?;
            ffi::finite(s.t, "state.t")?;
            ffi::finite_all(&s.q, "state.q")?;
            ffi::finite_all(&s.q_dot, "state.q_dot")?;
            ffi::finite_all(&s.u_f, "state.u_f")?;
            p.set_state(s.t, s.q.into(), s.q_dot.into(), s.u_f.into());
            Ok(())
        })
    }
}

/// Copies the plant's diagnostics at its current time and state (applied force, disturbance,
/// lumped uncertainty, friction, acceleration, fault gain and bias) to `*out`. Allocation-free.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `out` must point to a
/// writable, aligned `CrfPlantOutputs`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_outputs(
    p: *const CrfPlant,
    out: *mut CrfPlantOutputs,
) -> CrfStatus {
    unsafe {
        handle::call_ref::<Plant>(p, |p| {
            ffi::check_ptr(out, "out")?;
            ffi::write(out, CrfPlantOutputs::of(p));
            Ok(())
        })
    }
}

/// Copies the parameters the plant was created with to `*out`.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `out` must point to a
/// writable, aligned `CrfPlantParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_params(
    p: *const CrfPlant,
    out: *mut CrfPlantParams,
) -> CrfStatus {
    unsafe {
        handle::call_ref::<Plant>(p, |p| {
            ffi::check_ptr(out, "out")?;
            ffi::write(out, p.params().into());
            Ok(())
        })
    }
}

/// Message of the most recent failed call on this plant (`""` if none). For a NULL or invalid
/// handle, the thread's message saying so. Never NULL.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time. The string is owned
/// by the handle: valid until the next call on it or its free; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_last_error(p: *const CrfPlant) -> *const c_char {
    unsafe { handle::last_error::<Plant>(p) }
}
