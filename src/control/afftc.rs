//! AFFTC baseline (paper ref. [14]) in the completion of docs/equations.md §12:
//! u_F = M₀(q)(−k_c s − λ_b ė + q̈_d − c_a φ_m η_b − f̂), s = λ_b e + ė,
//! φ_mᵢ = 1/(bᵢ cos²(π zᵢ/(2bᵢ))), η_bᵢ = tan(π zᵢ/(2bᵢ)), f̂ᵢ = θ̂ᵢᵀ ξ(sᵢ),
//! θ̂̇ᵢ = Γ_f (ξ(sᵢ) sᵢ − σ_f θ̂ᵢ). The barrier variable is z = s (executable reading) or the
//! printed shifted z = s ∓ b (an option; not executable from the paper's initial state).

use nalgebra::{SMatrix, Vector2};
use serde::{Deserialize, Serialize};

#[cfg(feature = "std")]
use super::finite;
use super::funnel::FunnelParams;
use super::fuzzy::{self, RULES, Strengths};
use super::reference::RefPoint;
use super::{Controller, Counters, NotSampled, Signals, count, report_funnel};
use crate::params::{self, ParamResult};
use crate::robot::{Dynamics, RobotParams};
#[cfg(feature = "std")]
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

/// Largest |z|/b used in the tangent barrier; beyond it the sample is clamped and counted.
pub const Z_CLAMP: f64 = 0.999;

crate::enumeration::declare! {
    /// The barrier variable z of AFFTC: Symmetric is the proposed completion, Shifted the
    /// printed form.
    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum BarrierForm: "BarrierForm", "AFFTC barrier variable z (docs/equations.md §12)";
    C "CrfBarrierForm", "CRF_BARRIER_";
    {
        Symmetric = 1, "Symmetric", "SYMMETRIC", "z = s, |s| < b (executable completion)";
        Shifted = 2, "Shifted", "SHIFTED",
            "z = s -/+ b as printed (not executable from the paper's initial state)";
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AfftcParams {
    /// Sliding-surface gain k_c, 1/s.
    pub k_c: f64,
    /// λ_b of s = λ_b e + ė, 1/s.
    pub lambda_b: f64,
    /// Barrier gain c_a, rad/s².
    pub c_a: f64,
    /// Barrier widths bᵢ, rad/s.
    pub b: [f64; 2],
    /// ϖᵢ: admissible |s(0)|, rad/s.
    pub varpi: [f64; 2],
    /// Γ_f, fuzzy adaptation gain (not printed; docs/equations.md §12).
    pub gamma_f: f64,
    /// σ_f, σ-modification (not printed; docs/equations.md §12).
    pub sigma_f: f64,
    pub barrier: BarrierForm,
}

impl AfftcParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        k_c: 8.0,
        lambda_b: 6.0,
        c_a: 3.0,
        b: [2.0, 0.6],
        varpi: [0.2, 1.0],
        gamma_f: 50.0,
        sigma_f: 0.1,
        barrier: BarrierForm::Symmetric,
    };
}

impl Default for AfftcParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl AfftcParams {
    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::positive(prefix, "k_c", self.k_c)?;
        params::positive(prefix, "lambda_b", self.lambda_b)?;
        params::non_negative(prefix, "c_a", self.c_a)?;
        params::each(prefix, "b", &self.b, params::positive)?;
        params::each(prefix, "varpi", &self.varpi, params::positive)?;
        params::non_negative(prefix, "gamma_f", self.gamma_f)?;
        params::non_negative(prefix, "sigma_f", self.sigma_f)
    }
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    xi: [Strengths; 2],
    s: Vector2<f64>,
    clamped: bool,
}

#[derive(Debug, Clone)]
pub struct Afftc {
    p: AfftcParams,
    bounds: FunnelParams,
    nominal: Dynamics,
    /// θ̂ = [θ̂₁, θ̂₂] ∈ R^(7×2), θ̂(0) = 0.
    theta_hat: SMatrix<f64, RULES, 2>,
    /// s(0), which picks the branch of the shifted barrier.
    s0: Vector2<f64>,
    started: bool,
    last: Option<Sample>,
    signals: Signals,
    counters: Counters,
}

impl Afftc {
    pub fn new(p: &AfftcParams, bounds: &FunnelParams, nominal: &RobotParams) -> Self {
        Self {
            p: *p,
            bounds: *bounds,
            nominal: Dynamics::new(nominal, 1.0),
            theta_hat: SMatrix::zeros(),
            s0: Vector2::zeros(),
            started: false,
            last: None,
            signals: Signals::default(),
            counters: Counters::default(),
        }
    }

    /// Whether |s(0)| < ϖ held (the printed design's admissible start); known after one sample.
    pub fn start_admissible(&self) -> bool {
        (0..2).all(|i| self.s0[i].abs() < self.p.varpi[i])
    }
}

impl Controller for Afftc {
    fn sample(
        &mut self,
        t: f64,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
        r: &RefPoint,
    ) -> Vector2<f64> {
        let p = &self.p;
        let e = q - r.q;
        let e_dot = q_dot - r.q_dot;
        let s = e * p.lambda_b + e_dot;
        let s0 = if self.started { self.s0 } else { s };
        let mut barrier = Vector2::zeros();
        let mut fuzzy_out = Vector2::zeros();
        let mut xi = [Strengths::zeros(); 2];
        let mut clamped = false;
        for i in 0..2 {
            let b = p.b[i];
            let mut z = match p.barrier {
                BarrierForm::Symmetric => s[i],
                BarrierForm::Shifted if s0[i] > 0.0 => s[i] - b,
                BarrierForm::Shifted => s[i] + b,
            };
            if z.abs() >= Z_CLAMP * b {
                z = z.signum() * Z_CLAMP * b;
                clamped = true;
            }
            let (sin, cos) = crate::trig::sin_cos(core::f64::consts::FRAC_PI_2 * z / b);
            barrier[i] = sin / (b * cos * cos * cos); // φ_mᵢ η_bᵢ = tan/(b cos²)
            xi[i] = fuzzy::strengths(s[i], b);
            fuzzy_out[i] = self.theta_hat.column(i).dot(&xi[i]); // f̂ᵢ = θ̂ᵢᵀ ξ(sᵢ)
        }
        let accel = -s * p.k_c - e_dot * p.lambda_b + r.q_ddot - barrier * p.c_a - fuzzy_out;
        let m = self.nominal.terms(q[0], q[1]);
        let u = m.mass() * accel;

        let sig = &mut self.signals;
        let f = self.bounds.at(t);
        report_funnel(sig, &f, &e);
        sig.t = t;
        sig.q_d = r.q;
        sig.q_d_dot = r.q_dot;
        sig.eta1 = r.q_dot;
        sig.e2 = e_dot;
        sig.s = s;
        sig.fuzzy = fuzzy_out;
        sig.u_f = u;
        self.last = Some(Sample { xi, s, clamped });
        u
    }

    fn advance(&mut self, h: f64) -> Result<(), NotSampled> {
        let smp = self.last.take().ok_or(NotSampled)?;
        if !self.started {
            self.s0 = smp.s;
            self.started = true;
        }
        for i in 0..2 {
            let rate =
                (smp.xi[i] * smp.s[i] - self.theta_hat.column(i) * self.p.sigma_f) * self.p.gamma_f;
            let mut col = self.theta_hat.column_mut(i);
            col += rate * h;
        }
        count(&mut self.counters, &self.signals, smp.clamped);
        Ok(())
    }

    fn signals(&self) -> &Signals {
        &self.signals
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset(&mut self) {
        self.theta_hat = SMatrix::zeros();
        self.s0 = Vector2::zeros();
        self.started = false;
        self.last = None;
        self.signals = Signals::default();
        self.counters = Counters::default();
    }
}

#[cfg(feature = "std")]
impl Snapshot for Afftc {
    fn save(&self, w: &mut Writer) {
        w.f64s(self.theta_hat.as_slice());
        w.f64s(self.s0.as_slice());
        w.bool(self.started);
        self.counters.save(w);
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        r.f64s(self.theta_hat.as_mut_slice())?;
        r.f64s(self.s0.as_mut_slice())?;
        finite(self.theta_hat.iter().chain(self.s0.iter()))?;
        self.started = r.bool()?;
        self.counters = Counters::load(r)?;
        self.last = None;
        Ok(())
    }
}
