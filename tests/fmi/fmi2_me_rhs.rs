//! The plant's Model Exchange right-hand side is the core's: fmi2GetDerivatives returns
//! [q̇, `Plant::acceleration`(t, phase, q, q̇, u_F)] bit for bit, in the fault phase of the last
//! event (the left limit at a switch until the event takes it). And an importer's fixed-step
//! RK4 that lands on the time events fmi2NewDiscreteStates announces reproduces the
//! Co-Simulation FMU's own RK4 (`integrator` = RK4, `internal_step` = 1 ms), which lands on the
//! same switches; one that steps across them does not.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

use nalgebra::Vector2;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use crf::models::robot;
use crf::robot::faults::{FaultParams, FaultPhase};
use crf::robot::integrator::Integrator;
use crf::robot::{Plant, PlantParams};

use crate::support::fmi::Fmu;

const ONSET: f64 = 1.0;
/// Off the 1 ms grid, so that landing on it takes a shorter step.
const STUCK_START: f64 = 1.2345;
const STUCK_DURATION: f64 = 0.3;
const U_F: [f64; 2] = [2.0, -1.5];

fn params() -> PlantParams {
    PlantParams {
        faults: FaultParams {
            onset: ONSET,
            stuck: true,
            stuck_start: STUCK_START,
            stuck_duration: STUCK_DURATION,
            ..FaultParams::DEFAULT
        },
        ..PlantParams::DEFAULT
    }
}

/// The schedule of [`params`] set on an instantiated plant.
fn schedule(f: &Fmu) {
    assert_eq!(f.set("fault_onset", ONSET), fmi2OK);
    assert_eq!(f.set_bool("stuck_enabled", true), fmi2OK);
    assert_eq!(f.set("stuck_start", STUCK_START), fmi2OK);
    assert_eq!(f.set("stuck_duration", STUCK_DURATION), fmi2OK);
}

fn set_force(f: &Fmu, u: [f64; 2]) {
    assert_eq!(f.set("u_F1", u[0]), fmi2OK);
    assert_eq!(f.set("u_F2", u[1]), fmi2OK);
}

/// A plant in Continuous-Time Mode at t = 0 after the initial event; the event info.
fn running_me_plant() -> (Fmu, fmi2EventInfo) {
    let f = Fmu::new_me(&robot::DESCRIPTION);
    schedule(&f);
    f.init(None);
    let info = f.settle_event();
    assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2OK);
    (f, info)
}

/// Event Mode at `t` with the states `x`, the event settled, back into Continuous-Time Mode.
fn event_at(f: &Fmu, t: f64, x: &[f64; 4]) -> fmi2EventInfo {
    assert_eq!(fmi2SetTime(f.c, t), fmi2OK);
    // SAFETY: four values.
    assert_eq!(
        unsafe { fmi2SetContinuousStates(f.c, x.as_ptr(), 4) },
        fmi2OK
    );
    assert_eq!(fmi2EnterEventMode(f.c), fmi2OK);
    let info = f.settle_event();
    assert_eq!(fmi2EnterContinuousTimeMode(f.c), fmi2OK);
    info
}

fn core_rhs(p: &Plant, t: f64, phase: FaultPhase, x: &[f64; 4], u: [f64; 2]) -> [f64; 4] {
    let (q, q_dot) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
    let a = p.acceleration(t, phase, &q, &q_dot, &Vector2::new(u[0], u[1]));
    [x[2], x[3], a[0], a[1]]
}

fn bits(x: &[f64; 4]) -> [u64; 4] {
    x.map(f64::to_bits)
}

/// (t, [θ, φ, θ̇, φ̇], u_F) the solver might ask about in each phase: t at and around the
/// switches, a force beyond the 50 N actuator limit, states off any trajectory.
fn points(t0: f64) -> Vec<(f64, [f64; 4], [f64; 2])> {
    vec![
        (t0, [0.0, 0.0, 0.0, 0.0], U_F),
        (t0 + 0.1, [0.3, -0.2, 1.5, -0.7], [4.0, 3.0]),
        (t0 + 0.017, [1.1, 2.9, -3.0, 0.4], [60.0, -75.0]),
        (t0 + 0.2, [-0.4, 0.05, 0.0, 2.2], [-1.0, 0.0]),
    ]
}

#[test]
fn the_derivatives_are_the_cores_right_hand_side_bit_for_bit() {
    let core = Plant::new(params()).unwrap();
    let (f, info) = running_me_plant();
    assert_eq!(info.nextEventTimeDefined, fmi2True);
    assert_eq!(info.nextEventTime, ONSET);
    let faulty = FaultPhase {
        faulty: true,
        stuck: false,
    };
    let both = FaultPhase {
        faulty: true,
        stuck: true,
    };
    let check = |phase: FaultPhase, t0: f64, other: FaultPhase| {
        for (t, x, u) in points(t0) {
            set_force(&f, u);
            let got = f.derivatives_at(t, &x);
            let want = core_rhs(&core, t, phase, &x, u);
            assert_eq!(bits(&got), bits(&want), "t = {t}, x = {x:?}, u_F = {u:?}");
            // The phase matters here: the check would see the wrong one.
            let wrong = core_rhs(&core, t, other, &x, u);
            assert_ne!(bits(&got), bits(&wrong), "t = {t}: {phase:?} vs {other:?}");
        }
    };
    // Before the onset event, up to and past the onset instant: the healthy phase.
    check(FaultPhase::HEALTHY, 0.5, faulty);
    check(FaultPhase::HEALTHY, ONSET, faulty);
    let info = event_at(&f, ONSET, &[0.1, 0.2, 0.3, 0.4]);
    assert_eq!(info.valuesOfContinuousStatesChanged, fmi2True);
    assert_eq!(info.nextEventTime, STUCK_START);
    // After it: faulty, at the onset instant itself too (the right limit).
    check(faulty, ONSET, FaultPhase::HEALTHY);
    let info = event_at(&f, STUCK_START, &[0.1, 0.2, 0.3, 0.4]);
    assert_eq!(info.nextEventTime, STUCK_START + STUCK_DURATION);
    check(both, STUCK_START, faulty);
}

/// How the importer's RK4 treats the time events.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Events {
    /// Steps are shortened to end on nextEventTime, where Event Mode is entered.
    LandOn,
    /// Steps of 1 ms throughout; Event Mode at the first grid point at or past nextEventTime.
    Late,
    /// Steps of 1 ms throughout, never in Event Mode after the initial event.
    Ignore,
}

const H: f64 = 1e-3;
const STEPS: usize = 2000;

/// θ, φ at every 1 ms grid point over 2 s of the plant under a constant force, integrated by an
/// RK4 of the importer's through fmi2SetTime / fmi2SetContinuousStates / fmi2GetDerivatives.
fn model_exchange_rk4(events: Events) -> Vec<[f64; 2]> {
    let (f, info) = running_me_plant();
    set_force(&f, U_F);
    let mut x = [f64::NAN; 4];
    // SAFETY: four writable values.
    let s = unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4) };
    assert_eq!(s, fmi2OK);
    let mut next_event = (info.nextEventTimeDefined == fmi2True).then_some(info.nextEventTime);
    let mut t = 0.0;
    let mut out = vec![[x[0], x[1]]];
    let mut events_entered = 0;
    for k in 1..=STEPS {
        let grid = k as f64 * H;
        while t < grid {
            let end = match next_event {
                Some(te) if events == Events::LandOn && te < grid => te,
                _ => grid,
            };
            let h = end - t;
            let add = |x: &[f64; 4], d: &[f64; 4], s: f64| std::array::from_fn(|i| x[i] + d[i] * s);
            let k1 = f.derivatives_at(t, &x);
            let k2 = f.derivatives_at(t + 0.5 * h, &add(&x, &k1, 0.5 * h));
            let k3 = f.derivatives_at(t + 0.5 * h, &add(&x, &k2, 0.5 * h));
            let k4 = f.derivatives_at(end, &add(&x, &k3, h));
            x = std::array::from_fn(|i| x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * (h / 6.0));
            t = end;
            assert_eq!(fmi2SetTime(f.c, t), fmi2OK);
            // SAFETY: four values; two writable flags.
            unsafe {
                assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 4), fmi2OK);
                let (mut enter, mut terminate) = (fmi2True, fmi2True);
                let s = fmi2CompletedIntegratorStep(f.c, fmi2True, &mut enter, &mut terminate);
                assert_eq!((s, enter, terminate), (fmi2OK, fmi2False, fmi2False));
            }
            if events != Events::Ignore && next_event.is_some_and(|te| t >= te) {
                let info = event_at(&f, t, &x);
                // SAFETY: four writable values.
                let s = unsafe { fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4) };
                assert_eq!(s, fmi2OK);
                next_event = (info.nextEventTimeDefined == fmi2True).then_some(info.nextEventTime);
                events_entered += 1;
            }
        }
        out.push([x[0], x[1]]);
    }
    let expected = if events == Events::Ignore { 0 } else { 3 };
    assert_eq!(events_entered, expected, "{events:?}");
    out
}

/// The same run through the Co-Simulation FMU's own RK4, 1 ms communication steps.
fn co_simulation_rk4() -> Vec<[f64; 2]> {
    let f = Fmu::new(&robot::DESCRIPTION);
    schedule(&f);
    assert_eq!(f.set_int("integrator", Integrator::Rk4 as i32), fmi2OK);
    assert_eq!(f.set("internal_step", H), fmi2OK);
    f.init(None);
    set_force(&f, U_F);
    let mut out = vec![[f.get("theta"), f.get("phi")]];
    for k in 0..STEPS {
        assert_eq!(f.step(k as f64 * H, H), fmi2OK, "{:?}", f.messages());
        out.push([f.get("theta"), f.get("phi")]);
    }
    out
}

fn largest_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| [(x[0] - y[0]).abs(), (x[1] - y[1]).abs()])
        .fold(0.0, f64::max)
}

#[test]
fn an_rk4_landing_on_the_time_events_matches_co_simulation() {
    let cs = co_simulation_rk4();
    // The run goes somewhere: the angles move by more than the tolerances below.
    let moved = cs.last().unwrap()[0].abs().max(cs.last().unwrap()[1].abs());
    assert!(moved > 1e-2, "theta, phi at 2 s: {:?}", cs.last());
    let landing = largest_difference(&model_exchange_rk4(Events::LandOn), &cs);
    let late = largest_difference(&model_exchange_rk4(Events::Late), &cs);
    let ignoring = largest_difference(&model_exchange_rk4(Events::Ignore), &cs);
    eprintln!(
        "largest |Δθ|, |Δφ| against Co-Simulation RK4 over 2 s: landing on the events {landing:e} rad, entering Event Mode late {late:e} rad, ignoring the events {ignoring:e} rad"
    );
    assert!(landing <= 1e-12, "landing on the events: {landing:e} rad");
    assert!(late > 1e3 * 1e-12, "entering Event Mode late: {late:e} rad");
    assert!(
        ignoring > 1e6 * 1e-12,
        "ignoring the events: {ignoring:e} rad"
    );
}
