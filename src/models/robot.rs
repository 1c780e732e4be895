//! `ContinuumRobot.fmu`: the true plant (docs/model.md, docs/equations.md §1, §10) as a
//! Co-Simulation slave and a Model Exchange model. Input: the commanded force u_F. Outputs: the
//! joint state and diagnostics. In Co-Simulation they are evaluated at the communication point
//! with the force held over the step that ended there, so that no output depends on the input
//! set for the next step. In Model Exchange the four joint states are the continuous states
//! and the diagnostics follow the input at once: their declared dependencies on u_F are that
//! instant's, which Co-Simulation's held force never contradicts.

use nalgebra::Vector2;

use super::{Events, bind, joint_name, terminals};
use crate::enumeration::Enumeration;
use crate::fmi::model::{
    BuildError, ContinuousState, EventResult, ModelDescription, ModelExchange, Slave,
};
use crate::fmi::terminals::Terminal;
use crate::fmi::variables::{self, variables};
use crate::robot::faults::{FaultPhase, FaultState};
use crate::robot::integrator::Integrator;
use crate::robot::{Plant, PlantOutputs, PlantParams};
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

/// The value reference of a variable of [`VARIABLES`]; a name the table lacks does not compile.
const fn vr(name: &str) -> u32 {
    variables::position(NAMES, TIME_VR, name)
}

pub const U_F1: u32 = vr("u_F1");
pub const U_F2: u32 = vr("u_F2");
pub const THETA: u32 = vr("theta");
pub const PHI: u32 = vr("phi");
pub const THETA_DOT: u32 = vr("theta_dot");
pub const PHI_DOT: u32 = vr("phi_dot");
pub const U1: u32 = vr("u1");
pub const U2: u32 = vr("u2");
pub const D1: u32 = vr("d1");
pub const D2: u32 = vr("d2");
pub const XI1: u32 = vr("xi1");
pub const XI2: u32 = vr("xi2");
pub const F_B1: u32 = vr("F_b1");
pub const F_B2: u32 = vr("F_b2");
pub const DER_THETA: u32 = vr("der(theta)");
pub const DER_PHI: u32 = vr("der(phi)");
pub const DER_THETA_DOT: u32 = vr("der(theta_dot)");
pub const DER_PHI_DOT: u32 = vr("der(phi_dot)");

// `Slave::update_outputs` writes each diagnostic pair at vr and vr + 1, and
// `update_requested_outputs` takes THETA..=PHI_DOT to be exactly the joint state.
const _: () = assert!(U2 == U1 + 1 && D2 == D1 + 1 && XI2 == XI1 + 1 && F_B2 == F_B1 + 1);
const _: () = assert!(D1 == U2 + 1 && XI1 == D2 + 1 && F_B1 == XI2 + 1);
const _: () = assert!(PHI == THETA + 1 && THETA_DOT == PHI + 1 && PHI_DOT == THETA_DOT + 1);

const NONE: &[u32] = &[];
/// What the dynamics of each joint read (Model Exchange): its own command and every state, M,
/// C and G being functions of both angles and rates for a general gravity direction (M is
/// diagonal, so a joint never reads the other's command).
const DYNAMICS1: &[u32] = &[U_F1, THETA, PHI, THETA_DOT, PHI_DOT];
const DYNAMICS2: &[u32] = &[U_F2, THETA, PHI, THETA_DOT, PHI_DOT];

variables! {
    pub static VARIABLES, const NAMES from PlantParams, const TIME_VR = 78;
    input(u_F1, "N", "Commanded driving force of the theta actuator (force-equivalent, docs/model.md §3)"),
    input(u_F2, "N", "Commanded driving force of the phi actuator (force-equivalent, docs/model.md §3)"),
    output(theta, "rad", NONE, "Bending angle theta"),
    output(phi, "rad", NONE, "Bending-plane angle phi"),
    output(theta_dot, "rad/s", NONE, "Bending angle rate"),
    output(phi_dot, "rad/s", NONE, "Bending-plane angle rate"),
    output(u1, "N", &[U_F1], "Force applied by actuator 1 after saturation and fault, u = rho sat(u_F) + varsigma (6); Co-Simulation: held over the last step"),
    output(u2, "N", &[U_F2], "Force applied by actuator 2 after saturation and fault (6); Co-Simulation: held over the last step"),
    output(d1, "N", NONE, "External disturbance on theta"),
    output(d2, "N", NONE, "External disturbance on phi"),
    output(xi1, "N", DYNAMICS1, "True lumped unknown term Delta xi of (7) on theta; Co-Simulation: for the force of the last step"),
    output(xi2, "N", DYNAMICS2, "True lumped unknown term Delta xi of (7) on phi; Co-Simulation: for the force of the last step"),
    output(F_b1, "N", &[THETA, THETA_DOT], "Friction on theta"),
    output(F_b2, "N", &[THETA_DOT, PHI_DOT], "Friction on phi"),
    // Robot geometry and materials (docs/model.md §5).
    param(length, robot.length, "m", "Backbone length L (paper)").min(1e-6),
    param(pitch_radius, robot.pitch_radius, "m", "Pitch radius r of the secondary backbones (paper)").min(0.0),
    param(r_norm, robot.r_norm, "m", "Lever arm of the force-equivalent units (docs/model.md §3); 1 gives N.m").min(1e-9),
    integer(disks, robot.disks, 1, 32, "Moving disks (spacers plus end disk), equally spaced"),
    param(disk_diameter, robot.disk_diameter, "m", "Disk diameter").min(0.0),
    param(spacer_thickness, robot.spacer_thickness, "m", "Spacer disk thickness").min(0.0),
    param(end_disk_thickness, robot.end_disk_thickness, "m", "End disk thickness").min(0.0),
    param(disk_density, robot.disk_density, "kg/m3", "Disk density (Al 6061)").min(0.0),
    param(tip_mass, robot.tip_mass, "kg", "Tool point mass at the end disk").min(0.0),
    param(youngs_modulus, robot.youngs_modulus, "Pa", "Young's modulus of the NiTi backbones").min(0.0),
    param(primary_diameter, robot.primary_diameter, "m", "Primary backbone diameter").min(0.0),
    param(secondary_diameter, robot.secondary_diameter, "m", "Secondary backbone diameter").min(0.0),
    param(backbone_density, robot.backbone_density, "kg/m3", "Backbone density (NiTi)").min(0.0),
    param(gravity_x, robot.gravity[0], "m/s2", "Gravity, base-frame x component"),
    param(gravity_y, robot.gravity[1], "m/s2", "Gravity, base-frame y component"),
    param(gravity_z, robot.gravity[2], "m/s2", "Gravity, base-frame z component (robot upright)"),
    param(epsilon_gen, robot.epsilon_gen, "kg.m2", "Regularising inertia added to M (docs/model.md §4)").min(1e-12),
    // Uncertainty of the true plant against the nominal model.
    param(mass_factor, mass_factor, "", "True masses and inertias = nominal x mass_factor (docs/model.md §5)").min(1e-6),
    // Friction F_b (docs/equations.md §10).
    flag(friction_enabled, friction.enabled, "Apply the friction F_b"),
    param(friction_viscous1, friction.viscous[0], "N.s/rad", "Viscous friction on theta"),
    param(friction_viscous2, friction.viscous[1], "N.s/rad", "Viscous friction on phi"),
    param(friction_theta_sin_amplitude, friction.theta_sin_amplitude, "N", "a1 of a1 sin(w1 theta) on theta"),
    param(friction_theta_sin_frequency, friction.theta_sin_frequency, "1/rad", "w1 of a1 sin(w1 theta)"),
    param(friction_phi_cos_amplitude, friction.phi_cos_amplitude, "N", "a2 of a2 cos(w2 theta_dot) on phi"),
    param(friction_phi_cos_frequency, friction.phi_cos_frequency, "s/rad", "w2 of a2 cos(w2 theta_dot)"),
    // Disturbance d: two harmonics a sin(w t) + b cos(w t) per joint (docs/equations.md §10, reading (a)).
    flag(disturbance_enabled, disturbance.enabled, "Apply the disturbance d"),
    param(d1_omega1, disturbance.theta[0].omega, "rad/s", "d1, first harmonic: angular frequency"),
    param(d1_sin1, disturbance.theta[0].sin, "N", "d1, first harmonic: sine amplitude"),
    param(d1_cos1, disturbance.theta[0].cos, "N", "d1, first harmonic: cosine amplitude"),
    param(d1_omega2, disturbance.theta[1].omega, "rad/s", "d1, second harmonic: angular frequency"),
    param(d1_sin2, disturbance.theta[1].sin, "N", "d1, second harmonic: sine amplitude"),
    param(d1_cos2, disturbance.theta[1].cos, "N", "d1, second harmonic: cosine amplitude"),
    param(d2_omega1, disturbance.phi[0].omega, "rad/s", "d2, first harmonic: angular frequency"),
    param(d2_sin1, disturbance.phi[0].sin, "N", "d2, first harmonic: sine amplitude"),
    param(d2_cos1, disturbance.phi[0].cos, "N", "d2, first harmonic: cosine amplitude"),
    param(d2_omega2, disturbance.phi[1].omega, "rad/s", "d2, second harmonic: angular frequency"),
    param(d2_sin2, disturbance.phi[1].sin, "N", "d2, second harmonic: sine amplitude"),
    param(d2_cos2, disturbance.phi[1].cos, "N", "d2, second harmonic: cosine amplitude"),
    // Actuator faults (5)-(6), healthy before the onset (docs/equations.md §10).
    flag(fault_enabled, faults.enabled, "Apply the actuator faults"),
    param(fault_onset, faults.onset, "s", "Fault onset time; the integrator lands on it"),
    param(rho_mean1, faults.rho_mean[0], "", "rho1 = rho_mean1 + rho_sin1 sin(w t) + rho_cos1 cos(w t) after the onset"),
    param(rho_mean2, faults.rho_mean[1], "", "rho2 = rho_mean2 + rho_sin2 sin(w t) + rho_cos2 cos(w t) after the onset"),
    param(rho_sin1, faults.rho_sin_amplitude[0], "", "Sine amplitude of rho1"),
    param(rho_sin2, faults.rho_sin_amplitude[1], "", "Sine amplitude of rho2"),
    param(rho_cos1, faults.rho_cos_amplitude[0], "", "Cosine amplitude of rho1"),
    param(rho_cos2, faults.rho_cos_amplitude[1], "", "Cosine amplitude of rho2"),
    param(rho_omega, faults.rho_omega, "rad/s", "Angular frequency w of the gain faults"),
    param(bias1, faults.bias[0], "N", "Bias force varsigma1 after the onset"),
    param(bias2, faults.bias[1], "N", "Bias force varsigma2 after the onset"),
    // Beyond the paper, off by default: a fault that recovers, a stuck actuator (campaign).
    flag(fault_recovers, faults.recovers, "The gain and bias fault ends at fault_end (healthy again)"),
    param(fault_end, faults.end, "s", "End of the gain and bias fault when fault_recovers; the integrator lands on it"),
    flag(stuck_enabled, faults.stuck, "One actuator delivers nothing of its command (rho = 0) over the stuck window"),
    integer(stuck_joint, faults.stuck_joint, 1, 2, "The stuck actuator: 1 (theta) or 2 (phi)"),
    param(stuck_start, faults.stuck_start, "s", "Start of the stuck window"),
    param(stuck_duration, faults.stuck_duration, "s", "Length of the stuck window").min(1e-9),
    // Actuator range (an assumption of ours; the paper prints none).
    flag(actuator_limit_enabled, actuator_limit_enabled, "Saturate the commanded force at the actuator limit"),
    param(actuator_limit1, actuator_limit[0], "N", "Force range of actuator 1, |u_F1| <= limit").min(1e-9),
    param(actuator_limit2, actuator_limit[1], "N", "Force range of actuator 2, |u_F2| <= limit").min(1e-9),
    // Initial state and integration.
    param(theta0, q0[0], "rad", "Initial theta"),
    param(phi0, q0[1], "rad", "Initial phi"),
    param(theta_dot0, q_dot0[0], "rad/s", "Initial theta rate"),
    param(phi_dot0, q_dot0[1], "rad/s", "Initial phi rate"),
    choice(integrator, integrator, &INTEGRATOR, "Integration scheme (the items of Integrator)"),
    param(internal_step, internal_step, "s", "Largest integrator step inside a communication step").min(1e-9),
    // Model Exchange: the derivatives of the continuous states (θ, φ, θ̇, φ̇).
    derivative(theta, "rad/s", &[THETA_DOT], "Derivative of theta (Model Exchange)"),
    derivative(phi, "rad/s", &[PHI_DOT], "Derivative of phi (Model Exchange)"),
    derivative(theta_dot, "rad/s2", DYNAMICS1, "Bending angle acceleration, (1) solved for theta_ddot"),
    derivative(phi_dot, "rad/s2", DYNAMICS2, "Bending-plane angle acceleration, (1) solved for phi_ddot"),
}

pub static INTEGRATOR: Enumeration = Integrator::ENUMERATION;

/// The continuous states of Model Exchange. Nominal 1: the angles are a fraction of a radian to
/// about one, the rates of the paper scenario well under 10 rad/s.
static STATES: &[ContinuousState] = &[
    ContinuousState {
        state: THETA,
        derivative: DER_THETA,
        nominal: 1.0,
    },
    ContinuousState {
        state: PHI,
        derivative: DER_PHI,
        nominal: 1.0,
    },
    ContinuousState {
        state: THETA_DOT,
        derivative: DER_THETA_DOT,
        nominal: 1.0,
    },
    ContinuousState {
        state: PHI_DOT,
        derivative: DER_PHI_DOT,
        nominal: 1.0,
    },
];

/// The plant's connectors: its force inputs and its joint-state outputs, the controller's
/// terminals of the same names (`super::terminals`).
pub static TERMINALS: &[Terminal] = &[terminals::ACTUATOR_FORCE, terminals::JOINT_STATE];

pub static DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "ContinuumRobot",
    model_identifier: "ContinuumRobot",
    description: "2-DOF multi-backbone continuum robot (constant-curvature Lagrange model) with \
                  mass uncertainty, friction, disturbance and actuator faults, after Xu, \
                  Actuators 2024, 13(7), 267",
    variables: VARIABLES,
    time_vr: TIME_VR,
    enumerations: &[&INTEGRATOR],
    terminals: TERMINALS,
    model_exchange: Some(ModelExchange { states: STATES }),
    default_experiment: (0.0, 60.0, 0.001),
    state_kind: crate::snapshot::kind::FMU_ROBOT,
    build,
};

/// What a step can log under logEvents, as data (formatted only if logged).
#[derive(Debug, Clone, Copy)]
enum Event {
    /// The gain and bias fault began: onset time and the fault at the end of the step.
    FaultOnset(f64, FaultState),
    /// The gain and bias fault ended (`fault_recovers`).
    FaultEnd(f64),
    /// The stuck window began on a joint (0 or 1) and lasts until the second time.
    StuckStart(f64, usize, f64),
    StuckEnd(f64, usize),
    /// The command on a joint began to exceed its actuator range: time, joint, u_F, limit.
    SaturationStart(f64, usize, f64, f64),
    /// The command on a joint is back within the range: time, joint, limit.
    SaturationEnd(f64, usize, f64),
}

/// Four fault switches and a saturation change per joint.
type RobotEvents = Events<Event, 6>;

#[derive(Clone)]
struct Robot {
    plant: Plant,
    /// Events of the last step.
    events: RobotEvents,
    /// Model Exchange's discrete state: the fault phase since the last event. At a switch
    /// instant the solver sees the phase before it until the event switches it.
    phase: FaultPhase,
}

fn build(values: &[f64], start_time: f64) -> Result<Box<dyn Slave>, BuildError> {
    let params: PlantParams = bind::params(VARIABLES, values)?;
    let mut plant = Plant::new(params).map_err(|e| bind::param_error(VARIABLES, "plant", e))?;
    plant.set_state(start_time, plant.q(), plant.q_dot(), Vector2::zeros());
    let phase = plant.params().faults.phase_at(start_time, 0.0);
    Ok(Box::new(Robot {
        plant,
        events: RobotEvents::new(),
        phase,
    }))
}

impl Robot {
    fn joint_state(&self, values: &mut [f64]) {
        let (q, q_dot) = (self.plant.q(), self.plant.q_dot());
        values[THETA as usize] = q[0];
        values[PHI as usize] = q[1];
        values[THETA_DOT as usize] = q_dot[0];
        values[PHI_DOT as usize] = q_dot[1];
    }

    fn diagnostics(&self, o: &PlantOutputs, values: &mut [f64]) {
        for (vr, v) in [(U1, o.u), (D1, o.d), (XI1, o.xi), (F_B1, o.friction)] {
            values[vr as usize] = v[0];
            values[vr as usize + 1] = v[1];
        }
        let q_dot = self.plant.q_dot();
        values[DER_THETA as usize] = q_dot[0];
        values[DER_PHI as usize] = q_dot[1];
        values[DER_THETA_DOT as usize] = o.q_ddot[0];
        values[DER_PHI_DOT as usize] = o.q_ddot[1];
    }
}

fn command(values: &[f64]) -> Vector2<f64> {
    Vector2::new(values[U_F1 as usize], values[U_F2 as usize])
}

impl Slave for Robot {
    fn update_outputs(&mut self, _t: f64, values: &mut [f64]) {
        self.joint_state(values);
        let o = self.plant.outputs();
        self.diagnostics(&o, values);
    }

    fn continuous_states(&self, x: &mut [f64]) {
        let (q, q_dot) = (self.plant.q(), self.plant.q_dot());
        x.copy_from_slice(&[q[0], q[1], q_dot[0], q_dot[1]]);
    }

    fn set_continuous_states(&mut self, x: &[f64]) {
        let p = &mut self.plant;
        let (t, u_f) = (p.time(), p.held_input());
        p.set_state(t, Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]), u_f);
    }

    fn derivatives(&mut self, t: f64, values: &[f64], dx: &mut [f64]) {
        let (q, q_dot) = (self.plant.q(), self.plant.q_dot());
        let a = self
            .plant
            .acceleration(t, self.phase, &q, &q_dot, &command(values));
        dx.copy_from_slice(&[q_dot[0], q_dot[1], a[0], a[1]]);
    }

    fn model_exchange_outputs(&mut self, t: f64, values: &mut [f64], _event_mode: bool) {
        let (q, q_dot) = (self.plant.q(), self.plant.q_dot());
        self.plant.set_state(t, q, q_dot, command(values));
        self.joint_state(values);
        let o = self.plant.outputs_in(self.phase);
        self.diagnostics(&o, values);
    }

    /// A switch of the fault schedule at t takes effect (the phase after it), which makes the
    /// right-hand side jump: the importer's integrator is told to restart. The next switch is
    /// the next time event.
    fn event_update(&mut self, t: f64, _values: &[f64]) -> Result<EventResult, String> {
        let faults = self.plant.params().faults;
        let phase = faults.phase_at(t, 0.0);
        let switched = phase != self.phase;
        if switched {
            self.events.drain(|_| {});
            let joint = faults.stuck_joint as usize - 1;
            let stuck_end = faults.stuck_start + faults.stuck_duration;
            if phase.faulty && !self.phase.faulty {
                let state = faults.state(t, phase);
                self.events.push(Event::FaultOnset(t, state));
            }
            if !phase.faulty && self.phase.faulty {
                self.events.push(Event::FaultEnd(t));
            }
            if phase.stuck && !self.phase.stuck {
                self.events.push(Event::StuckStart(t, joint, stuck_end));
            }
            if !phase.stuck && self.phase.stuck {
                self.events.push(Event::StuckEnd(t, joint));
            }
            self.phase = phase;
        }
        Ok(EventResult {
            next_event_time: self.plant.next_switch(t),
            restart: switched,
        })
    }

    fn save_event_state(&self, w: &mut Writer) {
        w.bool(self.phase.faulty);
        w.bool(self.phase.stuck);
    }

    fn load_event_state(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.phase = FaultPhase {
            faulty: r.bool()?,
            stuck: r.bool()?,
        };
        Ok(())
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        self.plant
            .check_step(h)
            .map_err(|e| format!("communicationStepSize = {h:e}: {e}"))
    }

    /// The joint state is a copy, while the diagnostics (u, d, xi, F_b) evaluate friction,
    /// disturbance and the dynamics: a master that reads only the state (the closed loop) does
    /// not pay for them.
    fn update_requested_outputs(&mut self, t: f64, values: &mut [f64], vrs: &[u32]) -> bool {
        if vrs.iter().any(|vr| !(THETA..=PHI_DOT).contains(vr)) {
            self.update_outputs(t, values);
            true
        } else {
            self.joint_state(values);
            false
        }
    }

    fn do_step(&mut self, t: f64, h: f64, values: &[f64], _: bool) -> Result<(), String> {
        let u_f = Vector2::new(values[U_F1 as usize], values[U_F2 as usize]);
        // The force held over the previous step, restored with the FMU state: saturation
        // episodes need no state of their own.
        let before = self.plant.held_input();
        self.events.drain(|_| {}); // left by a failed step, never logged
        self.plant.step(t, h, u_f);
        let p = self.plant.params();
        let faults = &p.faults;
        // A switch at s belongs to the step with t < s <= t + h, as the onset always did.
        let crossed = |s: f64| t < s && s <= t + h;
        if faults.enabled {
            if crossed(faults.onset) {
                let state = self.plant.fault_state();
                self.events.push(Event::FaultOnset(faults.onset, state));
            }
            if faults.recovers && crossed(faults.end) {
                self.events.push(Event::FaultEnd(faults.end));
            }
            let joint = faults.stuck_joint as usize - 1;
            let stuck_end = faults.stuck_start + faults.stuck_duration;
            if faults.stuck && crossed(faults.stuck_start) {
                let e = Event::StuckStart(faults.stuck_start, joint, stuck_end);
                self.events.push(e);
            }
            if faults.stuck && crossed(stuck_end) {
                self.events.push(Event::StuckEnd(stuck_end, joint));
            }
        }
        if p.actuator_limit_enabled {
            for i in 0..2 {
                let limit = p.actuator_limit[i];
                match (before[i].abs() > limit, u_f[i].abs() > limit) {
                    (false, true) => {
                        self.events
                            .push(Event::SaturationStart(t, i, u_f[i], limit));
                    }
                    (true, false) => self.events.push(Event::SaturationEnd(t, i, limit)),
                    _ => {}
                }
            }
        }
        let (q, q_dot) = (self.plant.q(), self.plant.q_dot());
        if q.iter().chain(q_dot.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(format!(
                "the robot state became non-finite (q = {q:?}, q_dot = {q_dot:?})"
            ))
        }
    }

    fn take_event(&mut self, log: &mut dyn FnMut(std::fmt::Arguments<'_>)) {
        self.events.drain(|e| match e {
            Event::FaultOnset(onset, f) => log(format_args!(
                "actuator faults active from t = {onset} s: rho = [{:.3}, {:.3}], varsigma = [{}, {}] N",
                f.rho[0], f.rho[1], f.bias[0], f.bias[1]
            )),
            Event::FaultEnd(end) => log(format_args!(
                "actuator faults ended at t = {end} s: rho = 1 and varsigma = 0 again"
            )),
            Event::StuckStart(start, j, end) => log(format_args!(
                "actuator {} ({}) stuck from t = {start} s to t = {end} s: it delivers none of \
                 its command (rho{} = 0)",
                j + 1,
                joint_name(j),
                j + 1
            )),
            Event::StuckEnd(end, j) => log(format_args!(
                "actuator {} ({}) no longer stuck from t = {end} s",
                j + 1,
                joint_name(j)
            )),
            Event::SaturationStart(t, j, u, limit) => log(format_args!(
                "actuator {} ({}) saturated from t = {t} s: u_F{} = {u:.6e} N is beyond its \
                 range +/-{limit} N",
                j + 1,
                joint_name(j),
                j + 1
            )),
            Event::SaturationEnd(t, j, limit) => log(format_args!(
                "actuator {} ({}) back within its range +/-{limit} N from t = {t} s",
                j + 1,
                joint_name(j)
            )),
        });
    }

    fn save(&self, w: &mut Writer) {
        self.plant.save(w);
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.plant.load(r)
    }

    fn clone_box(&self) -> Box<dyn Slave> {
        Box::new(self.clone())
    }
}
