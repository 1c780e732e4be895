//! Gains of the three control laws: `CrfAftcParams`, `CrfPidParams`, `CrfAfftcParams`. Mirror
//! `crf::control::{AftcParams, PidParams, AfftcParams}`.

use super::convert::{choice, flag, from_flag};
use crate::control::afftc::BarrierForm;
use crate::control::aftc::PsiForm;
use crate::control::{AfftcParams, AftcParams, PidParams};
use crate::params::{ParamError, path};
use serde::{Deserialize, Serialize};

/// The paper's AFTC: virtual control (21), control law (28), FAT adaptation (26), observer (32).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfAftcParams {
    /// K1 of the virtual control, 1/s (> 0).
    pub k1: [f64; 2],
    /// K2 of the control law, N·s/rad (> 0).
    pub k2: [f64; 2],
    /// chi_s of Lambda1 (22), 1/s^2 (> 0).
    pub chi_s: f64,
    /// gamma_i, leakage of the adaptation law (>= 0).
    pub gamma: [f64; 2],
    /// Gamma_i, adaptation gain (>= 0).
    pub adaptation: [f64; 2],
    /// omega_f, base frequency of the Fourier basis, rad/s.
    pub omega_f: f64,
    /// A `CrfPsiForm` value.
    pub psi: i32,
    /// a of Psi, N·s^2/rad^2.
    pub psi_quadratic: f64,
    /// b of Psi, N·s/rad (> 0).
    pub psi_linear: f64,
    /// 1: the observer sees u_F clamped at `limit` (anti-windup, the default); 0: raw u_F.
    pub anti_windup: i32,
    /// Actuator range the anti-windup assumes, N (> 0; default 50).
    pub limit: [f64; 2],
}

/// PID baseline (docs/equations.md §11): u_F = -Kp e - Kd de/dt - Ki integral(e).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfPidParams {
    /// N/rad (>= 0).
    pub kp: [f64; 2],
    /// N/(rad·s) (>= 0).
    pub ki: [f64; 2],
    /// N·s/rad (>= 0).
    pub kd: [f64; 2],
    /// 1: clamp |u_F_i| to `limit`; 0: no clamp.
    pub saturate: i32,
    /// N (> 0).
    pub limit: [f64; 2],
    /// 1: conditional integration while saturated; 0: off.
    pub anti_windup: i32,
}

/// AFFTC baseline (docs/equations.md §12).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfAfftcParams {
    /// Sliding-surface gain k_c, 1/s (> 0).
    pub k_c: f64,
    /// lambda_b of s = lambda_b e + de/dt, 1/s (> 0).
    pub lambda_b: f64,
    /// Barrier gain c_a, rad/s^2 (>= 0).
    pub c_a: f64,
    /// Barrier widths b_i, rad/s (> 0).
    pub b: [f64; 2],
    /// Admissible |s(0)|, rad/s (> 0).
    pub varpi: [f64; 2],
    /// Fuzzy adaptation gain Gamma_f (>= 0).
    pub gamma_f: f64,
    /// sigma-modification sigma_f (>= 0).
    pub sigma_f: f64,
    /// A `CrfBarrierForm` value.
    pub barrier: i32,
}

impl From<&AftcParams> for CrfAftcParams {
    fn from(p: &AftcParams) -> Self {
        Self {
            k1: p.k1,
            k2: p.k2,
            chi_s: p.chi_s,
            gamma: p.gamma,
            adaptation: p.adaptation,
            omega_f: p.omega_f,
            psi: p.psi as i32,
            psi_quadratic: p.psi_quadratic,
            psi_linear: p.psi_linear,
            anti_windup: from_flag(p.anti_windup),
            limit: p.limit,
        }
    }
}

impl CrfAftcParams {
    pub(crate) fn to_core(self, prefix: &str) -> Result<AftcParams, ParamError> {
        Ok(AftcParams {
            k1: self.k1,
            k2: self.k2,
            chi_s: self.chi_s,
            gamma: self.gamma,
            adaptation: self.adaptation,
            omega_f: self.omega_f,
            psi: choice(
                &path(prefix, "aftc"),
                "psi",
                self.psi,
                PsiForm::from_value,
                &PsiForm::ENUMERATION,
            )?,
            psi_quadratic: self.psi_quadratic,
            psi_linear: self.psi_linear,
            anti_windup: flag(&path(prefix, "aftc"), "anti_windup", self.anti_windup)?,
            limit: self.limit,
        })
    }
}

impl From<&PidParams> for CrfPidParams {
    fn from(p: &PidParams) -> Self {
        Self {
            kp: p.kp,
            ki: p.ki,
            kd: p.kd,
            saturate: from_flag(p.saturate),
            limit: p.limit,
            anti_windup: from_flag(p.anti_windup),
        }
    }
}

impl CrfPidParams {
    pub(crate) fn to_core(self, prefix: &str) -> Result<PidParams, ParamError> {
        let prefix = path(prefix, "pid");
        Ok(PidParams {
            kp: self.kp,
            ki: self.ki,
            kd: self.kd,
            saturate: flag(&prefix, "saturate", self.saturate)?,
            limit: self.limit,
            anti_windup: flag(&prefix, "anti_windup", self.anti_windup)?,
        })
    }
}

impl From<&AfftcParams> for CrfAfftcParams {
    fn from(p: &AfftcParams) -> Self {
        Self {
            k_c: p.k_c,
            lambda_b: p.lambda_b,
            c_a: p.c_a,
            b: p.b,
            varpi: p.varpi,
            gamma_f: p.gamma_f,
            sigma_f: p.sigma_f,
            barrier: p.barrier as i32,
        }
    }
}

impl CrfAfftcParams {
    pub(crate) fn to_core(self, prefix: &str) -> Result<AfftcParams, ParamError> {
        Ok(AfftcParams {
            k_c: self.k_c,
            lambda_b: self.lambda_b,
            c_a: self.c_a,
            b: self.b,
            varpi: self.varpi,
            gamma_f: self.gamma_f,
            sigma_f: self.sigma_f,
            barrier: choice(
                &path(prefix, "afftc"),
                "barrier",
                self.barrier,
                BarrierForm::from_value,
                &BarrierForm::ENUMERATION,
            )?,
        })
    }
}
