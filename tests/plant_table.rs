//! The tabulated disk sums (docs/model.md §10) against the exact disk loop over whole runs: the
//! paper scenario's e₁ within 1e-9 rad of the exact path at every sample for AFTC and PID; the
//! exact path gives the fingerprinted trajectory bit for bit (fingerprints of its e₁
//! sequences); same bits on repeated runs and on other threads. AFFTC leaves its
//! bounds and amplifies any rounding (a 1e-15 rad change of θ(0) moves its e₁ by 5e-3 rad), so
//! there the table may move e₁ no more than that change of θ(0) does. All with the 0.1 ms RK4 the
//! fingerprints were taken with; the default scheme is tested in tests/core/integrator.rs.

use crf::control::Algorithm;
use crf::robot::integrator::Integrator;
use crf::robot::table::set_exact;
use crf::sim::Scenario;

#[path = "support/runs.rs"]
mod runs;
use runs::max_diff;

/// FNV-1a over the bits of e₁ at every sample, and the e₁ sequence itself.
fn run(algorithm: Algorithm) -> (u64, Vec<[f64; 2]>) {
    run_from(algorithm, 0.0)
}

fn run_from(algorithm: Algorithm, theta0: f64) -> (u64, Vec<[f64; 2]>) {
    let mut s = Scenario::default();
    s.controller.algorithm = algorithm;
    s.plant.q0[0] = theta0;
    s.plant.integrator = Integrator::Rk4;
    s.plant.internal_step = 1e-4;
    let e1 = runs::e1(&s);
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in e1.iter().flatten().flat_map(|x| x.to_bits().to_le_bytes()) {
        h = (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
    }
    (h, e1)
}

/// e₁ fingerprints of the paper scenario (60 001 samples) from the exact disk loop (no table) and
/// RK4 at 0.1 ms.
const BEFORE: [(Algorithm, u64); 3] = [
    (Algorithm::Aftc, 0x3cc9_82cf_7925_f1af),
    (Algorithm::Pid, 0x4eb9_0cf8_b5bf_f91c),
    (Algorithm::Afftc, 0xb0e2_1c03_4b49_80f2),
];

// One test: `set_exact` is process-wide, so the two modes must not run side by side.
#[test]
fn table_keeps_e1_within_1e_9_rad_of_the_exact_disk_loop() {
    for (algorithm, before) in BEFORE {
        set_exact(true);
        let (exact_hash, exact) = run(algorithm);
        set_exact(false);
        assert_eq!(
            exact_hash,
            before,
            "{}: the exact path no longer gives the old trajectory",
            algorithm.name()
        );
        let (hash, table) = run(algorithm);
        assert_ne!(hash, exact_hash, "the table path was not taken");
        assert_eq!(table.len(), exact.len());
        let worst = max_diff(&exact, &table);
        eprintln!("{}: max |Δe₁| = {worst:e} rad", algorithm.name());
        if algorithm == Algorithm::Afftc {
            set_exact(true);
            let nudged = max_diff(&exact, &run_from(algorithm, 1e-15).1);
            set_exact(false);
            eprintln!("  exact path with θ(0) = 1e-15 rad: max |Δe₁| = {nudged:e} rad");
            assert!(
                nudged > 1e-6,
                "AFFTC no longer amplifies rounding: test it to 1e-9"
            );
            assert!(worst <= 2.0 * nudged, "AFFTC: {worst:e} against {nudged:e}");
        } else {
            assert!(
                worst <= 1e-9,
                "{}: max |Δe₁| = {worst:e} rad",
                algorithm.name()
            );
        }

        // Repeated and on another thread: the same bits.
        assert_eq!(run(algorithm).0, hash, "{}: repeated run", algorithm.name());
        let other = std::thread::spawn(move || run(algorithm).0).join().unwrap();
        assert_eq!(other, hash, "{}: other thread", algorithm.name());
    }
}
