//! What the plant exposes: `CrfPlantState` (its dynamic state) and `CrfPlantOutputs`
//! (diagnostics at the current time). Index 0 is theta, 1 is phi.

use crate::robot::{Plant, PlantOutputs};

/// The plant's dynamic state.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrfPlantState {
    /// Time, s.
    pub t: f64,
    /// [theta, phi], rad.
    pub q: [f64; 2],
    /// [dtheta/dt, dphi/dt], rad/s.
    pub q_dot: [f64; 2],
    /// Force u_F held over the last step, as commanded (before the actuator limit), N.
    pub u_f: [f64; 2],
}

impl From<&Plant> for CrfPlantState {
    fn from(p: &Plant) -> Self {
        let pair = |v: nalgebra::Vector2<f64>| [v[0], v[1]];
        Self {
            t: p.time(),
            q: pair(p.q()),
            q_dot: pair(p.q_dot()),
            u_f: pair(p.held_input()),
        }
    }
}

/// Plant diagnostics at its current time and state, with the force held over the step that
/// ended there.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrfPlantOutputs {
    /// Applied force u = rho sat(u_F) + bias (6), N.
    pub u: [f64; 2],
    /// True disturbance d, N.
    pub d: [f64; 2],
    /// True lumped term Delta xi of (7), N.
    pub xi: [f64; 2],
    /// Friction F_b, N.
    pub friction: [f64; 2],
    /// True acceleration, rad/s^2.
    pub q_ddot: [f64; 2],
    /// Actuator gain rho (1 while healthy).
    pub rho: [f64; 2],
    /// Actuator bias, N (0 while healthy).
    pub bias: [f64; 2],
}

impl CrfPlantOutputs {
    pub(crate) fn of(p: &Plant) -> Self {
        let o: PlantOutputs = p.outputs();
        let f = p.fault_state();
        let pair = |v: nalgebra::Vector2<f64>| [v[0], v[1]];
        Self {
            u: pair(o.u),
            d: pair(o.d),
            xi: pair(o.xi),
            friction: pair(o.friction),
            q_ddot: pair(o.q_ddot),
            rho: pair(f.rho),
            bias: pair(f.bias),
        }
    }
}
