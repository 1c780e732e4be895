//! Time-boxed proptest runs: a fuzzer runs chunks of cases from consecutive seeds until its
//! budget is spent, so the CI smoke run and a long run differ only in `CRF_FUZZ_SECONDS`.
#![allow(dead_code)]

use std::time::{Duration, Instant};

use proptest::strategy::Strategy;
use proptest::test_runner::{
    Config, FileFailurePersistence, RngSeed, TestCaseResult, TestError, TestRunner,
};

/// Seconds per fuzzer: `CRF_FUZZ_SECONDS`, else `default` (the smoke run).
pub fn seconds(default: f64) -> f64 {
    std::env::var("CRF_FUZZ_SECONDS")
        .ok()
        .map(|s| s.parse().expect("CRF_FUZZ_SECONDS is a number of seconds"))
        .unwrap_or(default)
}

/// The first seed: `CRF_FUZZ_SEED` to replay a run, else the clock (printed).
pub fn base_seed() -> u64 {
    std::env::var("CRF_FUZZ_SEED")
        .ok()
        .map(|s| s.parse().expect("CRF_FUZZ_SEED is a u64"))
        .unwrap_or_else(|| {
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .unwrap()
                .as_nanos() as u64
        })
}

/// Runs `test` on cases from `strategy` for `seconds`; returns the number of cases. A failure is
/// shrunk, written to `regressions` (replayed first on every later run) and panics.
pub fn run<S: Strategy>(
    name: &str,
    seconds: f64,
    source_file: &'static str,
    regressions: &'static str,
    strategy: S,
    test: impl Fn(S::Value) -> TestCaseResult,
) -> u64 {
    const CHUNK: u32 = 32;
    let seed = base_seed();
    let budget = Duration::from_secs_f64(seconds);
    let start = Instant::now();
    let mut cases = 0u64;
    let mut chunk = 0u64;
    while start.elapsed() < budget || chunk == 0 {
        let config = Config {
            cases: CHUNK,
            source_file: Some(source_file),
            // One file per fuzz binary, relative to the package root (cargo test's directory).
            failure_persistence: Some(Box::new(FileFailurePersistence::Direct(regressions))),
            rng_seed: RngSeed::Fixed(seed.wrapping_add(chunk)),
            // Shrinking a long call sequence is worth a while, not forever.
            max_shrink_time: 120_000,
            ..Config::default()
        };
        let mut runner = TestRunner::new(config);
        match runner.run(&strategy, &test) {
            Ok(()) => {}
            Err(TestError::Fail(why, input)) => panic!(
                "{name}: failed after {cases} cases (CRF_FUZZ_SEED={}): {why}\nminimal input: {input:#?}",
                seed.wrapping_add(chunk)
            ),
            Err(e) => panic!("{name}: {e}"),
        }
        cases += u64::from(CHUNK);
        chunk += 1;
    }
    eprintln!(
        "{name}: {cases} cases in {:.1} s (CRF_FUZZ_SEED={seed})",
        start.elapsed().as_secs_f64()
    );
    cases
}
