//! Run summary: RMSE of θ and φ, bound behaviour, peak force, and the parameters it ran with.

use serde::Serialize;

use super::runner::Row;
use super::scenario::Scenario;
use crate::control::Counters;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Results {
    pub algorithm: String,
    pub samples: u64,
    /// √(mean e₁ᵢ²) over all samples t₀ … t_end, rad.
    pub rmse_theta: f64,
    pub rmse_phi: f64,
    /// Largest normalised error μᵢ over the run (≥ 1 means a bound was reached).
    pub max_mu: [f64; 2],
    /// Samples with e₁ on or outside (k_b, k_c).
    pub samples_outside_bounds: u64,
    /// First sample time with e₁ outside, s; absent if the bound always held.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_exit_time: Option<f64>,
    /// Peak |u_Fᵢ| the controller output (within its output limit when that is on), N.
    pub peak_u_f: [f64; 2],
    /// Peak |u_Fᵢ| of the law's command before the output limit, N.
    pub peak_u_f_raw: [f64; 2],
    /// Samples whose output the output limit clamped on at least one joint.
    pub samples_output_limited: u64,
    /// Samples whose output exceeded the plant's actuator limit (none if the output limit is
    /// on and within the actuator's range).
    pub samples_saturated: u64,
    /// Samples where a barrier had to be clamped.
    pub barrier_clamps: u64,
    /// AFTC samples whose observer gain Λ = Ψ′(e₂) was ≤ 0.
    pub observer_unstable: u64,
    /// First time a state, force or signal became NaN or infinite; absent if none did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub non_finite_at: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub results: Results,
    pub scenario: Scenario,
}

impl Summary {
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a summary always serialises")
    }

    pub fn all_inside(&self) -> bool {
        self.results.samples_outside_bounds == 0
    }
}

pub(crate) struct SummaryBuilder {
    scenario: Scenario,
    n: u64,
    sq: [f64; 2],
    max_mu: [f64; 2],
    outside: u64,
    first_exit: Option<f64>,
    peak_u: [f64; 2],
    peak_raw: [f64; 2],
    limited: u64,
    saturated: u64,
    non_finite_at: Option<f64>,
}

impl SummaryBuilder {
    pub fn new(scenario: &Scenario) -> Self {
        Self {
            scenario: scenario.clone(),
            n: 0,
            sq: [0.0; 2],
            max_mu: [0.0; 2],
            outside: 0,
            first_exit: None,
            peak_u: [0.0; 2],
            peak_raw: [0.0; 2],
            limited: 0,
            saturated: 0,
            non_finite_at: None,
        }
    }

    /// Adds one sample; false once anything is non-finite.
    pub fn add(&mut self, row: &Row, saturated: bool) -> bool {
        let c = &row.control;
        let finite = row.q.iter().chain(row.q_dot.iter()).all(|x| x.is_finite())
            && c.u_f
                .iter()
                .chain(c.u_f_raw.iter())
                .chain(c.e1.iter())
                .chain(c.mu.iter())
                .all(|x| x.is_finite())
            && row.plant.xi.iter().all(|x| x.is_finite());
        if !finite {
            self.non_finite_at = Some(row.t);
            return false;
        }
        self.n += 1;
        self.saturated += u64::from(saturated);
        // Every sample, the last (uncommitted) one too, as the other counts here.
        self.limited += u64::from(c.u_f != c.u_f_raw);
        for i in 0..2 {
            self.sq[i] += c.e1[i] * c.e1[i];
            self.max_mu[i] = self.max_mu[i].max(c.mu[i]);
            self.peak_u[i] = self.peak_u[i].max(c.u_f[i].abs());
            self.peak_raw[i] = self.peak_raw[i].max(c.u_f_raw[i].abs());
        }
        if !c.bound_ok {
            self.outside += 1;
            self.first_exit.get_or_insert(row.t);
        }
        true
    }

    pub fn finish(self, counters: &Counters) -> Summary {
        let n = self.n.max(1) as f64;
        Summary {
            results: Results {
                algorithm: self.scenario.controller.algorithm.name().into(),
                samples: self.n,
                rmse_theta: (self.sq[0] / n).sqrt(),
                rmse_phi: (self.sq[1] / n).sqrt(),
                max_mu: self.max_mu,
                samples_outside_bounds: self.outside,
                first_exit_time: self.first_exit,
                peak_u_f: self.peak_u,
                peak_u_f_raw: self.peak_raw,
                samples_output_limited: self.limited,
                samples_saturated: self.saturated,
                barrier_clamps: counters.barrier_clamps,
                observer_unstable: counters.observer_unstable,
                non_finite_at: self.non_finite_at,
            },
            scenario: self.scenario,
        }
    }
}
