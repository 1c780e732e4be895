//! `CrfPlantParams`: robot model, mass factor, friction, disturbance, actuator faults and limit,
//! initial state, integrator and internal step. Mirrors `crf::robot::PlantParams`.

use super::convert::{choice, flag, from_flag};
use super::ffi;
use super::robot_params::CrfRobotParams;
use super::status::CrfStatus;
use crate::params::{ParamError, path};
use crate::robot::PlantParams;
use crate::robot::disturbance::{DisturbanceParams, HARMONICS, Harmonic};
use crate::robot::faults::FaultParams;
use crate::robot::friction::FrictionParams;
use crate::robot::integrator::Integrator;
use serde::{Deserialize, Serialize};

/// Friction F_b = [c1 dtheta + a1 sin(w1 theta), c2 dphi + a2 cos(w2 dtheta)], N.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfFrictionParams {
    /// 1: friction on; 0: off.
    pub enabled: i32,
    /// Viscous coefficients c1 (theta), c2 (phi), N·s/rad.
    pub viscous: [f64; 2],
    /// a1, N.
    pub theta_sin_amplitude: f64,
    /// w1, 1/rad.
    pub theta_sin_frequency: f64,
    /// a2, N.
    pub phi_cos_amplitude: f64,
    /// w2, s/rad.
    pub phi_cos_frequency: f64,
}

/// One term `sin` sin(omega t) + `cos` cos(omega t) of the disturbance.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfHarmonic {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// Sine amplitude, N.
    pub sin: f64,
    /// Cosine amplitude, N.
    pub cos: f64,
}

/// External disturbance d(t), a sum of harmonics per joint (default
/// d = [2 sin t - cos t, sin 2t + 5 sin t], N).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfDisturbanceParams {
    /// 1: disturbance on; 0: off.
    pub enabled: i32,
    /// Terms of d1 (theta).
    pub theta: [CrfHarmonic; 2],
    /// Terms of d2 (phi).
    pub phi: [CrfHarmonic; 2],
}

/// Actuator faults u = rho(t) u_F + bias from `onset` on (default from 10 s).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfFaultParams {
    /// 1: faults on; 0: healthy actuators throughout.
    pub enabled: i32,
    /// Onset time, s.
    pub onset: f64,
    /// rho_i(t) = mean + sin_amplitude sin(omega t) + cos_amplitude cos(omega t); never < 0.
    pub rho_mean: [f64; 2],
    pub rho_sin_amplitude: [f64; 2],
    pub rho_cos_amplitude: [f64; 2],
    /// omega of the gain fault, rad/s.
    pub rho_omega: f64,
    /// Bias force after the onset, N.
    pub bias: [f64; 2],
    /// 1: the gain and bias fault ends at `end` (healthy again); 0: it lasts (the default).
    pub recovers: i32,
    /// End of the gain and bias fault when `recovers`, s (> onset).
    pub end: f64,
    /// 1: actuator `stuck_joint` delivers nothing of its command (rho = 0) over
    /// [stuck_start, stuck_start + stuck_duration); 0: never (the default).
    pub stuck: i32,
    /// The stuck actuator: 1 (theta) or 2 (phi).
    pub stuck_joint: u32,
    /// Start of the stuck window, s.
    pub stuck_start: f64,
    /// Length of the stuck window, s (> 0).
    pub stuck_duration: f64,
}

/// Every plant parameter. Fill with `crf_plant_default_params` (the paper scenario's "true"
/// plant), then change what you need.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrfPlantParams {
    /// Robot model before the mass factor.
    pub robot: CrfRobotParams,
    /// True masses and inertias = model x this factor (> 0; default 1.2).
    pub mass_factor: f64,
    pub friction: CrfFrictionParams,
    pub disturbance: CrfDisturbanceParams,
    pub faults: CrfFaultParams,
    /// 1: saturate the commanded force at |u_F_i| <= actuator_limit[i]; 0: no limit.
    pub actuator_limit_enabled: i32,
    /// Actuator force range, N (> 0).
    pub actuator_limit: [f64; 2],
    /// Initial [theta, phi], rad.
    pub q0: [f64; 2],
    /// Initial [dtheta/dt, dphi/dt], rad/s.
    pub q_dot0: [f64; 2],
    /// Largest integrator step inside one `crf_plant_step`, s (> 0).
    pub internal_step: f64,
    /// A `CrfIntegrator` value.
    pub integrator: i32,
}

fn harmonics(h: &[Harmonic; HARMONICS]) -> [CrfHarmonic; 2] {
    h.map(|x| CrfHarmonic {
        omega: x.omega,
        sin: x.sin,
        cos: x.cos,
    })
}

fn core_harmonics(h: &[CrfHarmonic; 2]) -> [Harmonic; HARMONICS] {
    h.map(|x| Harmonic::new(x.omega, x.sin, x.cos))
}

impl From<&PlantParams> for CrfPlantParams {
    fn from(p: &PlantParams) -> Self {
        let (f, d, x) = (&p.friction, &p.disturbance, &p.faults);
        Self {
            robot: (&p.robot).into(),
            mass_factor: p.mass_factor,
            friction: CrfFrictionParams {
                enabled: from_flag(f.enabled),
                viscous: f.viscous,
                theta_sin_amplitude: f.theta_sin_amplitude,
                theta_sin_frequency: f.theta_sin_frequency,
                phi_cos_amplitude: f.phi_cos_amplitude,
                phi_cos_frequency: f.phi_cos_frequency,
            },
            disturbance: CrfDisturbanceParams {
                enabled: from_flag(d.enabled),
                theta: harmonics(&d.theta),
                phi: harmonics(&d.phi),
            },
            faults: CrfFaultParams {
                enabled: from_flag(x.enabled),
                onset: x.onset,
                rho_mean: x.rho_mean,
                rho_sin_amplitude: x.rho_sin_amplitude,
                rho_cos_amplitude: x.rho_cos_amplitude,
                rho_omega: x.rho_omega,
                bias: x.bias,
                recovers: from_flag(x.recovers),
                end: x.end,
                stuck: from_flag(x.stuck),
                stuck_joint: x.stuck_joint,
                stuck_start: x.stuck_start,
                stuck_duration: x.stuck_duration,
            },
            actuator_limit_enabled: from_flag(p.actuator_limit_enabled),
            actuator_limit: p.actuator_limit,
            q0: p.q0,
            q_dot0: p.q_dot0,
            internal_step: p.internal_step,
            integrator: p.integrator as i32,
        }
    }
}

impl CrfPlantParams {
    /// The core parameters; the flags are checked here, everything else by `Plant::new`. Errors
    /// are named as in scenario files (`plant.faults.enabled`).
    pub fn to_core(self) -> Result<PlantParams, ParamError> {
        let prefix = "plant";
        let (f, d, x) = (&self.friction, &self.disturbance, &self.faults);
        Ok(PlantParams {
            robot: (&self.robot).into(),
            mass_factor: self.mass_factor,
            friction: FrictionParams {
                enabled: flag(&path(prefix, "friction"), "enabled", f.enabled)?,
                viscous: f.viscous,
                theta_sin_amplitude: f.theta_sin_amplitude,
                theta_sin_frequency: f.theta_sin_frequency,
                phi_cos_amplitude: f.phi_cos_amplitude,
                phi_cos_frequency: f.phi_cos_frequency,
            },
            disturbance: DisturbanceParams {
                enabled: flag(&path(prefix, "disturbance"), "enabled", d.enabled)?,
                theta: core_harmonics(&d.theta),
                phi: core_harmonics(&d.phi),
            },
            faults: FaultParams {
                enabled: flag(&path(prefix, "faults"), "enabled", x.enabled)?,
                onset: x.onset,
                rho_mean: x.rho_mean,
                rho_sin_amplitude: x.rho_sin_amplitude,
                rho_cos_amplitude: x.rho_cos_amplitude,
                rho_omega: x.rho_omega,
                bias: x.bias,
                recovers: flag(&path(prefix, "faults"), "recovers", x.recovers)?,
                end: x.end,
                stuck: flag(&path(prefix, "faults"), "stuck", x.stuck)?,
                stuck_joint: x.stuck_joint,
                stuck_start: x.stuck_start,
                stuck_duration: x.stuck_duration,
            },
            actuator_limit_enabled: flag(
                prefix,
                "actuator_limit_enabled",
                self.actuator_limit_enabled,
            )?,
            actuator_limit: self.actuator_limit,
            q0: self.q0,
            q_dot0: self.q_dot0,
            integrator: choice(
                prefix,
                "integrator",
                self.integrator,
                Integrator::from_value,
                &Integrator::ENUMERATION,
            )?,
            internal_step: self.internal_step,
        })
    }
}

/// Fills `*out` with the paper scenario's plant parameters (mass factor 1.2, friction,
/// disturbance and faults from 10 s on, 50 N actuator limit, at rest at q = 0).
///
/// # Safety
/// `out` must be NULL (rejected with `CRF_ERR_NULL_POINTER`) or point to writable, aligned
/// memory for one `CrfPlantParams`. Thread-safe: touches no shared state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_default_params(out: *mut CrfPlantParams) -> CrfStatus {
    ffi::entry(|| {
        ffi::check_ptr(out, "out")?;
        unsafe { ffi::write(out, (&PlantParams::default()).into()) };
        Ok(())
    })
}
