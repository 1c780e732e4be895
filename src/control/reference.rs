//! Desired trajectory x₁d with analytic first and second derivatives (docs/equations.md §10):
//! θ_d = 1 − cos(πt/35), φ_d = (2π/3) sin(πt/40) by default.

use core::f64::consts::PI;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult, path};

/// Desired position, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RefPoint {
    pub q: Vector2<f64>,
    pub q_dot: Vector2<f64>,
    pub q_ddot: Vector2<f64>,
}

/// q_d(t) = offset + cos_amplitude · cos(ω t) + sin_amplitude · sin(ω t).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sinusoid {
    /// rad
    pub offset: f64,
    /// rad
    pub cos_amplitude: f64,
    /// rad
    pub sin_amplitude: f64,
    /// rad/s
    pub omega: f64,
}

impl Sinusoid {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        offset: 0.0,
        cos_amplitude: 0.0,
        sin_amplitude: 0.0,
        omega: 0.0,
    };
}

impl Default for Sinusoid {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Sinusoid {
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let (s, c) = crate::trig::sin_cos(self.omega * t);
        let w = self.omega;
        let (a, b) = (self.cos_amplitude, self.sin_amplitude);
        (
            self.offset + a * c + b * s,
            w * (-a * s + b * c),
            -w * w * (a * c + b * s),
        )
    }

    fn validate(&self, prefix: &str) -> ParamResult {
        params::finite(prefix, "offset", self.offset)?;
        params::finite(prefix, "cos_amplitude", self.cos_amplitude)?;
        params::finite(prefix, "sin_amplitude", self.sin_amplitude)?;
        params::finite(prefix, "omega", self.omega)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReferenceParams {
    pub theta: Sinusoid,
    pub phi: Sinusoid,
}

impl ReferenceParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        theta: Sinusoid {
            offset: 1.0,
            cos_amplitude: -1.0,
            omega: PI / 35.0,
            ..Sinusoid::DEFAULT
        },
        phi: Sinusoid {
            sin_amplitude: 2.0 * PI / 3.0,
            omega: PI / 40.0,
            ..Sinusoid::DEFAULT
        },
    };
}

impl Default for ReferenceParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl ReferenceParams {
    #[inline]
    pub fn at(&self, t: f64) -> RefPoint {
        let (a, ad, add) = self.theta.at(t);
        let (b, bd, bdd) = self.phi.at(t);
        RefPoint {
            q: Vector2::new(a, b),
            q_dot: Vector2::new(ad, bd),
            q_ddot: Vector2::new(add, bdd),
        }
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        self.theta.validate(&path(prefix, "theta"))?;
        self.phi.validate(&path(prefix, "phi"))
    }
}

/// Where a controller takes its reference from: the built-in trajectory, or a point the caller
/// sets before each sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Reference {
    Trajectory(ReferenceParams),
    External(RefPoint),
}

impl Reference {
    #[inline]
    pub fn at(&self, t: f64) -> RefPoint {
        match self {
            Reference::Trajectory(p) => p.at(t),
            Reference::External(point) => *point,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_trajectory_values_and_derivatives() {
        let r = ReferenceParams::default();
        let p0 = r.at(0.0);
        assert_eq!(p0.q, Vector2::new(0.0, 0.0));
        assert!(
            (p0.q_dot[1] - 0.16449340668).abs() < 1e-10,
            "φ̇_d(0) = 2π²/120"
        );
        assert!((r.at(35.0).q[0] - 2.0).abs() < 1e-12);
        let h = 1e-5;
        for t in [0.3, 7.0, 41.0] {
            let (a, b, c) = (r.at(t - h), r.at(t), r.at(t + h));
            assert!(((c.q - a.q) / (2.0 * h) - b.q_dot).norm() < 1e-8);
            assert!(((c.q_dot - a.q_dot) / (2.0 * h) - b.q_ddot).norm() < 1e-8);
        }
    }
}
