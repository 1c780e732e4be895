//! Friction F_b(q, q̇) of the paper's simulation (docs/equations.md §10), part of ΔH in (2):
//! F_b = [c₁ θ̇ + a₁ sin(w₁ θ), c₂ φ̇ + a₂ cos(w₂ θ̇)], by default [0.2θ̇ − 0.7 sin 5θ, 1.3φ̇ + 1.6 cos 3θ̇].

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult};
use crate::trig;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FrictionParams {
    pub enabled: bool,
    /// Viscous coefficients c₁ (θ), c₂ (φ), N·s/rad.
    pub viscous: [f64; 2],
    /// a₁ of the position-dependent θ term a₁ sin(w₁ θ), N (printed −0.7: the lost minus).
    pub theta_sin_amplitude: f64,
    /// w₁, 1/rad.
    pub theta_sin_frequency: f64,
    /// a₂ of the φ bias a₂ cos(w₂ θ̇), N (the printed row uses θ̇, kept as printed).
    pub phi_cos_amplitude: f64,
    /// w₂, s/rad.
    pub phi_cos_frequency: f64,
}

impl FrictionParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        enabled: true,
        viscous: [0.2, 1.3],
        theta_sin_amplitude: -0.7,
        theta_sin_frequency: 5.0,
        phi_cos_amplitude: 1.6,
        phi_cos_frequency: 3.0,
    };
}

impl Default for FrictionParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl FrictionParams {
    #[inline(always)]
    pub fn force(&self, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> Vector2<f64> {
        if !self.enabled {
            return Vector2::zeros();
        }
        Vector2::new(
            self.viscous[0] * q_dot[0]
                + self.theta_sin_amplitude * trig::sin(self.theta_sin_frequency * q[0]),
            self.viscous[1] * q_dot[1]
                + self.phi_cos_amplitude * trig::cos(self.phi_cos_frequency * q_dot[0]),
        )
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::each(prefix, "viscous", &self.viscous, params::finite)?;
        params::finite(prefix, "theta_sin_amplitude", self.theta_sin_amplitude)?;
        params::finite(prefix, "theta_sin_frequency", self.theta_sin_frequency)?;
        params::finite(prefix, "phi_cos_amplitude", self.phi_cos_amplitude)?;
        params::finite(prefix, "phi_cos_frequency", self.phi_cos_frequency)
    }
}
