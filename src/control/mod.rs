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

use crate::params::{ParamError, fail, path};
use crate::robot::RobotParams;
#[cfg(feature = "std")]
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
    /// Commanded force u_F: what the controller outputs, within the output limit when it is on.
    pub u_f: Vector2<f64>,
    /// The law's command before the output limit (equal to `u_f` inside the range).
    pub u_f_raw: Vector2<f64>,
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
    /// Samples whose command the output limit clamped on at least one joint. Counted by the
    /// [`ControlUnit`] (the laws leave it 0) and saved with it, not with the law.
    pub output_limited: u64,
}

#[cfg(feature = "std")]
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
            output_limited: 0,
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

crate::enumeration::declare! {
    /// The algorithm in a controller slot; the numbers are the FMU's Enumeration items.
    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    pub enum Algorithm: "Algorithm", "Control law in the controller slot";
    C "CrfAlgorithm", "CRF_ALGORITHM_";
    {
        Aftc = 1, "AFTC", "AFTC",
            "The paper's adaptive fault-tolerant control (BLF + FAT + disturbance observer)";
        Pid = 2, "PID", "PID", "PID baseline (docs/equations.md §11)";
        Afftc = 3, "AFFTC", "AFFTC",
            "Adaptive fuzzy fault-tolerant baseline, completion of docs/equations.md §12";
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
    /// Range of the u_F the controller outputs, whatever the algorithm.
    pub output_limit: OutputLimit,
}

impl ControllerParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        algorithm: Algorithm::Aftc,
        reference: ReferenceParams::DEFAULT,
        bounds: FunnelParams::DEFAULT,
        nominal: RobotParams::DEFAULT,
        aftc: AftcParams::DEFAULT,
        pid: PidParams::DEFAULT,
        afftc: AfftcParams::DEFAULT,
        output_limit: OutputLimit::DEFAULT,
    };
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// The range [min, max] the output u_F is clamped to, per joint, for every algorithm: a
/// controller that drives hardware must not emit a force the actuator cannot give (AFTC
/// commands up to 10⁶ N after a bound exit in the campaign). A range, not a symmetric limit:
/// u_F is a force-equivalent push/pull of the backbones, so both signs are forces, and an
/// actuator's push and pull ranges need not be equal. The default ±50 N is the range AFTC's
/// observer anti-windup (`aftc.limit`) and the plant (`actuator_limit`) assume.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputLimit {
    /// Off: u_F is the law's command as computed.
    pub enabled: bool,
    /// Most negative force per joint, N (≤ 0; −inf: no limit on that side).
    pub min: [f64; 2],
    /// Most positive force per joint, N (≥ 0; inf: no limit on that side).
    pub max: [f64; 2],
}

impl OutputLimit {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        enabled: true,
        min: [-50.0, -50.0],
        max: [50.0, 50.0],
    };
}

impl Default for OutputLimit {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl OutputLimit {
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        for i in 0..2 {
            let (lo, hi) = (self.min[i], self.max[i]);
            let field = |f: &str| path(prefix, format_args!("{f}[{i}]"));
            if lo.is_nan() || lo > 0.0 {
                return Err(fail(
                    field("min"),
                    lo,
                    "must be <= 0 (-inf: no lower limit)",
                ));
            }
            if hi.is_nan() || hi < 0.0 {
                return Err(fail(field("max"), hi, "must be >= 0 (inf: no upper limit)"));
            }
            if lo >= hi {
                return Err(fail(
                    field("max"),
                    hi,
                    format_args!(
                        "must be above min[{i}] = {lo}: the range would be a single force"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// u_F within the range, and on which joints the command was clamped. Off, or inside the
    /// range, the command passes unchanged bit for bit.
    #[inline]
    pub fn apply(&self, u: &Vector2<f64>) -> (Vector2<f64>, [bool; 2]) {
        if !self.enabled {
            return (*u, [false; 2]);
        }
        let mut out = *u;
        let mut hit = [false; 2];
        for i in 0..2 {
            // A NaN command stays NaN (clamp would too): the caller's finiteness check reports it.
            out[i] = u[i].clamp(self.min[i], self.max[i]);
            hit[i] = out[i] != u[i] && !u[i].is_nan();
        }
        (out, hit)
    }
}

impl ControllerParams {
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        self.reference.validate(&path(prefix, "reference"))?;
        self.bounds.validate(&path(prefix, "bounds"))?;
        self.nominal.validate(&path(prefix, "nominal"))?;
        self.aftc.validate(&path(prefix, "aftc"))?;
        self.pid.validate(&path(prefix, "pid"))?;
        self.afftc.validate(&path(prefix, "afftc"))?;
        self.output_limit.validate(&path(prefix, "output_limit"))
    }
}

#[derive(Debug, Clone)]
enum Law {
    Aftc(Aftc),
    Pid(Pid),
    Afftc(Afftc),
}

/// A controller slot: the chosen law, where its reference comes from, and the output limit.
///
/// The limit is applied here, once, after the law: the laws' states keep seeing their own
/// command, so the limit adds nothing to their dynamics and a run that never reaches it is the
/// same bit for bit. Each law already sees the force it should: AFTC's observer (32) its command
/// clamped at `aftc.limit` (anti-windup), PID its own `pid.saturate` with conditional
/// integration, and AFFTC's and the FAT adaptation laws use no u_F at all.
#[derive(Debug, Clone)]
pub struct ControlUnit {
    law: Law,
    reference: Reference,
    params: ControllerParams,
    /// The law's signals of the last sample with `u_f` limited and `u_f_raw` the law's command.
    signals: Signals,
    /// The law's counters with `output_limited` from here.
    counters: Counters,
    /// Joints the limit clamped at the last sample, until `advance` commits it.
    pending: Option<[bool; 2]>,
    /// Joints the limit clamped at the last committed sample (episodes for the FMU's events).
    at_limit: [bool; 2],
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
            signals: Signals::default(),
            counters: Counters::default(),
            pending: None,
            at_limit: [false; 2],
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

    /// The output u_F at t: the law's command within the output limit.
    pub fn sample(&mut self, t: f64, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> Vector2<f64> {
        let r = self.reference.at(t);
        let raw = self.law().sample(t, q, q_dot, &r);
        let (u, hit) = self.params.output_limit.apply(&raw);
        self.signals = *self.law_ref().signals();
        self.signals.u_f_raw = raw;
        self.signals.u_f = u;
        self.pending = Some(hit);
        u
    }

    pub fn advance(&mut self, h: f64) -> Result<(), NotSampled> {
        self.law().advance(h)?;
        let hit = self.pending.take().unwrap_or_default();
        let limited = self.counters.output_limited + u64::from(hit[0] || hit[1]);
        self.counters = *self.law_ref().counters();
        self.counters.output_limited = limited;
        self.at_limit = hit;
        Ok(())
    }

    pub fn signals(&self) -> &Signals {
        &self.signals
    }

    pub fn counters(&self) -> &Counters {
        &self.counters
    }

    /// Joints whose command the output limit clamped at the last committed sample.
    pub fn at_limit(&self) -> [bool; 2] {
        self.at_limit
    }

    pub fn reset(&mut self) {
        self.law().reset();
        self.reference = Reference::Trajectory(self.params.reference);
        self.signals = Signals::default();
        self.counters = Counters::default();
        self.pending = None;
        self.at_limit = [false; 2];
    }
}

#[cfg(feature = "std")]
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
        w.u64(self.counters.output_limited);
        w.bool(self.at_limit[0]);
        w.bool(self.at_limit[1]);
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
        let limited = r.u64()?;
        self.at_limit = [r.bool()?, r.bool()?];
        self.counters = *self.law_ref().counters();
        self.counters.output_limited = limited;
        self.pending = None;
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
#[cfg(feature = "std")]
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
