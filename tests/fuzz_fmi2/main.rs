//! Fuzzing the FMI 2.0 layer on stable Rust with proptest (cargo-fuzz needs a nightly compiler,
//! and the project builds and tests with the machine's stable toolchain):
//!
//! * `call_sequences`: random sequences of FMI calls with random arguments against both FMUs,
//!   checked against invariants (valid statuses, finite outputs after fmi2OK, every failure
//!   logged with the instance name, illegal sequences rejected, a rejected set changes nothing,
//!   no internal panic, a free always works).
//! * `state_blobs`: the seed corpus (tests/fuzz-corpus/) mutated, and random bytes, into
//!   fmi2DeSerializeFMUstate: only an intact blob of the same FMU is accepted.
//!
//! Each fuzzer runs for `CRF_FUZZ_SECONDS` (default 30 s, the CI smoke run; the two run in
//! parallel). A long run: `make fuzz-long`, i.e.
//! `CRF_FUZZ_SECONDS=3600 cargo test --release --test fuzz_fmi2 -- --nocapture`.
//! `CRF_FUZZ_SEED=<n>` replays a printed seed; failures are kept in
//! proptest-regressions/fuzz_fmi2.txt and replayed first by every run.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

#[path = "../support/mod.rs"]
mod support;

/// Fails the current proptest case with a message (the case is then shrunk and saved).
macro_rules! check {
    ($cond:expr, $($fmt:tt)+) => {
        if !$cond {
            return Err(TestCaseError::fail(format!($($fmt)+)));
        }
    };
}

mod generate;
mod world;

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crf::fmi2::exports::*;
use crf::fmi2::types::*;
use generate::{mutate, mutation, op, reseal};
use support::corpus;
use support::host::Host;
use world::{CALLS, MODELS, STATUSES, STEPS_OK, World, count};

const SMOKE_SECONDS: f64 = 30.0;
const REGRESSIONS: &str = "proptest-regressions/fuzz_fmi2.txt";

#[test]
fn call_sequences() {
    let ops = prop::collection::vec(op(), 1..40);
    let cases = support::budget::run(
        "call_sequences",
        support::budget::seconds(SMOKE_SECONDS),
        file!(),
        REGRESSIONS,
        ops,
        |ops| {
            let mut w = World::new();
            let r = ops.iter().try_for_each(|op| w.apply(op));
            w.teardown();
            r
        },
    );
    let s: Vec<u64> = STATUSES.iter().map(|a| a.load(Relaxed)).collect();
    eprintln!(
        "call_sequences: {cases} cases, {} FMI calls (OK {}, Warning {}, Discard {}, Error {}), \
         {} successful steps",
        CALLS.load(Relaxed),
        s[0],
        s[1],
        s[2],
        s[3],
        STEPS_OK.load(Relaxed)
    );
    // A fuzzer that never gets past initialisation, or never hits an error, tests little.
    assert!(STEPS_OK.load(Relaxed) > 0 && s[3] > 0, "{s:?}");
}

// ---------------------------------------------------------------------------------------------
// The blob fuzzer
// ---------------------------------------------------------------------------------------------

/// An instance of each FMU in the state `which` (Instantiated, StepComplete, Terminated).
fn target(model: usize, which: u8) -> Host {
    let h = Host::new(MODELS[model], "target");
    if which > 0 {
        assert_eq!(fmi2SetupExperiment(h.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(h.c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(h.c), fmi2OK);
    }
    if which > 1 {
        assert_eq!(fmi2Terminate(h.c), fmi2OK);
    }
    h
}

#[test]
fn state_blobs() {
    let seeds = corpus::load();
    let n = seeds.len();
    let strategy = (
        0..n,
        prop::collection::vec(mutation(), 1..4),
        0..2usize,
        0..3u8,
        prop::bool::weighted(0.5),
    );
    let accepted = AtomicU64::new(0);
    let cases = support::budget::run(
        "state_blobs",
        support::budget::seconds(SMOKE_SECONDS),
        file!(),
        REGRESSIONS,
        strategy,
        |(seed, mutations, model, which, resealed)| {
            let mut blob = seeds[seed].1.clone();
            for m in &mutations {
                mutate(&mut blob, m, &seeds);
            }
            if resealed {
                reseal(&mut blob);
            }
            let h = target(model, which);
            let own = |(name, bytes): &(String, Vec<u8>)| {
                corpus::is_robot(name) == (model == 0) && *bytes == blob
            };
            let intact = seeds.iter().any(own);
            let before = h.log_len();
            let (status, st) = h.deserialize(&blob);
            count(status)?;
            if status != fmi2OK {
                check!(st.is_null(), "a rejected blob produced a state");
                check!(!intact, "an intact seed was rejected: {:?}", h.records());
                let r = h.records();
                check!(
                    r[before..]
                        .iter()
                        .any(|r| r.text.starts_with("fmi2DeSerializeFMUstate: ")
                            && r.status == fmi2Error),
                    "rejection without a message: {r:?}"
                );
                return Ok(());
            }
            accepted.fetch_add(1, Relaxed);
            // Without resealing, only an unchanged seed can pass the CRC-32 (a 2^-32 chance
            // per mutation otherwise): anything else accepted is a hole in the frame check.
            check!(
                intact || resealed,
                "a damaged blob passed the frame check: {mutations:?}"
            );
            // A resealed blob whose payload still parses is a valid state with other values:
            // it must restore and serialise back. An intact seed comes back byte for byte; a
            // resealed one may hold don't-care bytes (the stop time when none is set) that
            // saving writes canonically, so there save-after-restore must be a fixed point.
            let s = unsafe { fmi2SetFMUstate(h.c, st) };
            count(s)?;
            check!(
                s == fmi2OK,
                "deserialised but not restorable: {:?}",
                h.records()
            );
            let mut st = st;
            unsafe { fmi2FreeFMUstate(h.c, &mut st) };
            let fail = |s| TestCaseError::fail(format!("serialising a restored state: {s}"));
            let again = h.serialize().map_err(fail)?;
            if intact {
                check!(again == blob, "restore then save changed an intact seed");
            } else {
                let (s, mut st) = h.deserialize(&again);
                check!(s == fmi2OK, "a state this FMU saved was rejected");
                check!(
                    unsafe { fmi2SetFMUstate(h.c, st) } == fmi2OK,
                    "not restorable"
                );
                unsafe { fmi2FreeFMUstate(h.c, &mut st) };
                check!(
                    h.serialize().map_err(fail)? == again,
                    "save after restore is not stable"
                );
            }
            Ok(())
        },
    );
    eprintln!(
        "state_blobs: {cases} cases, {} blobs accepted (intact or resealed-and-valid)",
        accepted.load(Relaxed)
    );
}

/// The checked-in seeds are what the generator makes today (`make generate` rewrites them), and
/// each is accepted by its own FMU and rejected by the other.
#[test]
fn seed_corpus_is_current_and_valid() {
    let fresh = corpus::generate();
    if std::env::var_os("CRF_REGENERATE").is_some() {
        let dir = corpus::dir();
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for (name, bytes) in &fresh {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
    }
    let mut fresh_sorted = fresh.clone();
    fresh_sorted.sort();
    let stored = corpus::load();
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|s| s.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&stored), names(&fresh_sorted), "run `make generate`");
    for ((name, a), (_, b)) in stored.iter().zip(&fresh_sorted) {
        assert!(
            a == b,
            "{name} drifted from the generator: run `make generate`"
        );
        for (model, desc) in MODELS.iter().enumerate() {
            let h = target(model, 1);
            let (status, mut st) = h.deserialize(a);
            let own = corpus::is_robot(name) == (model == 0);
            assert_eq!(status == fmi2OK, own, "{name} into {}", desc.model_name);
            if own {
                unsafe { fmi2FreeFMUstate(h.c, &mut st) };
            }
        }
    }
}
