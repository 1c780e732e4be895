//! The paper scenario (60 s, 1 ms) with each controller: what the README's results table says.

use crf::control::Algorithm;
use crf::sim::{self, Row, Scenario, Summary};

fn run(algorithm: Algorithm) -> (Summary, Vec<Row>) {
    let mut s = Scenario::default();
    s.controller.algorithm = algorithm;
    let mut rows = Vec::with_capacity(60_001);
    let summary = sim::run(&s, |r| rows.push(*r)).unwrap();
    (summary, rows)
}

fn all_finite(rows: &[Row]) -> bool {
    rows.iter().all(|r| {
        let c = &r.control;
        [
            r.q,
            r.q_dot,
            c.e1,
            c.mu,
            c.u_f,
            c.e2,
            c.eta1,
            c.w_hat_phi,
            c.delta_hat,
            c.s,
            c.fuzzy,
        ]
        .iter()
        .chain([r.plant.u, r.plant.d, r.plant.xi].iter())
        .all(|v| v.iter().all(|x| x.is_finite()))
    })
}

#[test]
fn aftc_keeps_e1_strictly_inside_the_funnel_and_beats_pid() {
    let (aftc, rows) = run(Algorithm::Aftc);
    assert_eq!(rows.len(), 60_001);
    assert!(all_finite(&rows));
    for r in &rows {
        let c = &r.control;
        for i in 0..2 {
            assert!(
                c.k_b[i] < c.e1[i] && c.e1[i] < c.k_c[i],
                "t = {}: e1[{i}] = {} outside ({}, {})",
                r.t,
                c.e1[i],
                c.k_b[i],
                c.k_c[i]
            );
        }
        assert!(c.bound_ok);
    }
    let res = &aftc.results;
    assert_eq!(res.samples_outside_bounds, 0);
    assert_eq!(res.first_exit_time, None);
    assert_eq!(res.barrier_clamps, 0);
    assert_eq!(
        res.observer_unstable, 0,
        "Ψ′(e2) stayed positive (docs/equations.md §8)"
    );
    assert!(res.max_mu.iter().all(|m| *m < 0.1), "{:?}", res.max_mu);
    assert_eq!(res.samples_saturated, 0);

    let (pid, _) = run(Algorithm::Pid);
    assert!(res.rmse_theta < pid.results.rmse_theta);
    assert!(res.rmse_phi < pid.results.rmse_phi);
    // Measured on our model (README, docs/results.md §1): far below the paper's 0.0102 / 0.0118.
    assert!(res.rmse_theta < 1e-3 && res.rmse_phi < 3e-3, "{res:?}");
}

#[test]
fn pid_leaves_the_funnel_before_the_fault() {
    // Measured: first exit at 0.699 s, on φ; the 5 sin t disturbance alone keeps φ's PID
    // error above ~0.18 rad (docs/equations.md §10.1), far outside k_c = 0.07.
    let (pid, rows) = run(Algorithm::Pid);
    assert!(all_finite(&rows));
    let res = &pid.results;
    let exit = res.first_exit_time.expect("PID leaves the bounds");
    assert!((0.5..1.0).contains(&exit), "first exit {exit}");
    assert!(
        res.samples_outside_bounds > 55_000,
        "{}",
        res.samples_outside_bounds
    );
    assert!(
        res.rmse_phi > 0.18,
        "docs/equations.md §10.1 lower bound for any plant: {}",
        res.rmse_phi
    );
    assert_eq!(res.samples_saturated, 0);
}

#[test]
fn afftc_leaves_the_funnel_within_a_second_and_stays_finite() {
    // Measured: the proposed completion (Γ_f = 50, σ_f = 0.1) cannot cancel gravity and the
    // 1.6 N friction bias at acceleration level on this light plant; its tangent barrier then
    // becomes sampled-data unstable and the command reaches the 50 N output limit (which keeps
    // it from the plant's actuator limit).
    let (afftc, rows) = run(Algorithm::Afftc);
    assert!(all_finite(&rows), "no NaN or Inf anywhere");
    let res = &afftc.results;
    assert_eq!(res.non_finite_at, None);
    let exit = res.first_exit_time.expect("AFFTC leaves the bounds");
    assert!(exit < 5.0, "paper: 'before 5 s'; ours {exit}");
    assert!(res.samples_outside_bounds > 50_000);
    assert!(res.barrier_clamps > 0 && res.samples_output_limited > 0);
    assert_eq!(res.samples_saturated, 0);
    assert!(res.rmse_theta > 0.1, "{res:?}");
}
