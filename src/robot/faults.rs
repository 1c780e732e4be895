//! Actuator faults (5)-(6): u = ρ(t) u_F + ς(t), healthy (ρ = I, ς = 0) before the onset.
//! Default schedule (docs/equations.md §10): ρ = diag(0.7 + 0.1 sin t, 0.5 + 0.2 cos t), ς = [0.6, 0.8] from 10 s.
//! Two extensions beyond the paper, both off by default (the paper scenario is unchanged bit for
//! bit): a fault that recovers (healthy again from `end`), and a stuck actuator (ρⱼ = 0 on one
//! joint over a window), used by the robustness campaign.

#[cfg(not(feature = "std"))]
use crate::math::Real;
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
    /// The gain and bias fault ends at `end` (healthy again from then on).
    pub recovers: bool,
    /// End of the gain and bias fault when `recovers`, s (> onset).
    pub end: f64,
    /// One actuator delivers nothing of its command (ρⱼ = 0) over
    /// [`stuck_start`, `stuck_start` + `stuck_duration`); its bias, if any, stays.
    pub stuck: bool,
    /// The stuck joint: 1 (θ) or 2 (φ).
    pub stuck_joint: u32,
    /// Start of the stuck window, s.
    pub stuck_start: f64,
    /// Length of the stuck window, s (> 0).
    pub stuck_duration: f64,
}

impl FaultParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        enabled: true,
        onset: 10.0,
        rho_mean: [0.7, 0.5],
        rho_sin_amplitude: [0.1, 0.0],
        rho_cos_amplitude: [0.0, 0.2],
        rho_omega: 1.0,
        bias: [0.6, 0.8],
        recovers: false,
        end: 60.0,
        stuck: false,
        stuck_joint: 1,
        stuck_start: 10.0,
        stuck_duration: 1.0,
    };
}

impl Default for FaultParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Which parts of the fault act over an interval or at an instant: the gain and bias fault of
/// (5)-(6) and the stuck window. The plant's integrator lands on every switch between them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FaultPhase {
    pub faulty: bool,
    pub stuck: bool,
}

impl FaultPhase {
    pub const HEALTHY: Self = Self {
        faulty: false,
        stuck: false,
    };
}

/// Largest number of switch times of one fault schedule: onset, end, stuck start and end.
pub const SWITCHES: usize = 4;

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
    /// Whether the gain and bias fault is present at t.
    #[inline(always)]
    pub fn active_at(&self, t: f64) -> bool {
        self.phase_at(t, 0.0).faulty
    }

    /// The phase at t, taking a switch within `tol` after t as passed: an integration segment
    /// that starts on a switch time sees the phase after it, one that ends there the phase
    /// before it.
    #[inline(always)]
    pub fn phase_at(&self, t: f64, tol: f64) -> FaultPhase {
        if !self.enabled {
            return FaultPhase::HEALTHY;
        }
        let passed = |switch: f64| t >= switch - tol;
        let stuck_end = self.stuck_start + self.stuck_duration;
        FaultPhase {
            faulty: passed(self.onset) && !(self.recovers && passed(self.end)),
            stuck: self.stuck && passed(self.stuck_start) && !passed(stuck_end),
        }
    }

    /// The switch times of the schedule (unsorted), with how many there are.
    #[inline(always)]
    pub fn switches(&self) -> ([f64; SWITCHES], usize) {
        let mut out = [0.0; SWITCHES];
        let mut n = 0;
        if !self.enabled {
            return (out, 0);
        }
        let mut add = |t: f64| {
            out[n] = t;
            n += 1;
        };
        add(self.onset);
        if self.recovers {
            add(self.end);
        }
        if self.stuck {
            add(self.stuck_start);
            add(self.stuck_start + self.stuck_duration);
        }
        (out, n)
    }

    /// ρⱼ = 0 on the stuck joint during the stuck window.
    #[inline(always)]
    pub fn apply_stuck(&self, state: &mut FaultState, phase: FaultPhase) {
        if phase.stuck {
            state.rho[self.stuck_joint as usize - 1] = 0.0;
        }
    }

    #[inline(always)]
    pub fn state(&self, t: f64, phase: FaultPhase) -> FaultState {
        let mut out = if phase.faulty {
            let (s, c) = crate::trig::sin_cos(self.rho_omega * t);
            let rho = |i: usize| {
                self.rho_mean[i] + self.rho_sin_amplitude[i] * s + self.rho_cos_amplitude[i] * c
            };
            FaultState {
                rho: Vector2::new(rho(0), rho(1)),
                bias: Vector2::new(self.bias[0], self.bias[1]),
            }
        } else {
            FaultState::HEALTHY
        };
        self.apply_stuck(&mut out, phase);
        out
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
        params::finite(prefix, "end", self.end)?;
        if self.recovers && self.end <= self.onset {
            return Err(fail(
                path(prefix, "end"),
                self.end,
                format_args!("a recovering fault must end after its onset {}", self.onset),
            ));
        }
        if !(1..=2).contains(&self.stuck_joint) {
            return Err(fail(
                path(prefix, "stuck_joint"),
                self.stuck_joint,
                "must be 1 (theta) or 2 (phi)",
            ));
        }
        params::finite(prefix, "stuck_start", self.stuck_start)?;
        params::positive(prefix, "stuck_duration", self.stuck_duration)?;
        for i in 0..2 {
            let lowest =
                self.rho_mean[i] - self.rho_sin_amplitude[i].hypot(self.rho_cos_amplitude[i]);
            if lowest < 0.0 {
                return Err(fail(
                    path(prefix, format_args!("rho_mean[{i}]")),
                    self.rho_mean[i],
                    format_args!(
                        "the gain fault would reach rho = {lowest} < 0 (a reversed actuator, not a fault)"
                    ),
                ));
            }
        }
        Ok(())
    }
}
