//! Comparing e₁ sequences of whole runs.

use crf::sim::{self, Scenario};

/// e₁ at every sample of a run of `s`.
pub fn e1(s: &Scenario) -> Vec<[f64; 2]> {
    let mut e1 = Vec::with_capacity(60_001);
    sim::run(s, |row| e1.push([row.control.e1[0], row.control.e1[1]])).unwrap();
    e1
}

/// Largest |Δe₁| over both joints and every sample.
pub fn max_diff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(a, b)| [(a[0] - b[0]).abs(), (a[1] - b[1]).abs()])
        .fold(0.0, f64::max)
}
