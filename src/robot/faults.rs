//! Actuator faults (5)-(6): u = ρ(t) u_F + ς(t), healthy (ρ = I, ς = 0) before the onset.
//! Default schedule (spec §10): ρ = diag(0.7 + 0.1 sin t, 0.5 + 0.2 cos t), ς = [0.6, 0.8] from 10 s.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult, fail, path};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultParams {
    pub enabled: bool,
    /// Fault onset, s; the plant's integrator lands exactly on it.
    pub onset: f64,
    /// ρᵢ(t) = mean + sin_amplitude · sin(ω t) + cos_amplitude · cos(ω t) after the onset.
    pub rho_mean: [f64; 2],
    pub rho_sin_amplitude: [f64; 2],
    pub rho_cos_amplitude: [f64; 2],
    /// ω of the gain fault, rad/s.
    pub rho_omega: f64,
    /// Bias force ςᵢ after the onset, N.
    pub bias: [f64; 2],
}

impl Default for FaultParams {
    fn default() -> Self {
        Self {
            enabled: true,
            onset: 10.0,
            rho_mean: [0.7, 0.5],
            rho_sin_amplitude: [0.1, 0.0],
            rho_cos_amplitude: [0.0, 0.2],
            rho_omega: 1.0,
            bias: [0.6, 0.8],
        }
    }
}

/// ρ and ς at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaultState {
    pub rho: Vector2<f64>,
    pub bias: Vector2<f64>,
}

impl FaultState {
    pub const HEALTHY: Self = Self {
        rho: Vector2::new(1.0, 1.0),
        bias: Vector2::new(0.0, 0.0),
    };

    /// u = ρ u_F + ς (6).
    #[inline(always)]
    pub fn apply(&self, u_f: &Vector2<f64>) -> Vector2<f64> {
        self.rho.component_mul(u_f) + self.bias
    }
}

impl FaultParams {
    /// Whether the fault is present at t; `active` decides the side of the onset, so that an
    /// integration segment ending exactly at the onset still sees the healthy actuator.
    #[inline(always)]
    pub fn active_at(&self, t: f64) -> bool {
        self.enabled && t >= self.onset
    }

    #[inline(always)]
    pub fn state(&self, t: f64, active: bool) -> FaultState {
        if !active {
            return FaultState::HEALTHY;
        }
        let (s, c) = crate::trig::sin_cos(self.rho_omega * t);
        let rho = |i: usize| {
            self.rho_mean[i] + self.rho_sin_amplitude[i] * s + self.rho_cos_amplitude[i] * c
        };
        FaultState {
            rho: Vector2::new(rho(0), rho(1)),
            bias: Vector2::new(self.bias[0], self.bias[1]),
        }
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::finite(prefix, "onset", self.onset)?;
        params::each(prefix, "rho_mean", &self.rho_mean, params::finite)?;
        params::each(
            prefix,
            "rho_sin_amplitude",
            &self.rho_sin_amplitude,
            params::finite,
        )?;
        params::each(
            prefix,
            "rho_cos_amplitude",
            &self.rho_cos_amplitude,
            params::finite,
        )?;
        params::finite(prefix, "rho_omega", self.rho_omega)?;
        params::each(prefix, "bias", &self.bias, params::finite)?;
        for i in 0..2 {
            let lowest =
                self.rho_mean[i] - self.rho_sin_amplitude[i].hypot(self.rho_cos_amplitude[i]);
            if lowest < 0.0 {
                return Err(fail(
                    path(prefix, &format!("rho_mean[{i}]")),
                    self.rho_mean[i],
                    format!(
                        "the gain fault would reach rho = {lowest} < 0 (a reversed actuator, not a fault)"
                    ),
                ));
            }
        }
        Ok(())
    }
}
