//! The plant's integrator: the default scheme and step (RK6 at 1 ms) keep the paper
//! scenario's e₁ within 1e-9 rad of a 0.01 ms RK4 reference and of RK4 at 0.1 ms,
//! at every sample, for AFTC and PID, and both schemes converge at their order on the plant
//! (halving the step divides the error by about 2⁶ and 2⁴), which shows the reference is
//! converged far below the errors measured. AFFTC amplifies any rounding by ~10¹²
//! (tests/plant_table.rs), so no change of arithmetic can hold it to 1e-9.

use crf::control::Algorithm;
use crf::robot::integrator::Integrator;
use crf::robot::plant::{Plant, PlantParams};
use crf::sim::Scenario;

use crate::support::runs;
use nalgebra::Vector2;
use runs::max_diff;

fn e1(algorithm: Algorithm, integrator: Integrator, internal_step: f64) -> Vec<[f64; 2]> {
    let mut s = Scenario::default();
    s.controller.algorithm = algorithm;
    s.plant.integrator = integrator;
    s.plant.internal_step = internal_step;
    runs::e1(&s)
}

#[test]
fn default_scheme_is_within_1e_9_rad_of_a_converged_rk4_reference() {
    let p = PlantParams::default();
    let (scheme, h) = (p.integrator, p.internal_step);
    assert_eq!(
        scheme,
        Integrator::Rk6,
        "the default scheme changed: re-measure"
    );
    for algorithm in [Algorithm::Aftc, Algorithm::Pid] {
        let name = algorithm.name();
        let reference = e1(algorithm, Integrator::Rk4, 1e-5);
        let before = e1(algorithm, Integrator::Rk4, 1e-4);
        let now = e1(algorithm, scheme, h);
        let err = max_diff(&now, &reference);
        let from_before = max_diff(&now, &before);
        eprintln!(
            "{name}: max |Δe₁| of RK6 at {h} s against RK4 at 0.01 ms {err:e} rad, against RK4 \
             at 0.1 ms {from_before:e} rad"
        );
        assert!(err <= 1e-9, "{name}: {err:e} rad");
        assert!(from_before <= 1e-9, "{name}: {from_before:e} rad");
        // Repeated and on another thread: the same bits.
        let bits = |e: &[[f64; 2]]| e.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(&e1(algorithm, scheme, h)),
            bits(&now),
            "{name}: repeated run"
        );
        let other = std::thread::spawn(move || e1(algorithm, scheme, h))
            .join()
            .unwrap();
        assert_eq!(bits(&other), bits(&now), "{name}: other thread");

        // The reference is converged far below that: RK4's own error shrinks at fourth order
        // down to it (halving 1 ms gives about 2⁴).
        let e_coarse = max_diff(&e1(algorithm, Integrator::Rk4, 1e-3), &reference);
        let e_fine = max_diff(&e1(algorithm, Integrator::Rk4, 5e-4), &reference);
        let ratio = e_coarse / e_fine;
        eprintln!("  RK4 at 1 / 0.5 ms: {e_coarse:e} / {e_fine:e} rad, ratio {ratio:.1}");
        assert!(ratio > 10.0 && ratio < 26.0, "{name}: RK4 ratio {ratio:.1}");
    }
}

/// The open-loop plant (friction, disturbance, faults from 0.5 s) under a held force, stepped in
/// 8 ms communication steps for 2 s: θ and φ at the end.
fn open_loop(integrator: Integrator, internal_step: f64) -> [f64; 2] {
    let mut p = PlantParams {
        integrator,
        internal_step,
        q0: [0.6, 0.2],
        q_dot0: [-0.5, 1.0],
        ..PlantParams::default()
    };
    p.faults.onset = 0.5;
    let mut plant = Plant::new(p).unwrap();
    let h = 8e-3;
    for k in 0..250 {
        let t = f64::from(k) * h;
        plant.step(t, h, Vector2::new(2.0 + t.sin(), -1.0));
    }
    [plant.q()[0], plant.q()[1]]
}

#[test]
fn both_schemes_converge_at_their_order_on_the_plant() {
    let reference = open_loop(Integrator::Rk4, 1e-5);
    for (scheme, order, coarse) in [(Integrator::Rk6, 6, 8e-3), (Integrator::Rk4, 4, 2e-3)] {
        let err = |h: f64| {
            let q = open_loop(scheme, h);
            (q[0] - reference[0]).abs().max((q[1] - reference[1]).abs())
        };
        let (e_coarse, e_fine) = (err(coarse), err(coarse / 2.0));
        let ratio = e_coarse / e_fine;
        eprintln!(
            "{} at {coarse} / {} s: {e_coarse:e} / {e_fine:e} rad, ratio {ratio:.1}",
            scheme.name(),
            coarse / 2.0
        );
        let want = f64::from(1 << order);
        assert!(
            ratio > 0.6 * want && ratio < 1.6 * want,
            "{} converges with ratio {ratio:.1}, not ≈ {want}",
            scheme.name()
        );
    }
}
