//! External disturbance d(t) of (1), a sum of harmonics per joint (docs/equations.md §10, reading (a)):
//! d = [2 sin t − cos t, sin 2t + 5 sin t] by default.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{self, ParamResult, path};

/// a sin(ω t) + b cos(ω t).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Harmonic {
    /// Angular frequency ω, rad/s.
    pub omega: f64,
    /// Sine amplitude, N.
    pub sin: f64,
    /// Cosine amplitude, N.
    pub cos: f64,
}

impl Harmonic {
    pub const fn new(omega: f64, sin: f64, cos: f64) -> Self {
        Self { omega, sin, cos }
    }

    #[inline(always)]
    pub fn at(&self, t: f64) -> f64 {
        if self.sin == 0.0 && self.cos == 0.0 {
            return 0.0;
        }
        let (s, c) = crate::trig::sin_cos(self.omega * t);
        self.sin * s + self.cos * c
    }

    fn validate(&self, prefix: &str) -> ParamResult {
        params::finite(prefix, "omega", self.omega)?;
        params::finite(prefix, "sin", self.sin)?;
        params::finite(prefix, "cos", self.cos)
    }
}

/// Harmonics per joint: enough for the paper's two-term rows, fixed so the FMU can list them.
pub const HARMONICS: usize = 2;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceParams {
    pub enabled: bool,
    /// Terms of d₁ (θ) and d₂ (φ).
    pub theta: [Harmonic; HARMONICS],
    pub phi: [Harmonic; HARMONICS],
}

impl DisturbanceParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        enabled: true,
        theta: [Harmonic::new(1.0, 2.0, -1.0), Harmonic::new(0.0, 0.0, 0.0)],
        phi: [Harmonic::new(1.0, 5.0, 0.0), Harmonic::new(2.0, 1.0, 0.0)],
    };
}

impl Default for DisturbanceParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl DisturbanceParams {
    #[inline(always)]
    pub fn at(&self, t: f64) -> Vector2<f64> {
        if !self.enabled {
            return Vector2::zeros();
        }
        let sum = |h: &[Harmonic; HARMONICS]| h.iter().map(|x| x.at(t)).sum::<f64>();
        Vector2::new(sum(&self.theta), sum(&self.phi))
    }

    pub fn validate(&self, prefix: &str) -> ParamResult {
        for (name, terms) in [("theta", &self.theta), ("phi", &self.phi)] {
            for (i, h) in terms.iter().enumerate() {
                h.validate(&path(prefix, format_args!("{name}[{i}]")))?;
            }
        }
        Ok(())
    }
}
