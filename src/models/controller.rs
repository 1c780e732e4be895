//! `AftcController.fmu`: the paper's AFTC and its PID and AFFTC baselines (docs/equations.md
//! §2-§13) as a Co-Simulation slave and a sampled Model Exchange model. Inputs: the measured
//! joint state. The control u_F for the inputs set at a sample is available at that same
//! instant (direct feedthrough, declared in `ModelStructure`). In Co-Simulation every
//! communication point is a sample and `fmi2DoStep` advances the adaptive states over the step.
//! In Model Exchange the samples are time events at startTime + k T (`sample_period`): an
//! event commits the previous sample over T and takes the new one, and u_F holds between
//! events. Both give the same u_F at the same instants.

use nalgebra::Vector2;

use super::{Events, bind, joint_name, terminals};
use crate::control::afftc::BarrierForm;
use crate::control::aftc::PsiForm;
use crate::control::{Algorithm, ControlUnit, ControllerParams};
use crate::enumeration::Enumeration;
use crate::fmi::model::{BuildError, EventResult, ModelDescription, ModelExchange, Slave};
use crate::fmi::terminals::{MatchingRule, Terminal, signal};
use crate::fmi::variables::{self, VarType, variables};
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

/// The value reference of a variable of [`VARIABLES`]; a name the table lacks does not compile.
const fn vr(name: &str) -> u32 {
    variables::position(NAMES, TIME_VR, name)
}

pub const THETA: u32 = vr("theta");
pub const PHI: u32 = vr("phi");
pub const THETA_DOT: u32 = vr("theta_dot");
pub const PHI_DOT: u32 = vr("phi_dot");
pub const U_F1: u32 = vr("u_F1");
pub const U_F2: u32 = vr("u_F2");
pub const THETA_D: u32 = vr("theta_d");
pub const PHI_D: u32 = vr("phi_d");
pub const E1_1: u32 = vr("e1_1");
pub const K_B1: u32 = vr("k_b1");
pub const K_C1: u32 = vr("k_c1");
pub const MU1: u32 = vr("mu1");
pub const DELTA_HAT1: u32 = vr("delta_hat1");
pub const FAT1: u32 = vr("fat1");
pub const BOUND_OK: u32 = vr("bound_ok");
pub const ETA1_1: u32 = vr("eta1_1");
pub const E2_1: u32 = vr("e2_1");
pub const S1: u32 = vr("s1");
pub const FUZZY1: u32 = vr("fuzzy1");
pub const SAMPLES_OUTSIDE: u32 = vr("samples_outside");
pub const BARRIER_CLAMPS: u32 = vr("barrier_clamps");
// Output limit (appended, so that the earlier value references stay).
pub const U_F_RAW1: u32 = vr("u_F_raw1");
pub const U_F_RAW2: u32 = vr("u_F_raw2");
pub const SAMPLES_LIMITED: u32 = vr("samples_limited");
pub const OUTPUT_LIMIT_ENABLED: u32 = vr("output_limit_enabled");
pub const U_F_MIN1: u32 = vr("u_F_min1");
pub const U_F_MIN2: u32 = vr("u_F_min2");
pub const U_F_MAX1: u32 = vr("u_F_max1");
pub const U_F_MAX2: u32 = vr("u_F_max2");
pub const SAMPLE_PERIOD: u32 = vr("sample_period");

// `Slave::update_outputs` writes each signal pair at vr (the first joint) and vr + 1.
const _: () = {
    let pairs = [
        (U_F1, "u_F2"),
        (THETA_D, "phi_d"),
        (E1_1, "e1_2"),
        (K_B1, "k_b2"),
        (K_C1, "k_c2"),
        (MU1, "mu2"),
        (DELTA_HAT1, "delta_hat2"),
        (FAT1, "fat2"),
        (ETA1_1, "eta1_2"),
        (E2_1, "e2_2"),
        (S1, "s2"),
        (FUZZY1, "fuzzy2"),
    ];
    let mut i = 0;
    while i < pairs.len() {
        assert!(vr(pairs[i].1) == pairs[i].0 + 1);
        i += 1;
    }
};

const NONE: &[u32] = &[];
const ALL: &[u32] = &[THETA, PHI, THETA_DOT, PHI_DOT];
const Q1: &[u32] = &[THETA];
const Q2: &[u32] = &[PHI];
const X1: &[u32] = &[THETA, THETA_DOT];
const X2: &[u32] = &[PHI, PHI_DOT];

pub static ALGORITHM: Enumeration = Algorithm::ENUMERATION;

pub static PSI_FORM: Enumeration = PsiForm::ENUMERATION;

pub static BARRIER_FORM: Enumeration = BarrierForm::ENUMERATION;

variables! {
    pub static VARIABLES, const NAMES from ControllerParams, const TIME_VR = 111;
    input(theta, "rad", "Measured bending angle theta"),
    input(phi, "rad", "Measured bending-plane angle phi"),
    input(theta_dot, "rad/s", "Measured bending angle rate"),
    input(phi_dot, "rad/s", "Measured bending-plane angle rate"),
    output(u_F1, "N", ALL, "Commanded force on theta: control law (28) for AFTC, within [u_F_min1, u_F_max1] when output_limit_enabled"),
    output(u_F2, "N", ALL, "Commanded force on phi: control law (28) for AFTC, within [u_F_min2, u_F_max2] when output_limit_enabled"),
    output(theta_d, "rad", NONE, "Desired theta_d"),
    output(phi_d, "rad", NONE, "Desired phi_d"),
    output(e1_1, "rad", Q1, "Tracking error e1 = theta - theta_d (8)"),
    output(e1_2, "rad", Q2, "Tracking error e1 = phi - phi_d (8)"),
    output(k_b1, "rad", NONE, "Lower bound k_b(t) < 0 on e1_1 (13)"),
    output(k_b2, "rad", NONE, "Lower bound k_b(t) < 0 on e1_2 (13)"),
    output(k_c1, "rad", NONE, "Upper bound k_c(t) > 0 on e1_1 (14)"),
    output(k_c2, "rad", NONE, "Upper bound k_c(t) > 0 on e1_2 (14)"),
    output(mu1, "", Q1, "Normalised error mu (18) of theta; >= 1 means the bound is violated"),
    output(mu2, "", Q2, "Normalised error mu (18) of phi; >= 1 means the bound is violated"),
    output(delta_hat1, "N", X1, "AFTC: disturbance estimate delta_hat (33) on theta"),
    output(delta_hat2, "N", X2, "AFTC: disturbance estimate delta_hat (33) on phi"),
    output(fat1, "N", NONE, "AFTC: FAT output W_hat^T phi (25) on theta"),
    output(fat2, "N", NONE, "AFTC: FAT output W_hat^T phi (25) on phi"),
    output(bound_ok, "", &[THETA, PHI], "e1 strictly inside (k_b, k_c) on both joints at this sample").discrete(VarType::Boolean),
    output(eta1_1, "rad/s", Q1, "AFTC: virtual control eta1 (21) on theta; PID/AFFTC: theta_d_dot"),
    output(eta1_2, "rad/s", Q2, "AFTC: virtual control eta1 (21) on phi; PID/AFFTC: phi_d_dot"),
    output(e2_1, "rad/s", X1, "AFTC: e2 = theta_dot - eta1 (9); PID/AFFTC: velocity error"),
    output(e2_2, "rad/s", X2, "AFTC: e2 = phi_dot - eta1 (9); PID/AFFTC: velocity error"),
    output(s1, "rad/s", X1, "AFFTC: sliding variable s = lambda_b e + e_dot on theta"),
    output(s2, "rad/s", X2, "AFFTC: sliding variable s = lambda_b e + e_dot on phi"),
    output(fuzzy1, "rad/s2", X1, "AFFTC: fuzzy-system output on theta"),
    output(fuzzy2, "rad/s2", X2, "AFFTC: fuzzy-system output on phi"),
    output(samples_outside, "", NONE, "Committed samples with e1 on or outside the bounds").discrete(VarType::Integer),
    output(barrier_clamps, "", NONE, "Committed samples whose barrier had to be clamped (docs/equations.md §13)").discrete(VarType::Integer),
    choice(algorithm, algorithm, &ALGORITHM, "Control law (the items of Algorithm)"),
    // Reference trajectory q_d = offset + a cos(w t) + b sin(w t) (docs/equations.md §10).
    param(theta_d_offset, reference.theta.offset, "rad", "theta_d offset"),
    param(theta_d_cos_amplitude, reference.theta.cos_amplitude, "rad", "theta_d cosine amplitude"),
    param(theta_d_sin_amplitude, reference.theta.sin_amplitude, "rad", "theta_d sine amplitude"),
    param(theta_d_omega, reference.theta.omega, "rad/s", "theta_d angular frequency (pi/35)"),
    param(phi_d_offset, reference.phi.offset, "rad", "phi_d offset"),
    param(phi_d_cos_amplitude, reference.phi.cos_amplitude, "rad", "phi_d cosine amplitude"),
    param(phi_d_sin_amplitude, reference.phi.sin_amplitude, "rad", "phi_d sine amplitude (2 pi/3)"),
    param(phi_d_omega, reference.phi.omega, "rad/s", "phi_d angular frequency (pi/40)"),
    // Bounds k(t) = amplitude e^(-rate t) + offset (docs/equations.md §3).
    param(k_b_amplitude1, bounds.k_b.amplitude[0], "rad", "k_b on theta: amplitude").max(0.0),
    param(k_b_amplitude2, bounds.k_b.amplitude[1], "rad", "k_b on phi: amplitude").max(0.0),
    param(k_b_offset1, bounds.k_b.offset[0], "rad", "k_b on theta: final value k_b(inf) < 0").max(0.0),
    param(k_b_offset2, bounds.k_b.offset[1], "rad", "k_b on phi: final value k_b(inf) < 0").max(0.0),
    param(k_b_rate, bounds.k_b.rate, "1/s", "k_b decay rate").min(0.0),
    param(k_c_amplitude1, bounds.k_c.amplitude[0], "rad", "k_c on theta: amplitude").min(0.0),
    param(k_c_amplitude2, bounds.k_c.amplitude[1], "rad", "k_c on phi: amplitude").min(0.0),
    param(k_c_offset1, bounds.k_c.offset[0], "rad", "k_c on theta: final value k_c(inf) > 0").min(0.0),
    param(k_c_offset2, bounds.k_c.offset[1], "rad", "k_c on phi: final value k_c(inf) > 0").min(0.0),
    param(k_c_rate, bounds.k_c.rate, "1/s", "k_c decay rate").min(0.0),
    // AFTC gains (Table 1).
    param(K1_1, aftc.k1[0], "1/s", "AFTC: K1 of the virtual control (21), theta").min(0.0),
    param(K1_2, aftc.k1[1], "1/s", "AFTC: K1 of the virtual control (21), phi").min(0.0),
    param(K2_1, aftc.k2[0], "N.s/rad", "AFTC: K2 of the control law (28), theta").min(0.0),
    param(K2_2, aftc.k2[1], "N.s/rad", "AFTC: K2 of the control law (28), phi").min(0.0),
    param(chi_s, aftc.chi_s, "1/s2", "AFTC: chi_s of Lambda1 (22)").min(0.0),
    param(gamma1, aftc.gamma[0], "1/N", "AFTC: leakage gamma of the adaptation law (26), theta").min(0.0),
    param(gamma2, aftc.gamma[1], "1/N", "AFTC: leakage gamma of (26), phi").min(0.0),
    param(Gamma1, aftc.adaptation[0], "N/rad", "AFTC: adaptation gain Gamma of (26), theta").min(0.0),
    param(Gamma2, aftc.adaptation[1], "N/rad", "AFTC: adaptation gain Gamma of (26), phi").min(0.0),
    param(omega_f, aftc.omega_f, "rad/s", "AFTC: base frequency of the Fourier basis (25), pi/6"),
    choice(psi, aftc.psi, &PSI_FORM, "AFTC: reading of Psi(e2) (the items of PsiForm)"),
    param(psi_quadratic, aftc.psi_quadratic, "N.s2/rad2", "AFTC: a of Psi = a e2^2 + b e2"),
    param(psi_linear, aftc.psi_linear, "N.s/rad", "AFTC: b of Psi = a e2^2 + b e2").min(0.0),
    flag(aftc_anti_windup, aftc.anti_windup, "AFTC: the observer (32) sees u_F clamped at aftc_limit (anti-windup; inactive below the limit)"),
    param(aftc_limit1, aftc.limit[0], "N", "AFTC: actuator range the anti-windup assumes, theta").min(1e-9),
    param(aftc_limit2, aftc.limit[1], "N", "AFTC: actuator range the anti-windup assumes, phi").min(1e-9),
    // PID gains (Table 1).
    param(Kp1, pid.kp[0], "N/rad", "PID: proportional gain, theta").min(0.0),
    param(Kp2, pid.kp[1], "N/rad", "PID: proportional gain, phi").min(0.0),
    param(Ki1, pid.ki[0], "N/(rad.s)", "PID: integral gain, theta").min(0.0),
    param(Ki2, pid.ki[1], "N/(rad.s)", "PID: integral gain, phi").min(0.0),
    param(Kd1, pid.kd[0], "N.s/rad", "PID: derivative gain, theta").min(0.0),
    param(Kd2, pid.kd[1], "N.s/rad", "PID: derivative gain, phi").min(0.0),
    flag(pid_saturate, pid.saturate, "PID: clamp |u_F| at pid_limit"),
    param(pid_limit1, pid.limit[0], "N", "PID: output limit, theta").min(0.0),
    param(pid_limit2, pid.limit[1], "N", "PID: output limit, phi").min(0.0),
    flag(pid_anti_windup, pid.anti_windup, "PID: freeze the integral while saturated"),
    // AFFTC gains (Table 1; Gamma_f and sigma_f from docs/equations.md §12).
    param(afftc_k_c, afftc.k_c, "1/s", "AFFTC: sliding gain k_c").min(0.0),
    param(lambda_b, afftc.lambda_b, "1/s", "AFFTC: lambda_b of s = lambda_b e + e_dot").min(0.0),
    param(c_a, afftc.c_a, "rad2/s3", "AFFTC: barrier gain c_a").min(0.0),
    param(b1, afftc.b[0], "rad/s", "AFFTC: barrier width b, theta").min(0.0),
    param(b2, afftc.b[1], "rad/s", "AFFTC: barrier width b, phi").min(0.0),
    param(varpi1, afftc.varpi[0], "rad/s", "AFFTC: admissible |s(0)|, theta").min(0.0),
    param(varpi2, afftc.varpi[1], "rad/s", "AFFTC: admissible |s(0)|, phi").min(0.0),
    param(Gamma_f, afftc.gamma_f, "1/s2", "AFFTC: fuzzy adaptation gain").min(0.0),
    param(sigma_f, afftc.sigma_f, "s", "AFFTC: sigma-modification").min(0.0),
    choice(afftc_barrier, afftc.barrier, &BARRIER_FORM, "AFFTC: barrier variable (the items of BarrierForm)"),
    // Nominal model M0, C0, G0 (mass factor 1; docs/model.md §5).
    param(nominal_length, nominal.length, "m", "Nominal model: backbone length").min(1e-6),
    param(nominal_pitch_radius, nominal.pitch_radius, "m", "Nominal model: pitch radius").min(0.0),
    param(nominal_r_norm, nominal.r_norm, "m", "Nominal model: force-equivalent lever arm").min(1e-9),
    integer(nominal_disks, nominal.disks, 1, 32, "Nominal model: moving disks"),
    param(nominal_disk_diameter, nominal.disk_diameter, "m", "Nominal model: disk diameter").min(0.0),
    param(nominal_spacer_thickness, nominal.spacer_thickness, "m", "Nominal model: spacer thickness").min(0.0),
    param(nominal_end_disk_thickness, nominal.end_disk_thickness, "m", "Nominal model: end disk thickness").min(0.0),
    param(nominal_disk_density, nominal.disk_density, "kg/m3", "Nominal model: disk density").min(0.0),
    param(nominal_tip_mass, nominal.tip_mass, "kg", "Nominal model: tool mass").min(0.0),
    param(nominal_youngs_modulus, nominal.youngs_modulus, "Pa", "Nominal model: Young's modulus").min(0.0),
    param(nominal_primary_diameter, nominal.primary_diameter, "m", "Nominal model: primary backbone diameter").min(0.0),
    param(nominal_secondary_diameter, nominal.secondary_diameter, "m", "Nominal model: secondary backbone diameter").min(0.0),
    param(nominal_backbone_density, nominal.backbone_density, "kg/m3", "Nominal model: backbone density").min(0.0),
    param(nominal_gravity_x, nominal.gravity[0], "m/s2", "Nominal model: gravity x"),
    param(nominal_gravity_y, nominal.gravity[1], "m/s2", "Nominal model: gravity y"),
    param(nominal_gravity_z, nominal.gravity[2], "m/s2", "Nominal model: gravity z"),
    param(nominal_epsilon_gen, nominal.epsilon_gen, "kg.m2", "Nominal model: regularising inertia").min(1e-12),
    // Output limit: the range of u_F the controller emits, for every algorithm.
    output(u_F_raw1, "N", ALL, "The law's command on theta before the output limit"),
    output(u_F_raw2, "N", ALL, "The law's command on phi before the output limit"),
    output(samples_limited, "", NONE, "Committed samples whose u_F the output limit clamped on at least one joint").discrete(VarType::Integer),
    flag(output_limit_enabled, output_limit.enabled, "Clamp the output u_F to [u_F_min, u_F_max] (whatever the algorithm)"),
    param(u_F_min1, output_limit.min[0], "N", "Most negative u_F1 the controller emits").max(0.0),
    param(u_F_min2, output_limit.min[1], "N", "Most negative u_F2 the controller emits").max(0.0),
    param(u_F_max1, output_limit.max[0], "N", "Most positive u_F1 the controller emits (> u_F_min1)").min(0.0),
    param(u_F_max2, output_limit.max[1], "N", "Most positive u_F2 the controller emits (> u_F_min2)").min(0.0),
    // Model Exchange: the samples as time events.
    setting(sample_period, 1e-3, "s", "Model Exchange: sample period T, samples at startTime + k T (Co-Simulation samples at every communication point)").min(1e-9),
}

/// The controller's connectors: the joint state it feeds back and the force it commands (the
/// plant's terminals of the same names, `super::terminals`), and what it tracks: the
/// reference q_d, the tracking error e1 = q - q_d (8), the prescribed bounds k_b < e1 < k_c
/// (13)-(14) and whether e1 is inside them, for a monitor or a plot to take as one bus.
pub static TERMINALS: &[Terminal] = &[
    terminals::JOINT_STATE,
    terminals::ACTUATOR_FORCE,
    Terminal {
        name: "tracking",
        kind: "_crf_TrackingFunnel",
        matching_rule: MatchingRule::Bus,
        description: "Reference q_d, tracking error e1 and its prescribed bounds k_b < e1 < k_c (rad)",
        members: &[
            signal("theta_d"),
            signal("phi_d"),
            signal("e1_1"),
            signal("e1_2"),
            signal("k_b1"),
            signal("k_b2"),
            signal("k_c1"),
            signal("k_c2"),
            signal("bound_ok"),
        ],
        color: [0, 158, 115],
    },
];

pub static DESCRIPTION: ModelDescription = ModelDescription {
    model_name: "AftcController",
    model_identifier: "AftcController",
    description: "Adaptive fault-tolerant control with prescribed performance (asymmetric \
                  time-varying BLF, Fourier-series approximation, nonlinear disturbance \
                  observer) of a continuum robot, with PID and AFFTC baselines, after Xu, \
                  Actuators 2024, 13(7), 267",
    variables: VARIABLES,
    time_vr: TIME_VR,
    enumerations: &[&ALGORITHM, &PSI_FORM, &BARRIER_FORM],
    terminals: TERMINALS,
    // No continuous states: a discrete-time model whose samples are time events.
    model_exchange: Some(ModelExchange { states: &[] }),
    default_experiment: (0.0, 60.0, 0.001),
    state_kind: crate::snapshot::kind::FMU_CONTROLLER,
    build,
};

/// What a step can log under logEvents, as data (formatted only if logged).
#[derive(Debug, Clone, Copy)]
enum Event {
    /// The first bound exit: its time, e₁, k_b and k_c.
    BoundExit(f64, [Vector2<f64>; 3]),
    /// The output limit began to clamp a joint: time, joint, the law's command, the output.
    LimitStart(f64, usize, f64, f64),
    /// The command on a joint is back within the output range: time, joint.
    LimitEnd(f64, usize),
}

/// A bound exit and a limit change per joint.
type ControllerEvents = Events<Event, 3>;

#[derive(Clone)]
struct Controller {
    unit: ControlUnit,
    /// Events of the last step.
    events: ControllerEvents,
    /// Model Exchange's sample clock.
    clock: SampleClock,
}

/// Model Exchange's discrete time: sample k is the time event startTime + k T.
#[derive(Debug, Clone, Copy)]
struct SampleClock {
    start: f64,
    period: f64,
    /// The index of the next sample.
    next: u64,
    /// The sample taken and not yet committed (the next sample commits it over T): its time
    /// and measurement, so that a restored FMU state can take it again, bit for bit.
    pending: Option<(f64, [f64; 4])>,
}

impl SampleClock {
    fn time(&self, k: u64) -> f64 {
        self.start + k as f64 * self.period
    }
}

fn build(values: &[f64], start_time: f64) -> Result<Box<dyn Slave>, BuildError> {
    let params: ControllerParams = bind::params(VARIABLES, values)?;
    let unit =
        ControlUnit::new(&params).map_err(|e| bind::param_error(VARIABLES, "controller", e))?;
    Ok(Box::new(Controller {
        unit,
        events: ControllerEvents::new(),
        clock: SampleClock {
            start: start_time,
            period: values[SAMPLE_PERIOD as usize],
            next: 0,
            pending: None,
        },
    }))
}

impl Controller {
    fn write_outputs(&self, values: &mut [f64]) {
        let s = *self.unit.signals();
        let c = *self.unit.counters();
        let pairs = [
            (U_F1, s.u_f),
            (THETA_D, s.q_d),
            (E1_1, s.e1),
            (K_B1, s.k_b),
            (K_C1, s.k_c),
            (MU1, s.mu),
            (DELTA_HAT1, s.delta_hat),
            (FAT1, s.w_hat_phi),
            (ETA1_1, s.eta1),
            (E2_1, s.e2),
            (S1, s.s),
            (FUZZY1, s.fuzzy),
        ];
        for (vr, v) in pairs {
            values[vr as usize] = v[0];
            values[vr as usize + 1] = v[1];
        }
        values[BOUND_OK as usize] = f64::from(u8::from(s.bound_ok));
        values[SAMPLES_OUTSIDE as usize] = c.outside_bounds.min(i32::MAX as u64) as f64;
        values[BARRIER_CLAMPS as usize] = c.barrier_clamps.min(i32::MAX as u64) as f64;
        values[U_F_RAW1 as usize] = s.u_f_raw[0];
        values[U_F_RAW2 as usize] = s.u_f_raw[1];
        values[SAMPLES_LIMITED as usize] = c.output_limited.min(i32::MAX as u64) as f64;
    }

    /// Commits the sample taken at t over h (the adaptive states and counters advance), with
    /// the events it raises; a non-finite command fails.
    fn commit(&mut self, t: f64, h: f64) -> Result<(), String> {
        let before = self.unit.counters().outside_bounds;
        let limited_before = self.unit.at_limit();
        let s = *self.unit.signals();
        let first_outside = !s.bound_ok && before == 0;
        if first_outside {
            self.events.push(Event::BoundExit(t, [s.e1, s.k_b, s.k_c]));
        }
        self.unit
            .advance(h)
            .map_err(|_| "no sample to commit".to_string())?;
        let limited = self.unit.at_limit();
        for i in 0..2 {
            match (limited_before[i], limited[i]) {
                (false, true) => {
                    let e = Event::LimitStart(t, i, s.u_f_raw[i], s.u_f[i]);
                    self.events.push(e);
                }
                (true, false) => self.events.push(Event::LimitEnd(t, i)),
                _ => {}
            }
        }
        // The raw command too: the output limit would turn an infinite one into the limit.
        if s.u_f.iter().chain(s.u_f_raw.iter()).all(|x| x.is_finite()) {
            Ok(())
        } else {
            let raw = s.u_f_raw;
            Err(format!("the control became non-finite (u_F = {raw:?})"))
        }
    }

    /// Takes the sample at t with the measurement in `values` (not committed).
    fn sample(&mut self, t: f64, values: &[f64]) {
        let (q, q_dot) = measurement(values);
        self.unit.sample(t, &q, &q_dot);
    }

    /// [`Controller::sample`] as Model Exchange's pending sample, kept for an FMU state.
    fn sample_at(&mut self, t: f64, values: &[f64]) {
        self.sample(t, values);
        let (q, q_dot) = measurement(values);
        self.clock.pending = Some((t, [q[0], q[1], q_dot[0], q_dot[1]]));
    }
}

fn measurement(values: &[f64]) -> (Vector2<f64>, Vector2<f64>) {
    let v = |vr: u32| values[vr as usize];
    (
        Vector2::new(v(THETA), v(PHI)),
        Vector2::new(v(THETA_DOT), v(PHI_DOT)),
    )
}

impl Slave for Controller {
    fn update_outputs(&mut self, t: f64, values: &mut [f64]) {
        self.sample(t, values);
        self.write_outputs(values);
    }

    fn do_step(
        &mut self,
        t: f64,
        h: f64,
        values: &[f64],
        outputs_current: bool,
    ) -> Result<(), String> {
        self.events.drain(|_| {}); // left by a failed step, never logged
        // The sample behind the outputs the master read is the one to commit; taking it again
        // for the same t and inputs would give the same bits at twice the cost.
        if !outputs_current {
            self.sample(t, values);
        }
        self.commit(t, h)
    }

    /// At a sample instant in Event Mode u_F follows the measurement set now (the event
    /// iteration); otherwise it holds the last sample's.
    fn model_exchange_outputs(&mut self, t: f64, values: &mut [f64], event_mode: bool) {
        match self.clock.pending {
            Some((ts, _)) if event_mode && ts.to_bits() == t.to_bits() => self.sample_at(t, values),
            // Before the first event update: the sample it will take, not yet pending.
            None if event_mode && self.clock.next == 0 => self.sample(t, values),
            _ => {}
        }
        self.write_outputs(values);
    }

    /// A sample instant commits the pending sample over T and takes the next one; a second
    /// update at the same instant (the master set new inputs) takes it again without a commit;
    /// any other event before the next sample changes nothing, and one after it is refused:
    /// the sample was skipped.
    fn event_update(&mut self, t: f64, values: &[f64]) -> Result<EventResult, String> {
        self.events.drain(|_| {});
        let due = self.clock.time(self.clock.next);
        let tol = crate::fmi::instance::time_tolerance(t, self.clock.period);
        if t > due + tol {
            return Err(format!(
                "the sample at t = {due} (the next event time given) was missed: this event is at \
                 t = {t}"
            ));
        }
        if (t - due).abs() <= tol {
            if let Some((ts, _)) = self.clock.pending {
                self.commit(ts, self.clock.period)?;
            }
            self.sample_at(t, values);
            self.clock.next += 1;
        } else if self
            .clock
            .pending
            .is_some_and(|(ts, _)| ts.to_bits() == t.to_bits())
        {
            self.sample_at(t, values);
        }
        Ok(EventResult {
            next_event_time: Some(self.clock.time(self.clock.next)),
            restart: false,
        })
    }

    fn save_event_state(&self, w: &mut Writer) {
        w.u64(self.clock.next);
        w.bool(self.clock.pending.is_some());
        let (ts, y) = self.clock.pending.unwrap_or_default();
        w.f64(ts);
        w.f64s(&y);
    }

    /// The pending sample is taken again from its saved measurement: the law's state is that
    /// of before the sample, so the same inputs give the same bits.
    fn load_event_state(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        let next = r.u64()?;
        let pending = r.bool()?;
        let ts = r.f64()?;
        let mut y = [0.0; 4];
        r.f64s(&mut y)?;
        if !ts.is_finite() || y.iter().any(|x| !x.is_finite()) {
            return Err(SnapshotError::Invalid("non-finite pending sample"));
        }
        self.clock.next = next;
        self.clock.pending = None;
        if pending {
            let (q, q_dot) = (Vector2::new(y[0], y[1]), Vector2::new(y[2], y[3]));
            self.unit.sample(ts, &q, &q_dot);
            self.clock.pending = Some((ts, y));
        }
        Ok(())
    }

    fn take_event(&mut self, log: &mut dyn FnMut(std::fmt::Arguments<'_>)) {
        let limit = self.unit.params().output_limit;
        self.events.drain(|e| match e {
            Event::BoundExit(t, [e1, k_b, k_c]) => log(format_args!(
                "e1 = [{:.4}, {:.4}] left the prescribed bounds for the first time at t = {t} s \
                 (k_b = [{:.4}, {:.4}], k_c = [{:.4}, {:.4}])",
                e1[0], e1[1], k_b[0], k_b[1], k_c[0], k_c[1]
            )),
            Event::LimitStart(t, j, raw, u) => log(format_args!(
                "output limit on u_F{} ({}) from t = {t} s: the law commands {raw:.6e} N, the \
                 controller emits {u} N (range [{}, {}] N)",
                j + 1,
                joint_name(j),
                limit.min[j],
                limit.max[j]
            )),
            Event::LimitEnd(t, j) => log(format_args!(
                "u_F{} ({}) back within the output range [{}, {}] N from t = {t} s",
                j + 1,
                joint_name(j),
                limit.min[j],
                limit.max[j]
            )),
        });
    }

    fn save(&self, w: &mut Writer) {
        self.unit.save(w);
    }

    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        self.unit.load(r)
    }

    fn clone_box(&self) -> Box<dyn Slave> {
        Box::new(self.clone())
    }
}
