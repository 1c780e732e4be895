//! The fault schedule beyond the paper: a fault that recovers and a stuck actuator. Off by
//! default; when on, ρ and ς switch exactly at their times and the integrator lands there.

use nalgebra::Vector2;

use crf::robot::faults::{FaultParams, FaultPhase};
use crf::robot::{Plant, PlantParams};

fn plant(faults: FaultParams) -> Plant {
    Plant::new(PlantParams {
        faults,
        ..PlantParams::default()
    })
    .unwrap()
}

/// Steps of `h` from 0 to `t_end` with a fixed force; the state at the end.
fn run(p: &mut Plant, h: f64, t_end: f64) -> (Vector2<f64>, Vector2<f64>) {
    let n = (t_end / h).round() as u64;
    for k in 0..n {
        p.step(k as f64 * h, h, Vector2::new(1.5, -0.7));
    }
    (p.q(), p.q_dot())
}

#[test]
fn the_extensions_are_off_by_default_and_change_nothing_when_off() {
    let d = FaultParams::default();
    assert!(!d.recovers && !d.stuck);
    assert_eq!(d.switches().1, 1, "only the onset switches");
    // Changing the fields of a switched-off extension changes no bit of the trajectory.
    let moved = FaultParams {
        end: 10.5,
        stuck_start: 10.2,
        stuck_duration: 0.3,
        stuck_joint: 2,
        ..d
    };
    let (a, b) = (
        run(&mut plant(d), 1e-3, 11.0),
        run(&mut plant(moved), 1e-3, 11.0),
    );
    assert_eq!(a, b);
}

#[test]
fn a_recovering_fault_is_healthy_again_from_its_end() {
    let f = FaultParams {
        recovers: true,
        onset: 0.5,
        end: 0.8,
        ..FaultParams::default()
    };
    assert_eq!(f.phase_at(0.49, 0.0), FaultPhase::HEALTHY);
    assert!(f.phase_at(0.5, 0.0).faulty && f.phase_at(0.79, 0.0).faulty);
    assert_eq!(f.phase_at(0.8, 0.0), FaultPhase::HEALTHY);
    let mut p = plant(f);
    run(&mut p, 1e-3, 0.6);
    assert!(p.fault_state().rho[0] < 0.9, "faulty at 0.6 s");
    run_from(&mut p, 0.6, 0.9);
    let s = p.fault_state();
    assert_eq!((s.rho, s.bias), (Vector2::new(1.0, 1.0), Vector2::zeros()));
    // The applied force is u_F again: u = ρ u_F + ς with ρ = 1, ς = 0.
    assert_eq!(p.outputs().u, Vector2::new(1.5, -0.7));
}

fn run_from(p: &mut Plant, t0: f64, t1: f64) {
    let h = 1e-3;
    let n = ((t1 - t0) / h).round() as u64;
    for k in 0..n {
        p.step(t0 + k as f64 * h, h, Vector2::new(1.5, -0.7));
    }
}

#[test]
fn a_stuck_actuator_delivers_only_its_bias_over_its_window() {
    let f = FaultParams {
        stuck: true,
        stuck_joint: 2,
        stuck_start: 0.3,
        stuck_duration: 0.2,
        onset: 0.1,
        ..FaultParams::default()
    };
    let mut p = plant(f);
    run_from(&mut p, 0.0, 0.4);
    let s = p.fault_state();
    assert_eq!(s.rho[1], 0.0, "stuck φ actuator");
    assert!(s.rho[0] > 0.5, "θ keeps its gain fault");
    assert_eq!(p.outputs().u[1], f.bias[1], "u₂ = 0·u_F + ς₂");
    run_from(&mut p, 0.4, 0.6);
    assert!(p.fault_state().rho[1] > 0.2, "free again after 0.5 s");
}

#[test]
fn the_integrator_lands_on_every_switch() {
    // A step of 10 ms straddling the recovery at 0.505 s and the stuck window [0.502, 0.507)
    // gives the same state as steps of 1 ms that reach those times only through the split.
    let f = FaultParams {
        onset: 0.2,
        recovers: true,
        end: 0.505,
        stuck: true,
        stuck_start: 0.502,
        stuck_duration: 0.005,
        ..FaultParams::default()
    };
    let (mut a, mut b) = (plant(f), plant(f));
    run(&mut a, 1e-3, 0.5);
    run(&mut b, 1e-3, 0.5);
    a.step(0.5, 0.01, Vector2::new(1.5, -0.7));
    // The same interval cut by hand at the switches, each piece one step.
    let mut t = 0.5;
    for t1 in [0.502, 0.505, 0.507, 0.51] {
        b.step(t, t1 - t, Vector2::new(1.5, -0.7));
        t = t1;
    }
    let (ea, eb) = ((a.q() - b.q()).norm(), (a.q_dot() - b.q_dot()).norm());
    // Same pieces up to the RK4 sub-steps inside them (0.1 ms either way): round-off only.
    assert!(ea < 1e-12 && eb < 1e-10, "{ea:e} {eb:e}");
    // Not landing on them is visibly different: move the switches by 0.5 ms.
    let mut c = plant(FaultParams {
        end: 0.5055,
        stuck_start: 0.5025,
        ..f
    });
    run(&mut c, 1e-3, 0.5);
    c.step(0.5, 0.01, Vector2::new(1.5, -0.7));
    assert!((c.q_dot() - a.q_dot()).norm() > 1e3 * eb.max(1e-14));
}

#[test]
fn bad_schedules_are_rejected_with_their_field() {
    let bad = |f: FaultParams| f.validate("plant.faults").unwrap_err().field;
    let d = FaultParams::default();
    assert_eq!(
        bad(FaultParams {
            recovers: true,
            end: d.onset,
            ..d
        }),
        "plant.faults.end"
    );
    assert_eq!(
        bad(FaultParams {
            stuck_joint: 3,
            ..d
        }),
        "plant.faults.stuck_joint"
    );
    assert_eq!(
        bad(FaultParams {
            stuck_duration: 0.0,
            ..d
        }),
        "plant.faults.stuck_duration"
    );
    assert_eq!(bad(FaultParams { end: f64::NAN, ..d }), "plant.faults.end");
}
