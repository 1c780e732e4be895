//! The "true" plant (1)-(2), (6): M q̈ + C q̇ + G + F_b + d = ρ u_F + ς, with M, C, G the nominal
//! model scaled by a mass factor (ΔM, ΔC, ΔG), integrated by RK4 with the input held (ZOH).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::disturbance::DisturbanceParams;
use super::dynamics::Dynamics;
use super::faults::{FaultParams, FaultState};
use super::friction::FrictionParams;
use super::params::RobotParams;
use crate::params::{self, ParamError, ParamResult, path};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantParams {
    pub robot: RobotParams,
    /// True masses and inertias = nominal × this factor (model.md §5); K_e is not scaled.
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
    /// Largest RK4 step inside one communication step, s.
    pub internal_step: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            robot: RobotParams::default(),
            mass_factor: 1.2,
            friction: FrictionParams::default(),
            disturbance: DisturbanceParams::default(),
            faults: FaultParams::default(),
            actuator_limit_enabled: true,
            actuator_limit: [50.0, 50.0],
            q0: [0.0, 0.0],
            q_dot0: [0.0, 0.0],
            internal_step: 1e-4,
        }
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
}

/// Applied force and disturbance at one instant.
struct Forcing {
    u: Vector2<f64>,
    d: Vector2<f64>,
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

    /// The time-only part of the right-hand side: ρ, ς and d at t (`active`: fault side).
    #[inline(always)]
    fn forcing(&self, t: f64, active: bool) -> Forcing {
        let p = &self.params;
        let f = p.faults.state(t, active);
        Forcing {
            u: f.apply(&self.u_sat),
            d: p.disturbance.at(t),
        }
    }

    /// q̈ of the true plant under the held input and the forcing at that instant.
    #[inline(always)]
    fn accel(&self, f: &Forcing, q: &Vector2<f64>, q_dot: &Vector2<f64>) -> Vector2<f64> {
        let terms = self.truth.terms(q[0], q[1]);
        let rhs = f.u
            - terms.coriolis_times(q_dot, q_dot)
            - terms.gravity()
            - self.params.friction.force(q, q_dot)
            - f.d;
        terms.solve(&rhs)
    }

    /// Advances from `t0` over `h` with u_F held, landing exactly on t0 + h and on the fault
    /// onset if it lies inside.
    pub fn step(&mut self, t0: f64, h: f64, u_f: Vector2<f64>) {
        self.u_f = u_f;
        self.u_sat = self.saturate(u_f);
        self.t = t0;
        let t1 = t0 + h;
        let faults = self.params.faults;
        let tol = SLACK * h.abs().max(f64::EPSILON);
        if faults.enabled && faults.onset > t0 + tol && faults.onset < t1 - tol {
            self.integrate(t0, faults.onset, false);
            self.integrate(faults.onset, t1, true);
        } else {
            // A segment starting within `tol` of the onset is on its faulty side.
            let active = faults.enabled && t0 >= faults.onset - tol;
            self.integrate(t0, t1, active);
        }
        self.t = t1;
    }

    fn integrate(&mut self, ta: f64, tb: f64, active: bool) {
        let len = tb - ta;
        if len <= 0.0 {
            return;
        }
        let n = ((len / self.params.internal_step) * (1.0 - SLACK))
            .ceil()
            .max(1.0);
        let hs = len / n;
        let (mut q, mut v) = (self.q, self.q_dot);
        // ρ, ς, d depend on time only: two new evaluations per step, the end one reused.
        let mut f_start = self.forcing(ta, active);
        for i in 0..n as u64 {
            let t = ta + i as f64 * hs;
            let f_mid = self.forcing(t + 0.5 * hs, active);
            let f_end = self.forcing(ta + (i + 1) as f64 * hs, active);
            let a1 = self.accel(&f_start, &q, &v);
            let (q2, v2) = (q + v * (0.5 * hs), v + a1 * (0.5 * hs));
            let a2 = self.accel(&f_mid, &q2, &v2);
            let (q3, v3) = (q + v2 * (0.5 * hs), v + a2 * (0.5 * hs));
            let a3 = self.accel(&f_mid, &q3, &v3);
            let (q4, v4) = (q + v3 * hs, v + a3 * hs);
            let a4 = self.accel(&f_end, &q4, &v4);
            f_start = f_end;
            q += (v + (v2 + v3) * 2.0 + v4) * (hs / 6.0);
            v += (a1 + (a2 + a3) * 2.0 + a4) * (hs / 6.0);
        }
        self.q = q;
        self.q_dot = v;
    }

    /// Applied force, disturbance, friction and the true Δξ at the current time and state.
    pub fn outputs(&self) -> PlantOutputs {
        let p = &self.params;
        let t = self.t;
        let active = p.faults.active_at(t);
        let q_ddot = self.accel(&self.forcing(t, active), &self.q, &self.q_dot);
        let d = p.disturbance.at(t);
        let nominal = self.nominal.terms(self.q[0], self.q[1]);
        // (7): M₀q̈ = u_F − C₀q̇ − G₀ − Δξ − d, solved for Δξ with the true q̈.
        let xi = self.u_f
            - nominal.mass() * q_ddot
            - nominal.coriolis_times(&self.q_dot, &self.q_dot)
            - nominal.gravity()
            - d;
        PlantOutputs {
            u: p.faults.state(t, active).apply(&self.u_sat),
            d,
            xi,
            friction: p.friction.force(&self.q, &self.q_dot),
            q_ddot,
        }
    }

    /// ρ and ς at the current time.
    pub fn fault_state(&self) -> FaultState {
        let f = &self.params.faults;
        f.state(self.t, f.active_at(self.t))
    }
}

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
