//! The controller handle: create / free / reset, sample and advance (or both in one step), an
//! optional external reference, counters.
//!
//! Order in a sampled loop with period T, at t_k = k T (the order of `crf::sim::run`):
//! 1. `crf_controller_sample(c, t_k, q_k, q_dot_k, u, &diag)` computes u_F, held over the step;
//! 2. apply u (or `crf_plant_step(p, t_k, T, u, NULL)` in simulation);
//! 3. `crf_controller_advance(c, T)` commits the sample: integrates the adaptive states over T.
//!
//! Advance only uses what the sample stored, so `crf_controller_step` (sample then advance in one
//! call) gives identical numbers and suits a real-time loop: read sensors, step, write actuators.
//! A sample may be repeated before the advance (the last successful one is committed).

use core::ffi::c_char;

use super::controller_params::{CrfControllerParams, invalid};
use super::diagnostics::{CrfCounters, CrfDiagnostics, CrfReference};
use super::ffi::{self, Result, fail};
use super::handle::{self, Access, Kind};
use super::status::CrfStatus;
use crate::control::ControlUnit;
use crate::control::reference::Reference;

/// Opaque controller handle (one control law with its adaptive state).
pub struct CrfController {
    _private: [u8; 0],
}

/// What a controller handle wraps.
#[derive(Clone)]
pub(crate) struct Controller {
    pub(crate) unit: ControlUnit,
    /// A successful sample not yet committed by an advance.
    pub(crate) pending: bool,
}

impl Kind for Controller {
    type Opaque = CrfController;
    const MAGIC: u64 = u64::from_le_bytes(*b"crf-ctrl");
    const NAME: &'static str = "CrfController";
    #[cfg(not(feature = "std"))]
    fn pool() -> &'static handle::Pool<Self> {
        static POOL: handle::Pool<Controller> = handle::empty_pool();
        &POOL
    }
}

impl Controller {
    /// # Safety
    /// Pointers as documented at `crf_controller_sample`.
    unsafe fn sample(
        &mut self,
        t: f64,
        q: *const f64,
        q_dot: *const f64,
        u_f: *mut f64,
        diag: *mut CrfDiagnostics,
    ) -> Result<()> {
        // A failed sample must not let an older one be committed.
        self.pending = false;
        ffi::check_ptr(u_f, "u_f")?;
        ffi::check_optional(diag, "diag")?;
        ffi::finite(t, "t")?;
        let q = unsafe { ffi::read_pair(q, "q")? };
        let q_dot = unsafe { ffi::read_pair(q_dot, "q_dot")? };
        let u = self.unit.sample(t, &q.into(), &q_dot.into());
        // The raw command too: the output limit would turn an infinite one into the limit.
        let raw = self.unit.signals().u_f_raw;
        if !u.iter().chain(raw.iter()).all(|x| x.is_finite()) {
            return Err(fail(
                CrfStatus::CRF_ERR_DIVERGED,
                format_args!(
                    "u_F = [{}, {}] at t = {t} is not finite: the controller state diverged; reset it or restore a saved state",
                    raw[0], raw[1]
                ),
            ));
        }
        unsafe {
            u_f.cast::<[f64; 2]>().write([u[0], u[1]]);
            ffi::write(diag, self.unit.signals().into());
        }
        self.pending = true;
        Ok(())
    }

    fn advance(&mut self, h: f64) -> Result<()> {
        ffi::step_length(h, "h")?;
        let not_sampled = || {
            fail(
                CrfStatus::CRF_ERR_NOT_SAMPLED,
                format_args!(
                    "advance without a pending sample: call crf_controller_sample first (a failed sample, a reset or a state restore discards the pending one)"
                ),
            )
        };
        if !self.pending {
            return Err(not_sampled());
        }
        self.unit.advance(h).map_err(|_| not_sampled())?;
        self.pending = false;
        Ok(())
    }
}

/// Creates a controller from `*params` and stores its handle in `*out` (NULL on failure).
///
/// Fails with `CRF_ERR_INVALID_PARAMETER` naming the field and value (for example
/// `controller.aftc.k2[0] = NaN: must be a finite number`), readable with `crf_last_error()`.
///
/// # Safety
/// `params` must point to a readable `CrfControllerParams`, `out` to a writable
/// `CrfController *`; both aligned. Thread-safe: the new handle shares nothing with others.
/// Allocates; free the handle with `crf_controller_free`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_create(
    params: *const CrfControllerParams,
    out: *mut *mut CrfController,
) -> CrfStatus {
    ffi::entry(|| {
        ffi::check_ptr(out, "out")?;
        unsafe { out.write(core::ptr::null_mut()) };
        let p = unsafe { ffi::read(params, "params")? };
        let core = p.to_core().map_err(|e| invalid(&e))?;
        let unit = ControlUnit::new(&core).map_err(|e| invalid(&e))?;
        let handle = handle::into_raw(Controller {
            unit,
            pending: false,
        })?;
        unsafe { out.write(handle) };
        Ok(())
    })
}

/// Frees a controller. NULL is a no-op; an invalid handle is left alone (see `crf_last_error`).
///
/// # Safety
/// `c` must be NULL or a live handle from `crf_controller_create`, not in use by another thread;
/// it must not be used after this call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_free(c: *mut CrfController) {
    unsafe { handle::free::<Controller>(c) }
}

/// Back to the state right after create: adaptive states zero, built-in reference, counters
/// zero, no pending sample. Also clears a poisoned handle.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_reset(c: *mut CrfController) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Revive, |c| {
            c.unit.reset();
            c.pending = false;
            Ok(())
        })
    }
}

/// Computes the control force at sample time `t` (s) from the measured `q` = [theta, phi] (rad)
/// and `q_dot` (rad/s), writes it to `u_f` (N, two doubles) and, if `diag` is not NULL, fills
/// `*diag`. The adaptive state is not changed: commit the sample with `crf_controller_advance`.
///
/// Errors: `CRF_ERR_NON_FINITE` for a NaN/Inf `t`, `q` or `q_dot`; `CRF_ERR_DIVERGED` if the
/// force is not finite. On any error nothing is written and a pending sample is discarded.
/// Allocation-free, lock-free.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time. `q` and `q_dot`
/// must point to two readable doubles, `u_f` to two writable doubles (8-byte aligned); `diag`
/// must be NULL or point to a writable `CrfDiagnostics`. `u_f` may alias `q` or `q_dot`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_sample(
    c: *mut CrfController,
    t: f64,
    q: *const f64,
    q_dot: *const f64,
    u_f: *mut f64,
    diag: *mut CrfDiagnostics,
) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Normal, |c| c.sample(t, q, q_dot, u_f, diag))
    }
}

/// Commits the pending sample: integrates the adaptive and observer states over `h` seconds
/// (forward Euler, docs/equations.md §13), normally the sample period T, and counts the sample.
///
/// Errors: `CRF_ERR_NOT_SAMPLED` without a pending sample, `CRF_ERR_NON_FINITE` or
/// `CRF_ERR_INVALID_ARGUMENT` for a NaN/Inf or non-positive `h`. Allocation-free.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_advance(c: *mut CrfController, h: f64) -> CrfStatus {
    unsafe { handle::call_mut::<Controller>(c, Access::Normal, |c| c.advance(h)) }
}

/// `crf_controller_sample` then `crf_controller_advance(c, h)` in one call: the force for this
/// sample, with the adaptive states committed. Same numbers as the two calls; `h` is checked
/// before anything is computed. Allocation-free.
///
/// # Safety
/// As for `crf_controller_sample`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_step(
    c: *mut CrfController,
    t: f64,
    q: *const f64,
    q_dot: *const f64,
    h: f64,
    u_f: *mut f64,
    diag: *mut CrfDiagnostics,
) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Normal, |c| {
            c.pending = false;
            ffi::step_length(h, "h")?;
            c.sample(t, q, q_dot, u_f, diag)?;
            c.advance(h)
        })
    }
}

/// Replaces the built-in trajectory by an external reference point, used by every following
/// sample until it is set again, cleared, or the controller is reset. Allocation-free.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `reference` must
/// point to a readable, aligned `CrfReference` with finite entries.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_set_reference(
    c: *mut CrfController,
    reference: *const CrfReference,
) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Normal, |c| {
            let r = ffi::read(reference, "reference")?;
            ffi::finite_all(&r.q, "reference.q")?;
            ffi::finite_all(&r.q_dot, "reference.q_dot")?;
            ffi::finite_all(&r.q_ddot, "reference.q_ddot")?;
            c.unit.set_reference(Reference::External((&r).into()));
            Ok(())
        })
    }
}

/// Goes back to the built-in reference trajectory of the parameters.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_clear_reference(c: *mut CrfController) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Normal, |c| {
            let trajectory = c.unit.params().reference;
            c.unit.set_reference(Reference::Trajectory(trajectory));
            Ok(())
        })
    }
}

/// Copies the counters of committed samples to `*out`. Allocation-free.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `out` must point
/// to a writable, aligned `CrfCounters`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_counters(
    c: *const CrfController,
    out: *mut CrfCounters,
) -> CrfStatus {
    unsafe {
        handle::call_ref::<Controller>(c, |c| {
            ffi::check_ptr(out, "out")?;
            ffi::write(out, c.unit.counters().into());
            Ok(())
        })
    }
}

/// Copies the parameters the controller was created with to `*out`.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `out` must point
/// to a writable, aligned `CrfControllerParams`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_params(
    c: *const CrfController,
    out: *mut CrfControllerParams,
) -> CrfStatus {
    unsafe {
        handle::call_ref::<Controller>(c, |c| {
            ffi::check_ptr(out, "out")?;
            ffi::write(out, c.unit.params().into());
            Ok(())
        })
    }
}

/// Message of the most recent failed call on this controller (`""` if none). For a NULL or
/// invalid handle, the thread's message saying so. Never NULL.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time. The string is
/// owned by the handle: valid until the next call on it or its free; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_last_error(c: *const CrfController) -> *const c_char {
    unsafe { handle::last_error::<Controller>(c) }
}
