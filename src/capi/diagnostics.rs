//! What a controller reports besides u_F: `CrfDiagnostics` (one sample, from
//! `crf::control::Signals`), `CrfCounters` (committed samples) and an external `CrfReference`.

use crate::control::reference::RefPoint;
use crate::control::{Counters, Signals};

/// Everything the controller computed at one sample. Entries a law does not have are 0
/// (PID, AFFTC: fat, delta_hat; PID, AFTC: s, fuzzy). Index 0 is theta, 1 is phi.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrfDiagnostics {
    /// Sample time t_k, s.
    pub t: f64,
    /// Desired position q_d, rad.
    pub q_d: [f64; 2],
    /// Desired velocity, rad/s.
    pub q_d_dot: [f64; 2],
    /// Tracking error e1 = q - q_d (8), rad.
    pub e1: [f64; 2],
    /// Lower bound k_b(t) < 0 (13), rad.
    pub k_b: [f64; 2],
    /// Upper bound k_c(t) > 0 (14), rad.
    pub k_c: [f64; 2],
    /// Normalised error mu (18), unclamped: mu >= 1 means the bound is violated.
    pub mu: [f64; 2],
    /// AFTC: virtual control eta1 (21), rad/s. PID, AFFTC: q_d_dot.
    pub eta1: [f64; 2],
    /// AFTC: e2 = q_dot - eta1 (9), rad/s. PID, AFFTC: the velocity error.
    pub e2: [f64; 2],
    /// AFTC: FAT output W_hat^T phi (25), N.
    pub fat: [f64; 2],
    /// AFTC: disturbance estimate delta_hat (33), N.
    pub delta_hat: [f64; 2],
    /// AFFTC: sliding variable s, rad/s.
    pub s: [f64; 2],
    /// AFFTC: fuzzy output, rad/s^2.
    pub fuzzy: [f64; 2],
    /// Commanded force u_F (the value also written to the `u_f` argument), within the output
    /// limit when it is on, N.
    pub u_f: [f64; 2],
    /// 1 if e1 lies strictly inside (k_b, k_c) on both joints, else 0.
    pub bound_ok: i32,
    /// The law's command before the output limit, N: how hard the law pushes.
    pub u_f_raw: [f64; 2],
}

impl From<&Signals> for CrfDiagnostics {
    fn from(s: &Signals) -> Self {
        let pair = |v: nalgebra::Vector2<f64>| [v[0], v[1]];
        Self {
            t: s.t,
            q_d: pair(s.q_d),
            q_d_dot: pair(s.q_d_dot),
            e1: pair(s.e1),
            k_b: pair(s.k_b),
            k_c: pair(s.k_c),
            mu: pair(s.mu),
            eta1: pair(s.eta1),
            e2: pair(s.e2),
            fat: pair(s.w_hat_phi),
            delta_hat: pair(s.delta_hat),
            s: pair(s.s),
            fuzzy: pair(s.fuzzy),
            u_f: pair(s.u_f),
            bound_ok: i32::from(s.bound_ok),
            u_f_raw: pair(s.u_f_raw),
        }
    }
}

/// Counts over committed samples (those followed by an advance) since create or reset.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CrfCounters {
    pub samples: u64,
    /// Samples with e1 on or outside the bounds.
    pub outside_bounds: u64,
    /// Samples where a barrier had to be clamped (|mu| or AFFTC's |z|/b at 0.999).
    pub barrier_clamps: u64,
    /// AFTC samples whose observer gain Psi'(e2) was <= 0.
    pub observer_unstable: u64,
    /// Samples whose command the output limit clamped on at least one joint.
    pub output_limited: u64,
}

impl From<&Counters> for CrfCounters {
    fn from(c: &Counters) -> Self {
        Self {
            samples: c.samples,
            outside_bounds: c.outside_bounds,
            barrier_clamps: c.barrier_clamps,
            observer_unstable: c.observer_unstable,
            output_limited: c.output_limited,
        }
    }
}

/// An external reference point, replacing the built-in trajectory.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrfReference {
    /// Desired position, rad.
    pub q: [f64; 2],
    /// Desired velocity, rad/s.
    pub q_dot: [f64; 2],
    /// Desired acceleration, rad/s^2.
    pub q_ddot: [f64; 2],
}

impl From<&CrfReference> for RefPoint {
    fn from(r: &CrfReference) -> Self {
        Self {
            q: r.q.into(),
            q_dot: r.q_dot.into(),
            q_ddot: r.q_ddot.into(),
        }
    }
}
