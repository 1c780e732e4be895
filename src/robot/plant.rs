//! The "true" plant (1)-(2), (6): M q̈ + C q̇ + G + F_b + d = ρ u_F + ς, with M, C, G the nominal
//! model scaled by a mass factor (ΔM, ΔC, ΔG), integrated by RK6 (or RK4) with the input held
//! (ZOH).

#[cfg(not(feature = "std"))]
use crate::math::Real;
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::disturbance::{DisturbanceParams, HARMONICS, Harmonic};
use super::dynamics::{Dynamics, Terms};
use super::faults::{FaultParams, FaultPhase, FaultState};
use super::friction::FrictionParams;
use super::integrator::{Integrator, rk6};
use super::params::RobotParams;
use crate::params::{self, ParamError, ParamResult, path};

/// Most sub-steps one `Plant::step` may take: 1000 s at the default 1 ms internal step, about
/// 0.5 s of CPU (RK6).
pub const MAX_SUBSTEPS: f64 = 1e6;

/// A step refused by `Plant::check_step`. Formats without allocating (the C API's error path).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepTooLong {
    pub h: f64,
    pub internal_step: f64,
}

impl core::fmt::Display for StepTooLong {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "a step of {:e} s needs {:.3e} internal steps of internal_step = {:e} s (at most {MAX_SUBSTEPS:e} per step): take shorter steps",
            self.h,
            (self.h / self.internal_step).ceil(),
            self.internal_step
        )
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantParams {
    pub robot: RobotParams,
    /// True masses and inertias = nominal × this factor (docs/model.md §5); K_e is not scaled.
    pub mass_factor: f64,
    pub friction: FrictionParams,
    pub disturbance: DisturbanceParams,
    pub faults: FaultParams,
    /// Saturate the commanded force at the actuators: |u_Fᵢ| ≤ `actuator_limit[i]`.
    pub actuator_limit_enabled: bool,
    /// Actuator force range, N (assumed; the paper prints none).
    pub actuator_limit: [f64; 2],
    /// Initial [θ, φ], rad.
    pub q0: [f64; 2],
    /// Initial [θ̇, φ̇], rad/s.
    pub q_dot0: [f64; 2],
    /// Integration scheme (docs/model.md §6).
    pub integrator: Integrator,
    /// Largest integrator step inside one communication step, s.
    pub internal_step: f64,
}

impl PlantParams {
    /// The defaults as a constant, which the FMU variable tables read their start values from.
    pub const DEFAULT: Self = Self {
        robot: RobotParams::DEFAULT,
        mass_factor: 1.2,
        friction: FrictionParams::DEFAULT,
        disturbance: DisturbanceParams::DEFAULT,
        faults: FaultParams::DEFAULT,
        actuator_limit_enabled: true,
        actuator_limit: [50.0, 50.0],
        q0: [0.0, 0.0],
        q_dot0: [0.0, 0.0],
        integrator: Integrator::Rk6,
        internal_step: 1e-3,
    };
}

impl Default for PlantParams {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl PlantParams {
    pub fn validate(&self, prefix: &str) -> ParamResult {
        self.robot.validate(&path(prefix, "robot"))?;
        params::positive(prefix, "mass_factor", self.mass_factor)?;
        self.friction.validate(&path(prefix, "friction"))?;
        self.disturbance.validate(&path(prefix, "disturbance"))?;
        self.faults.validate(&path(prefix, "faults"))?;
        params::each(
            prefix,
            "actuator_limit",
            &self.actuator_limit,
            params::positive,
        )?;
        params::each(prefix, "q0", &self.q0, params::finite)?;
        params::each(prefix, "q_dot0", &self.q_dot0, params::finite)?;
        params::positive(prefix, "internal_step", self.internal_step)
    }
}

/// What the plant reports at a communication point besides its state. Evaluated at the current
/// time and state with the force held over the step that ended there, so none of it depends on
/// the input set for the next step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantOutputs {
    /// Applied force u = ρ sat(u_F) + ς (6), N.
    pub u: Vector2<f64>,
    /// True disturbance d, N.
    pub d: Vector2<f64>,
    /// True lumped term Δξ = (I − ρ)u_F − ς + ΔH of (7) for the commanded u_F, N (an active
    /// actuator limit shows up here too, as the controller cannot tell it from a fault).
    pub xi: Vector2<f64>,
    /// Friction F_b, N.
    pub friction: Vector2<f64>,
    /// True acceleration, rad/s².
    pub q_ddot: Vector2<f64>,
}

#[derive(Debug, Clone)]
pub struct Plant {
    params: PlantParams,
    truth: Dynamics,
    nominal: Dynamics,
    t: f64,
    q: Vector2<f64>,
    q_dot: Vector2<f64>,
    /// u_F held over the last step, as commanded.
    u_f: Vector2<f64>,
    /// The same after the actuator limit: what the faulty actuator receives.
    u_sat: Vector2<f64>,
    sources: Sources,
    last: Option<LastForcing>,
}

/// The time harmonics of the forcing, in this order: ρ's (5), d's (1) for θ, then for φ.
const FAULT: usize = 0;
const THETA: usize = 1;
const PHI: usize = THETA + HARMONICS;
const SOURCES: usize = PHI + HARMONICS;
const UNUSED: usize = usize::MAX;

/// Which time harmonics a forcing evaluation needs, and which can share one sin/cos: the
/// paper's ρ(t) and d(t) use ω = 1 three times. Same ω, same product ω t, same result, so
/// sharing changes no bit.
#[derive(Debug, Clone, Copy)]
struct Sources {
    omega: [f64; SOURCES],
    /// Per fault side (healthy, faulty) and harmonic: [`UNUSED`], its own index (evaluate),
    /// or the lower index of a harmonic with the same ω (copy).
    take: [[usize; SOURCES]; 2],
}

impl Sources {
    fn new(p: &PlantParams) -> Self {
        let d = &p.disturbance;
        let mut omega = [p.faults.rho_omega; SOURCES];
        let mut used = [false; SOURCES];
        for k in 0..HARMONICS {
            for (first, h) in [(THETA, &d.theta[k]), (PHI, &d.phi[k])] {
                omega[first + k] = h.omega;
                // `Harmonic::at` skips a term without amplitude.
                used[first + k] = d.enabled && !(h.sin == 0.0 && h.cos == 0.0);
            }
        }
        let mut take = [[UNUSED; SOURCES]; 2];
        for (active, plan) in take.iter_mut().enumerate() {
            used[FAULT] = active == 1;
            for k in (0..SOURCES).filter(|&k| used[k]) {
                let same = |j: &usize| used[*j] && omega[*j].to_bits() == omega[k].to_bits();
                plan[k] = (0..k).find(same).unwrap_or(k);
            }
        }
        Self { omega, take }
    }
}

/// Applied force and disturbance at one instant.
struct Forcing {
    u: Vector2<f64>,
    d: Vector2<f64>,
}

/// ρ, ς and d at one instant: what the forcing depends on besides the held input.
#[derive(Debug, Clone, Copy)]
struct TimeForcing {
    state: FaultState,
    d: Vector2<f64>,
}

/// The last time forcing `integrate` evaluated, at the end of its last step, and for which
/// time and fault phase: the next step starts there and `outputs` reports there.
#[derive(Debug, Clone, Copy)]
struct LastForcing {
    t: f64,
    phase: FaultPhase,
    at: TimeForcing,
}

/// Relative slack when deciding how many RK4 steps a step needs and whether it straddles the
/// fault onset: 1 ms / 0.1 ms is 10.000000000000002 in floating point, which must mean 10.
const SLACK: f64 = 1e-9;

impl Plant {
    pub fn new(params: PlantParams) -> Result<Self, ParamError> {
        params.validate("plant")?;
        Ok(Self {
            truth: Dynamics::new(&params.robot, params.mass_factor),
            nominal: Dynamics::new(&params.robot, 1.0),
            t: 0.0,
            q: params.q0.into(),
            q_dot: params.q_dot0.into(),
            u_f: Vector2::zeros(),
            u_sat: Vector2::zeros(),
            sources: Sources::new(&params),
            last: None,
            params,
        })
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// Back to the initial state at t = 0.
    pub fn reset(&mut self) {
        self.t = 0.0;
        self.q = self.params.q0.into();
        self.q_dot = self.params.q_dot0.into();
        self.u_f = Vector2::zeros();
        self.u_sat = Vector2::zeros();
    }

    pub fn time(&self) -> f64 {
        self.t
    }
    pub fn q(&self) -> Vector2<f64> {
        self.q
    }
    pub fn q_dot(&self) -> Vector2<f64> {
        self.q_dot
    }
    pub fn held_input(&self) -> Vector2<f64> {
        self.u_f
    }
    pub fn true_dynamics(&self) -> &Dynamics {
        &self.truth
    }
    pub fn nominal_dynamics(&self) -> &Dynamics {
        &self.nominal
    }

    /// Overwrites the dynamic state (used by state restore).
    pub fn set_state(&mut self, t: f64, q: Vector2<f64>, q_dot: Vector2<f64>, u_f: Vector2<f64>) {
        self.t = t;
        self.q = q;
        self.q_dot = q_dot;
        self.u_f = u_f;
        self.u_sat = self.saturate(u_f);
    }

    /// The actuator's force range applied to a command.
    pub fn saturate(&self, u_f: Vector2<f64>) -> Vector2<f64> {
        let p = &self.params;
        if !p.actuator_limit_enabled {
            return u_f;
        }
        Vector2::new(
            u_f[0].clamp(-p.actuator_limit[0], p.actuator_limit[0]),
            u_f[1].clamp(-p.actuator_limit[1], p.actuator_limit[1]),
        )
    }

    /// The time-only part of the right-hand side: ρ, ς and d at t in fault phase `phase`.
    /// Term for term `FaultParams::state` and `DisturbanceParams::at`, with the sin/cos of
    /// harmonics that share ω evaluated once.
    #[inline(always)]
    fn time_forcing(&self, t: f64, phase: FaultPhase) -> TimeForcing {
        let p = &self.params;
        let take = &self.sources.take[usize::from(phase.faulty)];
        let (mut sin, mut cos) = ([0.0; SOURCES], [0.0; SOURCES]);
        for k in 0..SOURCES {
            match take[k] {
                UNUSED => {}
                j if j == k => (sin[k], cos[k]) = crate::trig::sin_cos(self.sources.omega[k] * t),
                j => (sin[k], cos[k]) = (sin[j], cos[j]),
            }
        }
        let mut state = if phase.faulty {
            let f = &p.faults;
            let (s, c) = (sin[FAULT], cos[FAULT]);
            let rho =
                |i: usize| f.rho_mean[i] + f.rho_sin_amplitude[i] * s + f.rho_cos_amplitude[i] * c;
            FaultState {
                rho: Vector2::new(rho(0), rho(1)),
                bias: Vector2::new(f.bias[0], f.bias[1]),
            }
        } else {
            FaultState::HEALTHY
        };
        p.faults.apply_stuck(&mut state, phase);
        let d = if p.disturbance.enabled {
            let sum = |h: &[Harmonic; HARMONICS], first: usize| {
                let term = |(k, x): (usize, &Harmonic)| {
                    if x.sin == 0.0 && x.cos == 0.0 {
                        return 0.0;
                    }
                    x.sin * sin[first + k] + x.cos * cos[first + k]
                };
                h.iter().enumerate().map(term).sum::<f64>()
            };
            Vector2::new(
                sum(&p.disturbance.theta, THETA),
                sum(&p.disturbance.phi, PHI),
            )
        } else {
            Vector2::zeros()
        };
        TimeForcing { state, d }
    }

    /// The same, reused from the last step's end when it is the very same instant.
    #[inline(always)]
    fn time_forcing_at(&self, t: f64, phase: FaultPhase) -> TimeForcing {
        match self.last {
            Some(l) if l.t.to_bits() == t.to_bits() && l.phase == phase => l.at,
            _ => self.time_forcing(t, phase),
        }
    }

    /// Applied force u = ρ sat(u_F) + ς (6) and d.
    #[inline(always)]
    fn forcing(&self, f: &TimeForcing) -> Forcing {
        Forcing {
            u: f.state.apply(&self.u_sat),
            d: f.d,
        }
    }

    /// q̈ of the true plant under the held input and the forcing at that instant, with M, M′
    /// and G at q already evaluated: (1) solved for q̈.
    #[inline(always)]
    fn accel(
        &self,
        terms: &Terms,
        f: &Forcing,
        friction: &Vector2<f64>,
        q_dot: &Vector2<f64>,
    ) -> Vector2<f64> {
        let rhs = f.u - terms.coriolis_times(q_dot, q_dot) - terms.gravity() - friction - f.d;
        terms.solve(&rhs)
    }

    /// [`Plant::accel`] at a stage (q, q̇).
    #[inline(always)]
    fn stage(
        &self,
        terms: &Terms,
        f: &Forcing,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
    ) -> Vector2<f64> {
        self.accel(terms, f, &self.params.friction.force(q, q_dot), q_dot)
    }

    /// Whether `step` can take `h` in bounded time: it takes ⌈h / internal_step⌉ sub-steps,
    /// so an unbounded h (say 1e300) would keep the caller's thread busy for ever. The adapters
    /// (FMU, C API) refuse such a step before anything moves.
    pub fn check_step(&self, h: f64) -> Result<(), StepTooLong> {
        let internal_step = self.params.internal_step;
        if h / internal_step > MAX_SUBSTEPS {
            Err(StepTooLong { h, internal_step })
        } else {
            Ok(())
        }
    }

    /// Advances from `t0` over `h` with u_F held, landing exactly on t0 + h and on every fault
    /// switch (onset, recovery, stuck window) that lies inside.
    pub fn step(&mut self, t0: f64, h: f64, u_f: Vector2<f64>) {
        self.u_f = u_f;
        self.u_sat = self.saturate(u_f);
        self.t = t0;
        let t1 = t0 + h;
        let faults = self.params.faults;
        let tol = SLACK * h.abs().max(f64::EPSILON);
        let (mut switches, n) = faults.switches();
        let inside = &mut switches[..n];
        // Unstable is enough: values equal under total_cmp have the same bits.
        inside.sort_unstable_by(f64::total_cmp);
        let mut ta = t0;
        for &tb in inside.iter() {
            // A switch within `tol` of a segment end is that end (rounding of k·T).
            if tb > ta + tol && tb < t1 - tol {
                self.integrate(ta, tb, faults.phase_at(ta, tol));
                ta = tb;
            }
        }
        // A segment starting within `tol` of a switch is on its far side.
        self.integrate(ta, t1, faults.phase_at(ta, tol));
        self.t = t1;
    }

    /// Equal sub-steps of at most `internal_step` from `ta` to `tb`, in one fault phase.
    fn integrate(&mut self, ta: f64, tb: f64, phase: FaultPhase) {
        let len = tb - ta;
        if len <= 0.0 {
            return;
        }
        let n = ((len / self.params.internal_step) * (1.0 - SLACK))
            .ceil()
            .max(1.0);
        let hs = len / n;
        // ρ, ς, d depend on time only: the sub-step's start reuses the last one's end.
        let tf = self.time_forcing_at(ta, phase);
        let tf_end = match self.params.integrator {
            Integrator::Rk6 => self.rk6(ta, hs, n as u64, phase, tf),
            Integrator::Rk4 => self.rk4(ta, hs, n as u64, phase, tf),
        };
        self.last = Some(LastForcing {
            t: ta + n * hs,
            phase,
            at: tf_end,
        });
    }

    /// n RK6 steps of `hs` from `ta` (the tableau of `integrator::rk6`); returns the time forcing
    /// at the end.
    fn rk6(&mut self, ta: f64, hs: f64, n: u64, phase: FaultPhase, tf: TimeForcing) -> TimeForcing {
        use rk6::*;
        let (mut q, mut v) = (self.q, self.q_dot);
        let mut tf_end = tf;
        for i in 0..n {
            let t = ta + i as f64 * hs;
            // Four new instants per step: c = 1/3, 2/3, 1/2 and 1 (c₄ = c₂, c₆ = c₅).
            let f1 = self.forcing(&tf_end);
            let f2 = self.forcing(&self.time_forcing(t + C2 * hs, phase));
            let f3 = self.forcing(&self.time_forcing(t + C3 * hs, phase));
            let f5 = self.forcing(&self.time_forcing(t + C5 * hs, phase));
            tf_end = self.time_forcing(ta + (i + 1) as f64 * hs, phase);
            let f7 = self.forcing(&tf_end);
            let at = |f: &Forcing, q: Vector2<f64>, v: Vector2<f64>| {
                let terms = self.truth.terms(q[0], q[1]);
                self.stage(&terms, f, &q, &v)
            };
            let (q1, v1) = (q, v);
            let a1 = at(&f1, q1, v1);
            let (q2, v2) = (q + v1 * (A21 * hs), v + a1 * (A21 * hs));
            let a2 = at(&f2, q2, v2);
            let (q3, v3) = (q + v2 * (A32 * hs), v + a2 * (A32 * hs));
            let a3 = at(&f3, q3, v3);
            let comb4 = |x1: Vector2<f64>, x2, x3| (x1 * A4[0] + x2 * A4[1] + x3 * A4[2]) * hs;
            let (q4, v4) = (q + comb4(v1, v2, v3), v + comb4(a1, a2, a3));
            let a4 = at(&f2, q4, v4);
            let comb5 = |x1: Vector2<f64>, x2, x3, x4| {
                (x1 * A5[0] + x2 * A5[1] + x3 * A5[2] + x4 * A5[3]) * hs
            };
            let (q5, v5) = (q + comb5(v1, v2, v3, v4), v + comb5(a1, a2, a3, a4));
            let a5 = at(&f5, q5, v5);
            let comb6 = |x2: Vector2<f64>, x3, x4, x5| {
                (x2 * A6[0] + x3 * A6[1] + x4 * A6[2] + x5 * A6[3]) * hs
            };
            let (q6, v6) = (q + comb6(v2, v3, v4, v5), v + comb6(a2, a3, a4, a5));
            let a6 = at(&f5, q6, v6);
            let comb7 = |x1: Vector2<f64>, x2, x3, x4, x6| {
                (x1 * A7[0] + x2 * A7[1] + x3 * A7[2] + x4 * A7[3] + x6 * A7[4]) * hs
            };
            let (q7, v7) = (q + comb7(v1, v2, v3, v4, v6), v + comb7(a1, a2, a3, a4, a6));
            let a7 = at(&f7, q7, v7);
            let weigh = |x1: Vector2<f64>, x3, x4, x5, x6, x7| {
                ((x1 + x7) * B17 + (x3 + x4) * B34 + (x5 + x6) * B56) * hs
            };
            q += weigh(v1, v3, v4, v5, v6, v7);
            v += weigh(a1, a3, a4, a5, a6, a7);
        }
        self.q = q;
        self.q_dot = v;
        tf_end
    }

    /// n classical RK4 steps of `hs` from `ta`; returns the time forcing at the end.
    fn rk4(&mut self, ta: f64, hs: f64, n: u64, phase: FaultPhase, tf: TimeForcing) -> TimeForcing {
        let (mut q, mut v) = (self.q, self.q_dot);
        let mut tf_end = tf;
        let mut f_start = self.forcing(&tf_end);
        for i in 0..n {
            let t = ta + i as f64 * hs;
            let f_mid = self.forcing(&self.time_forcing(t + 0.5 * hs, phase));
            tf_end = self.time_forcing(ta + (i + 1) as f64 * hs, phase);
            let f_end = self.forcing(&tf_end);
            // M, C, G depend on q only, and RK4 knows the stage positions two at a time:
            // q₁ = q and q₂ = q + v h/2 at once, q₃ and q₄ once a₂ is known.
            let q2 = q + v * (0.5 * hs);
            let [m1, m2] = self.truth.terms_pair([q[0], q2[0]], [q[1], q2[1]]);
            let a1 = self.stage(&m1, &f_start, &q, &v);
            let v2 = v + a1 * (0.5 * hs);
            let a2 = self.stage(&m2, &f_mid, &q2, &v2);
            let (q3, v3) = (q + v2 * (0.5 * hs), v + a2 * (0.5 * hs));
            let q4 = q + v3 * hs;
            let [m3, m4] = self.truth.terms_pair([q3[0], q4[0]], [q3[1], q4[1]]);
            let a3 = self.stage(&m3, &f_mid, &q3, &v3);
            let v4 = v + a3 * hs;
            let a4 = self.stage(&m4, &f_end, &q4, &v4);
            f_start = f_end;
            q += (v + (v2 + v3) * 2.0 + v4) * (hs / 6.0);
            v += (a1 + (a2 + a3) * 2.0 + a4) * (hs / 6.0);
        }
        self.q = q;
        self.q_dot = v;
        tf_end
    }

    /// q̈ of the true plant at (t, q, q̇) in fault phase `phase` under the command `u_f`: the
    /// right-hand side `step` integrates, term for term, for a solver of the importer's (Model
    /// Exchange). The phase is the caller's, so that at a switch instant the left limit (before
    /// the event) and the right limit (after it) are both available.
    pub fn acceleration(
        &self,
        t: f64,
        phase: FaultPhase,
        q: &Vector2<f64>,
        q_dot: &Vector2<f64>,
        u_f: &Vector2<f64>,
    ) -> Vector2<f64> {
        let tf = self.time_forcing(t, phase);
        let f = Forcing {
            u: tf.state.apply(&self.saturate(*u_f)),
            d: tf.d,
        };
        self.stage(&self.truth.terms(q[0], q[1]), &f, q, q_dot)
    }

    /// Applied force, disturbance, friction and the true Δξ at the current time and state.
    pub fn outputs(&self) -> PlantOutputs {
        self.outputs_in(self.params.faults.phase_at(self.t, 0.0))
    }

    /// [`Plant::outputs`] in a given fault phase (Model Exchange keeps the phase as a discrete
    /// state, switched at the events).
    pub fn outputs_in(&self, phase: FaultPhase) -> PlantOutputs {
        let p = &self.params;
        let t = self.t;
        let (q, q_dot) = (&self.q, &self.q_dot);
        let f = self.forcing(&self.time_forcing_at(t, phase));
        let friction = p.friction.force(q, q_dot);
        let q_ddot = self.accel(&self.truth.terms(q[0], q[1]), &f, &friction, q_dot);
        let nominal = self.nominal.terms(q[0], q[1]);
        // (7): M₀q̈ = u_F − C₀q̇ − G₀ − Δξ − d, solved for Δξ with the true q̈.
        let xi = self.u_f
            - nominal.mass() * q_ddot
            - nominal.coriolis_times(q_dot, q_dot)
            - nominal.gravity()
            - f.d;
        PlantOutputs {
            u: f.u,
            d: f.d,
            xi,
            friction,
            q_ddot,
        }
    }

    /// The first switch of the fault schedule after `t` (onset, end, stuck window): the next
    /// time event of Model Exchange.
    pub fn next_switch(&self, t: f64) -> Option<f64> {
        let (switches, n) = self.params.faults.switches();
        switches[..n]
            .iter()
            .copied()
            .filter(|s| *s > t)
            .min_by(f64::total_cmp)
    }

    /// ρ and ς at the current time.
    pub fn fault_state(&self) -> FaultState {
        let f = &self.params.faults;
        f.state(self.t, f.phase_at(self.t, 0.0))
    }
}

#[cfg(feature = "std")]
impl crate::snapshot::Snapshot for Plant {
    fn save(&self, w: &mut crate::snapshot::Writer) {
        w.f64(self.t);
        w.f64s(self.q.as_slice());
        w.f64s(self.q_dot.as_slice());
        w.f64s(self.u_f.as_slice());
    }

    fn load(
        &mut self,
        r: &mut crate::snapshot::Reader<'_>,
    ) -> Result<(), crate::snapshot::SnapshotError> {
        let t = r.f64()?;
        let mut v = [0.0; 6];
        r.f64s(&mut v)?;
        if !t.is_finite() || v.iter().any(|x| !x.is_finite()) {
            return Err(crate::snapshot::SnapshotError::Invalid(
                "non-finite plant state",
            ));
        }
        self.set_state(
            t,
            Vector2::new(v[0], v[1]),
            Vector2::new(v[2], v[3]),
            Vector2::new(v[4], v[5]),
        );
        Ok(())
    }
}
