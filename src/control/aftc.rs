//! The paper's AFTC: asymmetric time-varying BLF (15)-(24), FAT (25)-(26), control law (28) and
//! the nonlinear disturbance observer (30)-(33) in the sign-corrected reading R2 (docs/equations.md §8), as the
//! discrete-time algorithm of docs/equations.md §13.

use nalgebra::{SMatrix, Vector2};
use serde::{Deserialize, Serialize};

#[cfg(feature = "std")]
use super::finite;
use super::fourier::{self, Basis, N_BASIS};
use super::funnel::{FunnelParams, FunnelPoint};
use super::reference::RefPoint;
use super::{Controller, Counters, NotSampled, Signals, count, report_funnel};
use crate::params::{self, ParamResult};
use crate::robot::{Dynamics, RobotParams};
#[cfg(feature = "std")]
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

/// The observer gain Λ = Ψ′(e₂) the controller uses stays within [b/4, max(b, 25)] N·s/rad
/// (b = Ψ′(0), `psi_linear`); beyond, Ψ continues linearly with that slope (C¹), so the observer
/// keeps its structure (its gain is the slope of the Ψ it subtracts). Why: P1's Λ turns negative
/// for e₂ < −b/(2a), an anti-stable observer, and any reading's Λ grows with |e₂| past the
/// sampled-data limit h Λ (M₀⁻¹)ᵢᵢ < 2 (M₀⁻¹ reaches 42 on φ near θ = 0, so Λ ≤ 25 at 1 ms).
/// Either sent δ̂ to infinity within 0.3 s of a bound exit in the robustness campaign. The
/// paper scenario never reaches the guard (e₂ ∈ [−0.17, 0.13] rad/s; it acts at e₂ = −0.25 and
/// 3.8 for the printed a = 3, b = 2).
pub const PSI_SLOPE_MIN_FRACTION: f64 = 0.25;
pub const PSI_SLOPE_MAX: f64 = 25.0;

crate::enumeration::declare! {
    /// Reading of the printed "Ψ(e₂) = 3e₂² + 2e₂" (docs/equations.md §8): P1 is literal, with
    /// Ψ′ > 0 only for e₂ > −b/(2a); P3 is odd and monotone, with Ψ′ ≥ b everywhere.
    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum PsiForm: "PsiForm", "Reading of the observer function Psi(e2) (docs/equations.md §8)";
    C "CrfPsiForm", "CRF_PSI_";
    {
        P1 = 1, "P1", "P1", "Psi = a e2^2 + b e2, as printed";
        P3 = 3, "P3", "P3", "Psi = a e2 |e2| + b e2, odd and monotone";
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AftcParams {
    /// K₁ of the virtual control (21), 1/s.
    pub k1: [f64; 2],
    /// K₂ of the control law (28), N·s/rad.
    pub k2: [f64; 2],
    /// χ_s of Λ₁ (22), 1/s².
    pub chi_s: f64,
    /// γᵢ, leakage of the adaptation law (26).
    pub gamma: [f64; 2],
    /// Γᵢ, adaptation gain of (26).
    pub adaptation: [f64; 2],
    /// ω_f, base frequency of the Fourier basis (printed γ₁ = π/6), rad/s.
    pub omega_f: f64,
    pub psi: PsiForm,
    /// a and b of Ψ (printed 3 and 2), N·s²/rad² and N·s/rad.
    pub psi_quadratic: f64,
    pub psi_linear: f64,
    /// The observer (32) sees the command clamped at `limit`, the force the actuator can give,
    /// instead of the raw u_F. Without it, a saturated actuator makes δ̂ absorb u_F − sat(u_F),
    /// which (28) feeds back into u_F: the command winds up without bound (to 10¹⁵ N in the
    /// robustness campaign) and e₁ never returns into the funnel. Below the limit nothing
    /// changes, bit for bit (the paper scenario peaks at 11.7 N).
    pub anti_windup: bool,
    /// Actuator force range the anti-windup assumes, N (the plant's default 50 N). The
    /// observer should see the force that reaches the robot: keep it equal to the narrower of
    /// the controller's output limit (`output_limit`, default ±50 N, applied after the law) and
    /// the actuator's range; a wider one lets δ̂ wind up by the difference.
    pub limit: [f64; 2],
}

impl AftcParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        k1: [5.0, 5.0],
        k2: [10.0, 10.0],
        chi_s: 0.5,
        gamma: [0.1, 0.1],
        adaptation: [2.0, 2.0],
        omega_f: core::f64::consts::PI / 6.0,
        psi: PsiForm::P1,
        psi_quadratic: 3.0,
        psi_linear: 2.0,
        anti_windup: true,
        limit: [50.0, 50.0],
    };
}

impl Default for AftcParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl AftcParams {
    pub fn validate(&self, prefix: &str) -> ParamResult {
        params::each(prefix, "k1", &self.k1, params::positive)?;
        params::each(prefix, "k2", &self.k2, params::positive)?;
        params::positive(prefix, "chi_s", self.chi_s)?;
        params::each(prefix, "gamma", &self.gamma, params::non_negative)?;
        params::each(prefix, "adaptation", &self.adaptation, params::non_negative)?;
        params::finite(prefix, "omega_f", self.omega_f)?;
        params::finite(prefix, "psi_quadratic", self.psi_quadratic)?;
        params::positive(prefix, "psi_linear", self.psi_linear)?;
        params::each(prefix, "limit", &self.limit, params::positive)
    }

    /// Ψ and Λ with the slope guard of [`PSI_SLOPE_MAX`]: equal to [`AftcParams::psi`] where
    /// b/4 ≤ Ψ′ ≤ max(b, 25), continued linearly beyond.
    #[inline]
    pub fn psi_guarded(&self, e2: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
        let (mut psi, mut slope) = self.psi(e2);
        let (a, b) = (self.psi_quadratic, self.psi_linear);
        let (lo, hi) = (PSI_SLOPE_MIN_FRACTION * b, PSI_SLOPE_MAX.max(b));
        for i in 0..2 {
            let bound = if slope[i] < lo {
                lo
            } else if slope[i] > hi {
                hi
            } else {
                continue;
            };
            // Ψ′ is affine in x = e₂ (P1) or |e₂| (P3) and equals b at 0: it reaches `bound`
            // once on the way from 0 to e₂ (a ≠ 0 here, or Ψ′ ≡ b would be in range).
            let x = (bound - b) / (2.0 * a);
            let knee = match self.psi {
                PsiForm::P1 => x,
                PsiForm::P3 => x.copysign(e2[i]),
            };
            let (at_knee, _) = self.psi(&Vector2::new(knee, knee));
            psi[i] = at_knee[0] + bound * (e2[i] - knee);
            slope[i] = bound;
        }
        (psi, slope)
    }

    /// The command as the observer sees it (anti-windup).
    #[inline]
    fn applied(&self, u: &Vector2<f64>) -> Vector2<f64> {
        if !self.anti_windup {
            return *u;
        }
        Vector2::new(
            u[0].clamp(-self.limit[0], self.limit[0]),
            u[1].clamp(-self.limit[1], self.limit[1]),
        )
    }

    /// Ψ(e₂ᵢ) and Λᵢ = Ψ′(e₂ᵢ), element-wise.
    #[inline]
    pub fn psi(&self, e2: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
        let (a, b) = (self.psi_quadratic, self.psi_linear);
        let mut psi = Vector2::zeros();
        let mut slope = Vector2::zeros();
        for i in 0..2 {
            let x = e2[i];
            let sq = match self.psi {
                PsiForm::P1 => x,
                PsiForm::P3 => x.abs(),
            };
            psi[i] = a * x * sq + b * x;
            slope[i] = 2.0 * a * sq + b;
        }
        (psi, slope)
    }
}

/// η₁ = −(K₁ + Λ₁)e₁ + ẋ₁d (21) and its analytic derivative
/// η̇₁ = −(K₁ + Λ₁)ė₁ − Λ̇₁e₁ + ẍ₁d (docs/equations.md §5), for e₁ and ė₁ = q̇ − q̇_d (10).
#[inline]
pub fn virtual_control(
    f: &FunnelPoint,
    k1: &[f64; 2],
    chi_s: f64,
    e1: &Vector2<f64>,
    e1_dot: &Vector2<f64>,
    r: &RefPoint,
) -> (Vector2<f64>, Vector2<f64>) {
    let (lambda1, lambda1_dot) = f.lambda1(chi_s); // (22)
    let gain = Vector2::new(k1[0], k1[1]) + lambda1;
    let eta1 = -gain.component_mul(e1) + r.q_dot;
    let eta1_dot = -gain.component_mul(e1_dot) - lambda1_dot.component_mul(e1) + r.q_ddot;
    (eta1, eta1_dot)
}

/// What `advance` needs from the last sample.
#[derive(Debug, Clone, Copy)]
struct Sample {
    phi: Basis,
    e2: Vector2<f64>,
    /// Λ M₀⁻¹ [u − C₀q̇ − G₀ − δ̂ − M₀η̇₁ − Ŵᵀφ]: ê̇₃ of the R2 observer.
    e3_hat_rate: Vector2<f64>,
    /// ê₃ the sample used (Ψ(e₂(0)) at the first sample).
    e3_hat: Vector2<f64>,
    clamped: bool,
    observer_unstable: bool,
}

#[derive(Debug, Clone)]
pub struct Aftc {
    p: AftcParams,
    bounds: FunnelParams,
    nominal: Dynamics,
    /// Ŵ = [ŵ₁, ŵ₂] ∈ R^(13×2), Ŵ(0) = 0.
    w_hat: SMatrix<f64, N_BASIS, 2>,
    e3_hat: Vector2<f64>,
    /// ê₃ is initialised from the first sample so that δ̂(0) = 0.
    started: bool,
    last: Option<Sample>,
    signals: Signals,
    counters: Counters,
}

impl Aftc {
    pub fn new(p: &AftcParams, bounds: &FunnelParams, nominal: &RobotParams) -> Self {
        Self {
            p: *p,
            bounds: *bounds,
            nominal: Dynamics::new(nominal, 1.0),
            w_hat: SMatrix::zeros(),
            e3_hat: Vector2::zeros(),
            started: false,
            last: None,
            signals: Signals::default(),
            counters: Counters::default(),
        }
    }

    pub fn w_hat(&self) -> &SMatrix<f64, N_BASIS, 2> {
        &self.w_hat
    }
}

impl Controller for Aftc {
    fn sample(
        &mut self,
        t: f64,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
        r: &RefPoint,
    ) -> Vector2<f64> {
        let p = &self.p;
        let f = self.bounds.at(t);
        let e1 = q - r.q; // (8)
        let (eta1, eta1_dot) = virtual_control(&f, &p.k1, p.chi_s, &e1, &(q_dot - r.q_dot), r);
        let e2 = q_dot - eta1; // (9)
        let s = &mut self.signals;
        let bar = report_funnel(s, &f, &e1); // (16)-(18), (24)

        let phi = fourier::basis(t, p.omega_f);
        let fat = self.w_hat.transpose() * phi; // Ŵᵀφ (25)
        let (psi, slope) = p.psi_guarded(&e2);
        let raw_slope = p.psi(&e2).1;
        let e3_hat = if self.started { self.e3_hat } else { psi };
        let delta_hat = e3_hat - psi; // (33), R2: δ̂ = ê₃ − Ψ(e₂)

        let m = self.nominal.terms(q[0], q[1]);
        let k2 = Vector2::new(p.k2[0], p.k2[1]);
        let m_eta1_dot = m.mass() * eta1_dot;
        let c_q_dot = m.coriolis_times(q_dot, q_dot);
        // (28): u_F = Ŵᵀφ − λe₁ − K₂e₂ + C₀η₁ + G₀ + M₀η̇₁ + δ̂
        let u = fat - bar.lambda.component_mul(&e1) - k2.component_mul(&e2)
            + m.coriolis_times(q_dot, &eta1)
            + m.gravity()
            + m_eta1_dot
            + delta_hat;
        // (32), R2: ê̇₃ = +Λ M₀⁻¹ [u_F − C₀q̇ − G₀ − δ̂ − M₀η̇₁ − Ŵᵀφ], u_F as applied
        let bracket = p.applied(&u) - c_q_dot - m.gravity() - delta_hat - m_eta1_dot - fat;
        let e3_hat_rate = slope.component_mul(&m.solve(&bracket));

        s.t = t;
        s.q_d = r.q;
        s.q_d_dot = r.q_dot;
        s.eta1 = eta1;
        s.e2 = e2;
        s.w_hat_phi = fat;
        s.delta_hat = delta_hat;
        s.u_f = u;
        self.last = Some(Sample {
            phi,
            e2,
            e3_hat_rate,
            e3_hat,
            clamped: bar.clamped.iter().any(|c| *c),
            // The printed observer's gain, before the guard.
            observer_unstable: raw_slope.iter().any(|l| *l <= 0.0),
        });
        u
    }

    fn advance(&mut self, h: f64) -> Result<(), NotSampled> {
        let smp = self.last.take().ok_or(NotSampled)?;
        self.e3_hat = smp.e3_hat + smp.e3_hat_rate * h; // docs/equations.md §13 step 5
        self.started = true;
        for i in 0..2 {
            // (26): ŵ̇ᵢ = −Γᵢ [φ e₂ᵢ + γᵢ |e₂ᵢ| ŵᵢ]
            let e2 = smp.e2[i];
            let leak = self.p.gamma[i] * e2.abs();
            let rate = (smp.phi * e2 + self.w_hat.column(i) * leak) * (-self.p.adaptation[i]);
            let mut col = self.w_hat.column_mut(i);
            col += rate * h;
        }
        count(&mut self.counters, &self.signals, smp.clamped);
        self.counters.observer_unstable += u64::from(smp.observer_unstable);
        Ok(())
    }

    fn signals(&self) -> &Signals {
        &self.signals
    }

    fn counters(&self) -> &Counters {
        &self.counters
    }

    fn reset(&mut self) {
        self.w_hat = SMatrix::zeros();
        self.e3_hat = Vector2::zeros();
        self.started = false;
        self.last = None;
        self.signals = Signals::default();
        self.counters = Counters::default();
    }
}

#[cfg(feature = "std")]
impl Snapshot for Aftc {
    fn save(&self, w: &mut Writer) {
        w.f64s(self.w_hat.as_slice());
        w.f64s(self.e3_hat.as_slice());
        w.bool(self.started);
        self.counters.save(w);
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        r.f64s(self.w_hat.as_mut_slice())?;
        r.f64s(self.e3_hat.as_mut_slice())?;
        finite(self.w_hat.iter().chain(self.e3_hat.iter()))?;
        self.started = r.bool()?;
        self.counters = Counters::load(r)?;
        self.last = None;
        Ok(())
    }
}
