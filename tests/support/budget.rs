//! Fuzzer budgets. Plain `cargo test` (and so `make test`) runs a fixed number of cases from a
//! fixed seed, so two runs test the same inputs; `make fuzz-long` sets `CRF_FUZZ_SECONDS` and
//! runs chunks of cases from fresh seeds until that time is spent. `CRF_FUZZ_SEED` replays a
//! printed seed either way.

use std::time::{Duration, Instant};

use proptest::strategy::Strategy;
use proptest::test_runner::{
    Config, FileFailurePersistence, RngSeed, TestCaseResult, TestError, TestRunner,
};

/// How long one fuzzer runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Budget {
    /// This many cases (rounded up to whole chunks), the repeatable run.
    Cases(u64),
    /// Chunks of cases until this many seconds have passed.
    Seconds(f64),
}

/// `CRF_FUZZ_SECONDS` if set, else `Cases(cases)`.
pub fn from_env(cases: u64) -> Budget {
    match std::env::var("CRF_FUZZ_SECONDS") {
        Ok(s) => Budget::Seconds(s.parse().expect("CRF_FUZZ_SECONDS is a number of seconds")),
        Err(_) => Budget::Cases(cases),
    }
}

/// The first seed: `CRF_FUZZ_SEED` to replay a run; else a seed fixed by the fuzzer's name for
/// a case budget, or the clock for a time budget (printed either way).
pub fn base_seed(name: &str, budget: Budget) -> u64 {
    if let Ok(s) = std::env::var("CRF_FUZZ_SEED") {
        return s.parse().expect("CRF_FUZZ_SEED is a u64");
    }
    match budget {
        // FNV-1a of the name: each fuzzer its own fixed stream.
        Budget::Cases(_) => name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        }),
        Budget::Seconds(_) => std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap()
            .as_nanos() as u64,
    }
}

/// Runs `test` on cases from `strategy` within `budget`; returns the number of cases. A failure is
/// shrunk, written to `regressions` (replayed first on every later run) and panics.
pub fn run<S: Strategy>(
    name: &str,
    budget: Budget,
    source_file: &'static str,
    regressions: &'static str,
    strategy: S,
    test: impl Fn(S::Value) -> TestCaseResult,
) -> u64 {
    const CHUNK: u32 = 32;
    let seed = base_seed(name, budget);
    let start = Instant::now();
    let more = |cases: u64, chunk: u64| match budget {
        Budget::Cases(n) => cases < n || chunk == 0,
        Budget::Seconds(s) => start.elapsed() < Duration::from_secs_f64(s) || chunk == 0,
    };
    let mut cases = 0u64;
    let mut chunk = 0u64;
    while more(cases, chunk) {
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
