//! `CrfControllerParams`: algorithm, reference trajectory, bounds, nominal model and the gains of
//! every law. Mirrors `crf::control::ControllerParams`.

use super::convert::choice;
use super::convert::{flag, from_flag};
use super::ffi::{self, Error};
use super::law_params::{CrfAfftcParams, CrfAftcParams, CrfPidParams};
use super::robot_params::CrfRobotParams;
use super::status::CrfStatus;
use crate::control::funnel::{Bound, FunnelParams};
use crate::control::reference::{ReferenceParams, Sinusoid};
use crate::control::{Algorithm, ControllerParams, OutputLimit};
use crate::params::{ParamError, path};
use serde::{Deserialize, Serialize};

/// q_d(t) = offset + cos_amplitude cos(omega t) + sin_amplitude sin(omega t).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfSinusoid {
    /// rad
    pub offset: f64,
    /// rad
    pub cos_amplitude: f64,
    /// rad
    pub sin_amplitude: f64,
    /// rad/s
    pub omega: f64,
}

/// The built-in reference trajectory (default: theta_d = 1 - cos(pi t/35),
/// phi_d = (2 pi/3) sin(pi t/40)).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfReferenceParams {
    pub theta: CrfSinusoid,
    pub phi: CrfSinusoid,
}

/// k(t) = amplitude e^(-rate t) + offset, per joint.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfBound {
    /// rad
    pub amplitude: [f64; 2],
    /// k at t -> infinity, rad
    pub offset: [f64; 2],
    /// 1/s (>= 0)
    pub rate: f64,
}

/// The prescribed-performance funnel k_b(t) < e1 < k_c(t): k_b < 0 < k_c for all t >= 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfFunnelParams {
    /// Lower bound (negative).
    pub k_b: CrfBound,
    /// Upper bound (positive).
    pub k_c: CrfBound,
}

/// Range of the u_F the controller outputs, per joint, for every algorithm (default: on,
/// [-50, 50] N). `crf_controller_step` writes the law's command clamped to [min, max];
/// `CrfDiagnostics::u_f_raw` keeps the unclamped command and `CrfCounters::output_limited`
/// counts the clamped samples.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfOutputLimit {
    /// 1: clamp u_F to [min, max] (the default); 0: output the law's command as computed.
    pub enabled: i32,
    /// Most negative force, N (<= 0; -INFINITY: no lower limit).
    pub min: [f64; 2],
    /// Most positive force, N (>= 0 and > min; INFINITY: no upper limit).
    pub max: [f64; 2],
}

/// Every controller parameter. Fill with `crf_controller_default_params` (the paper scenario),
/// then change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfControllerParams {
    /// A `CrfAlgorithm` value.
    pub algorithm: i32,
    /// Built-in reference, used until `crf_controller_set_reference` is called.
    pub reference: CrfReferenceParams,
    /// Performance bounds.
    pub bounds: CrfFunnelParams,
    /// Nominal model M0, C0, G0 of AFTC (and M0 of AFFTC).
    pub nominal: CrfRobotParams,
    pub aftc: CrfAftcParams,
    pub pid: CrfPidParams,
    pub afftc: CrfAfftcParams,
    /// Range of the output u_F, whatever the algorithm.
    pub output_limit: CrfOutputLimit,
}

fn sinusoid(s: &Sinusoid) -> CrfSinusoid {
    CrfSinusoid {
        offset: s.offset,
        cos_amplitude: s.cos_amplitude,
        sin_amplitude: s.sin_amplitude,
        omega: s.omega,
    }
}

fn core_sinusoid(s: &CrfSinusoid) -> Sinusoid {
    Sinusoid {
        offset: s.offset,
        cos_amplitude: s.cos_amplitude,
        sin_amplitude: s.sin_amplitude,
        omega: s.omega,
    }
}

fn bound(b: &Bound) -> CrfBound {
    CrfBound {
        amplitude: b.amplitude,
        offset: b.offset,
        rate: b.rate,
    }
}

fn core_bound(b: &CrfBound) -> Bound {
    Bound {
        amplitude: b.amplitude,
        offset: b.offset,
        rate: b.rate,
    }
}

impl From<&ControllerParams> for CrfControllerParams {
    fn from(p: &ControllerParams) -> Self {
        Self {
            algorithm: p.algorithm as i32,
            reference: CrfReferenceParams {
                theta: sinusoid(&p.reference.theta),
                phi: sinusoid(&p.reference.phi),
            },
            bounds: CrfFunnelParams {
                k_b: bound(&p.bounds.k_b),
                k_c: bound(&p.bounds.k_c),
            },
            nominal: (&p.nominal).into(),
            aftc: (&p.aftc).into(),
            pid: (&p.pid).into(),
            afftc: (&p.afftc).into(),
            output_limit: CrfOutputLimit {
                enabled: from_flag(p.output_limit.enabled),
                min: p.output_limit.min,
                max: p.output_limit.max,
            },
        }
    }
}

impl CrfControllerParams {
    /// The core parameters; the enumerations are checked here, everything else by
    /// `ControlUnit::new`. Errors are named as in scenario files (`controller.pid.saturate`).
    pub fn to_core(self) -> Result<ControllerParams, ParamError> {
        let prefix = "controller";
        Ok(ControllerParams {
            algorithm: choice(
                prefix,
                "algorithm",
                self.algorithm,
                Algorithm::from_value,
                &Algorithm::ENUMERATION,
            )?,
            reference: ReferenceParams {
                theta: core_sinusoid(&self.reference.theta),
                phi: core_sinusoid(&self.reference.phi),
            },
            bounds: FunnelParams {
                k_b: core_bound(&self.bounds.k_b),
                k_c: core_bound(&self.bounds.k_c),
            },
            nominal: (&self.nominal).into(),
            aftc: self.aftc.to_core(prefix)?,
            pid: self.pid.to_core(prefix)?,
            afftc: self.afftc.to_core(prefix)?,
            output_limit: OutputLimit {
                enabled: flag(
                    &path(prefix, "output_limit"),
                    "enabled",
                    self.output_limit.enabled,
                )?,
                min: self.output_limit.min,
                max: self.output_limit.max,
            },
        })
    }
}

/// A rejected parameter struct, named field and value in the message.
pub(crate) fn invalid(e: &ParamError) -> Error {
    ffi::fail(
        CrfStatus::CRF_ERR_INVALID_PARAMETER,
        format_args!("invalid parameter: {e}"),
    )
}

/// Fills `*out` with the paper scenario's controller parameters (AFTC).
///
/// # Safety
/// `out` must be NULL (rejected with `CRF_ERR_NULL_POINTER`) or point to writable, aligned
/// memory for one `CrfControllerParams`. Thread-safe: touches no shared state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_default_params(out: *mut CrfControllerParams) -> CrfStatus {
    ffi::entry(|| {
        ffi::check_ptr(out, "out")?;
        unsafe { ffi::write(out, (&ControllerParams::default()).into()) };
        Ok(())
    })
}
