//! Controller robustness campaign (issue 5, item 7): N random fault, disturbance and mass
//! scenarios, drawn reproducibly from one seed, each run for every algorithm on a thread pool.
//! Every scenario is a complete [`Scenario`], so any one of them re-runs alone through
//! `crf simulate --scenario`.

pub mod draw;
pub mod report;
pub mod rng;

use rayon::prelude::*;

pub use draw::{Draw, FaultClass};
pub use report::{Stats, stats};

use crate::control::Algorithm;
use crate::params::ParamError;
use crate::sim::{Results, run};

#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    pub n: u64,
    pub seed: u64,
    /// Run length of every scenario, s.
    pub t_end: f64,
    pub algorithms: Vec<Algorithm>,
}

/// One scenario run with one algorithm.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    pub draw: Draw,
    pub results: Results,
}

impl Record {
    /// e₁ stayed strictly inside (k_b, k_c) at every sample and nothing became non-finite.
    pub fn inside(&self) -> bool {
        self.results.samples_outside_bounds == 0 && self.results.non_finite_at.is_none()
    }

    pub fn worst_mu(&self) -> f64 {
        self.results.max_mu[0].max(self.results.max_mu[1])
    }
}

/// Scenario `index` of the campaign run with `algorithm`, summary only (no per-sample rows).
pub fn record(config: &Config, index: u64, algorithm: Algorithm) -> Result<Record, ParamError> {
    let draw = Draw::new(config.seed, index, config.t_end);
    let summary = run(&draw.scenario(config.seed, config.t_end, algorithm), |_| {})?;
    Ok(Record {
        draw,
        results: summary.results,
    })
}

/// Runs the whole campaign on `jobs` threads. Records come back ordered by scenario index and
/// then algorithm, and each depends only on its own draw, so the result is the same for any
/// number of threads.
pub fn run_campaign(config: &Config, jobs: usize) -> Result<Vec<Record>, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| format!("thread pool: {e}"))?;
    let algorithms = config.algorithms.len() as u64;
    // One task per (scenario, algorithm), so that the slow and fast algorithms balance.
    let records: Result<Vec<Record>, ParamError> = pool.install(|| {
        (0..config.n * algorithms)
            .into_par_iter()
            .map(|k| {
                record(
                    config,
                    k / algorithms,
                    config.algorithms[(k % algorithms) as usize],
                )
            })
            .collect()
    });
    records.map_err(|e| format!("scenario: {e}"))
}
