//! Controllers behind one trait: the paper's AFTC and its PID and AFFTC baselines, plus the
//! pieces they share (reference trajectory, prescribed-performance funnel, FAT basis, fuzzy
//! system). Pure Rust, no heap after construction.

pub mod afftc;
pub mod aftc;
pub mod fourier;
pub mod funnel;
pub mod fuzzy;
pub mod pid;
pub mod reference;

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::params::{ParamError, path};
use crate::robot::RobotParams;
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};
pub use afftc::{Afftc, AfftcParams};
pub use aftc::{Aftc, AftcParams};
use funnel::FunnelParams;
pub use pid::{Pid, PidParams};
use reference::{RefPoint, Reference, ReferenceParams};

/// Everything a controller reports at a sample, for plots and checks. Entries that a law does
/// not have stay zero (PID and AFFTC: no Ŵᵀφ, δ̂; PID and AFTC: no s, fuzzy output).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Signals {
    pub t: f64,
    /// Desired q_d and q̇_d.
    pub q_d: Vector2<f64>,
    pub q_d_dot: Vector2<f64>,
    /// Tracking error e₁ = q − q_d (8).
    pub e1: Vector2<f64>,
    /// Bounds k_b(t) < 0 < k_c(t) (13)-(14).
    pub k_b: Vector2<f64>,
    pub k_c: Vector2<f64>,
    /// Normalised error μ (18), unclamped: μ ≥ 1 means the bound is violated.
    pub mu: Vector2<f64>,
    /// AFTC: virtual control η₁ (21). PID and AFFTC: q̇_d.
    pub eta1: Vector2<f64>,
    /// AFTC: e₂ = q̇ − η₁ (9). PID and AFFTC: the velocity error q̇ − q̇_d.
    pub e2: Vector2<f64>,
    /// AFTC: FAT output Ŵᵀφ (25).
    pub w_hat_phi: Vector2<f64>,
    /// AFTC: disturbance estimate δ̂ (33).
    pub delta_hat: Vector2<f64>,
    /// AFFTC: sliding variable s = λ_b e + ė.
    pub s: Vector2<f64>,
    /// AFFTC: fuzzy output f̂.
    pub fuzzy: Vector2<f64>,
    /// Commanded force u_F.
    pub u_f: Vector2<f64>,
    /// e₁ strictly inside (k_b, k_c) on both joints at this sample.
    pub bound_ok: bool,
}

/// Counts over committed samples (those followed by `advance`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Counters {
    pub samples: u64,
    /// Samples with e₁ on or outside the funnel.
    pub outside_bounds: u64,
    /// Samples where a barrier (BLF μ, or AFFTC's |z| < b) had to be clamped.
    pub barrier_clamps: u64,
    /// AFTC samples with Λᵢ = Ψ′(e₂ᵢ) ≤ 0, where the observer loses its stabilising sign (docs/equations.md §8).
    pub observer_unstable: u64,
}

impl Counters {
    fn save(&self, w: &mut Writer) {
        for c in [
            self.samples,
            self.outside_bounds,
            self.barrier_clamps,
            self.observer_unstable,
        ] {
            w.u64(c);
        }
    }

    fn load(r: &mut Reader<'_>) -> Result<Self, SnapshotError> {
        Ok(Self {
            samples: r.u64()?,
            outside_bounds: r.u64()?,
            barrier_clamps: r.u64()?,
            observer_unstable: r.u64()?,
        })
    }
}

/// `advance` was called with no sample to commit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NotSampled;

/// One control law. A sample maps (t, q, q̇) and the reference to u_F without changing the
/// adaptive state, so it may be repeated (an FMI master may set new inputs at the same
/// communication point); `advance` then commits the last sample and integrates the internal
/// states over the sample period (forward Euler, docs/equations.md §13).
pub trait Controller {
    fn sample(
        &mut self,
        t: f64,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
        r: &RefPoint,
    ) -> Vector2<f64>;
    fn advance(&mut self, h: f64) -> Result<(), NotSampled>;
    fn signals(&self) -> &Signals;
    fn counters(&self) -> &Counters;
    /// Back to the initial adaptive state.
    fn reset(&mut self);
}

/// The algorithm in a controller slot; the numbers are the FMU's Enumeration items.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Algorithm {
    Aftc = 1,
    Pid = 2,
    Afftc = 3,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Aftc, Algorithm::Pid, Algorithm::Afftc];

    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Aftc => "aftc",
            Algorithm::Pid => "pid",
            Algorithm::Afftc => "afftc",
        }
    }

    pub fn from_index(i: i64) -> Option<Self> {
        Self::ALL.into_iter().find(|a| *a as i64 == i)
    }

    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL
            .into_iter()
            .find(|a| a.name().eq_ignore_ascii_case(s))
    }
}

/// Every controller parameter of a scenario: the algorithm, its gains, the bounds, the
/// reference and the nominal model M₀, C₀, G₀.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    pub algorithm: Algorithm,
    pub reference: ReferenceParams,
    pub bounds: FunnelParams,
    /// Nominal model used by AFTC (M₀, C₀, G₀) and AFFTC (M₀): mass factor 1.
    pub nominal: RobotParams,
    pub aftc: AftcParams,
    pub pid: PidParams,
    pub afftc: AfftcParams,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            algorithm: Algorithm::Aftc,
            reference: ReferenceParams::default(),
            bounds: FunnelParams::default(),
            nominal: RobotParams::default(),
            aftc: AftcParams::default(),
            pid: PidParams::default(),
            afftc: AfftcParams::default(),
        }
    }
}

impl ControllerParams {
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        self.reference.validate(&path(prefix, "reference"))?;
        self.bounds.validate(&path(prefix, "bounds"))?;
        self.nominal.validate(&path(prefix, "nominal"))?;
        self.aftc.validate(&path(prefix, "aftc"))?;
        self.pid.validate(&path(prefix, "pid"))?;
        self.afftc.validate(&path(prefix, "afftc"))
    }
}

#[derive(Debug, Clone)]
enum Law {
    Aftc(Aftc),
    Pid(Pid),
    Afftc(Afftc),
}

/// A controller slot: the chosen law and where its reference comes from.
#[derive(Debug, Clone)]
pub struct ControlUnit {
    law: Law,
    reference: Reference,
    params: ControllerParams,
}

impl ControlUnit {
    pub fn new(params: &ControllerParams) -> Result<Self, ParamError> {
        params.validate("controller")?;
        let law = match params.algorithm {
            Algorithm::Aftc => Law::Aftc(Aftc::new(&params.aftc, &params.bounds, &params.nominal)),
            Algorithm::Pid => Law::Pid(Pid::new(&params.pid, &params.bounds)),
            Algorithm::Afftc => {
                Law::Afftc(Afftc::new(&params.afftc, &params.bounds, &params.nominal))
            }
        };
        Ok(Self {
            law,
            reference: Reference::Trajectory(params.reference),
            params: *params,
        })
    }

    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    pub fn algorithm(&self) -> Algorithm {
        self.params.algorithm
    }

    fn law(&mut self) -> &mut dyn Controller {
        match &mut self.law {
            Law::Aftc(c) => c,
            Law::Pid(c) => c,
            Law::Afftc(c) => c,
        }
    }

    fn law_ref(&self) -> &dyn Controller {
        match &self.law {
            Law::Aftc(c) => c,
            Law::Pid(c) => c,
            Law::Afftc(c) => c,
        }
    }

    /// Replaces the built-in trajectory by a point the caller updates before each sample.
    pub fn set_reference(&mut self, reference: Reference) {
        self.reference = reference;
    }

    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    pub fn sample(&mut self, t: f64, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> Vector2<f64> {
        let r = self.reference.at(t);
        self.law().sample(t, q, q_dot, &r)
    }

    pub fn advance(&mut self, h: f64) -> Result<(), NotSampled> {
        self.law().advance(h)
    }

    pub fn signals(&self) -> &Signals {
        self.law_ref().signals()
    }

    pub fn counters(&self) -> &Counters {
        self.law_ref().counters()
    }

    pub fn reset(&mut self) {
        self.law().reset();
        self.reference = Reference::Trajectory(self.params.reference);
    }
}

impl Snapshot for ControlUnit {
    fn save(&self, w: &mut Writer) {
        w.u64(self.params.algorithm as u64);
        match &self.law {
            Law::Aftc(c) => c.save(w),
            Law::Pid(c) => c.save(w),
            Law::Afftc(c) => c.save(w),
        }
        match self.reference {
            Reference::Trajectory(_) => w.bool(false),
            Reference::External(p) => {
                w.bool(true);
                for v in [p.q, p.q_dot, p.q_ddot] {
                    w.f64s(v.as_slice());
                }
            }
        }
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        if r.u64()? != self.params.algorithm as u64 {
            return Err(SnapshotError::Invalid(
                "state was saved by a different algorithm",
            ));
        }
        match &mut self.law {
            Law::Aftc(c) => c.load(r)?,
            Law::Pid(c) => c.load(r)?,
            Law::Afftc(c) => c.load(r)?,
        }
        self.reference = if r.bool()? {
            let mut p = RefPoint::default();
            for v in [&mut p.q, &mut p.q_dot, &mut p.q_ddot] {
                r.f64s(v.as_mut_slice())?;
            }
            Reference::External(p)
        } else {
            Reference::Trajectory(self.params.reference)
        };
        Ok(())
    }
}

/// Funnel quantities every law reports (bounds, μ, bound-ok); returns the barrier for λ.
fn report_funnel(s: &mut Signals, f: &funnel::FunnelPoint, e1: &Vector2<f64>) -> funnel::Barrier {
    let bar = f.barrier(e1);
    s.e1 = *e1;
    s.k_b = f.b.k;
    s.k_c = f.c.k;
    s.mu = bar.mu;
    s.bound_ok = (0..2).all(|i| f.b.k[i] < e1[i] && e1[i] < f.c.k[i]);
    bar
}

/// A restored adaptive state must be finite, or every later sample would be NaN.
fn finite<'a>(mut values: impl Iterator<Item = &'a f64>) -> Result<(), SnapshotError> {
    if values.all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(SnapshotError::Invalid("non-finite controller state"))
    }
}

/// Counts a committed sample.
fn count(c: &mut Counters, s: &Signals, clamped: bool) {
    c.samples += 1;
    c.outside_bounds += u64::from(!s.bound_ok);
    c.barrier_clamps += u64::from(clamped);
}
