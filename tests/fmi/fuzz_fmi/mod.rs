//! Fuzzing the FMI 2.0 and FMI 3.0 layers on stable Rust with proptest (cargo-fuzz needs a
//! nightly compiler, and the project builds and tests with the machine's stable toolchain):
//!
//! * `call_sequences`: random sequences of FMI 2.0 calls with random arguments against both
//!   FMUs, checked against invariants (valid statuses, finite outputs after fmi2OK, every failure
//!   logged with the instance name, illegal sequences rejected, a rejected set changes nothing,
//!   no internal panic, a free always works).
//! * `fmi3_call_sequences`: the same generated sequences through the FMI 3.0 exports
//!   (`world3.rs`), against a shadow of the FMI 3.0 state machine that must match the FMU's
//!   state after every call, and truthful fmi3DoStep reports, blobs that round-trip.
//! * `state_blobs`: the seed corpus (tests/fuzz-corpus/) mutated, and random bytes, into
//!   fmi2DeSerializeFMUstate and fmi3DeserializeFMUState (in each standard's form and in the
//!   other's): only an intact blob of the same FMU and standard is accepted.
//!
//! Plain `cargo test` runs each fuzzer for a fixed number of cases from a fixed seed (the CI
//! smoke run, repeatable). A long run from fresh seeds: `make fuzz-long`, i.e.
//! `CRF_FUZZ_SECONDS=3600 cargo test --release --test fmi -- fuzz_fmi:: --nocapture`.
//! `CRF_FUZZ_SEED=<n>` replays a printed seed; failures are kept in
//! proptest-regressions/fuzz_fmi.txt and replayed first by every run.
#![cfg(all(target_arch = "x86_64", target_os = "linux"))]

/// Fails the current proptest case with a message (the case is then shrunk and saved).
macro_rules! check {
    ($cond:expr, $($fmt:tt)+) => {
        if !$cond {
            return Err(TestCaseError::fail(format!($($fmt)+)));
        }
    };
}

mod generate;
mod pool;
mod target;
mod world;
mod world3;

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crate::support::{self, corpus, regenerate};
use crf::fmi2::types::*;
use generate::{mutate, mutation, op, reseal};
use world::{MODELS, World, count, stats};
use world3::World3;

/// Cases per fuzzer in the smoke run: each about half a minute of a debug build on two cores.
const SMOKE_SEQUENCES: u64 = 2048;
const SMOKE_SEQUENCES_FMI3: u64 = 1024;
const SMOKE_BLOBS: u64 = 32768;
const REGRESSIONS: &str = "proptest-regressions/fuzz_fmi.txt";

#[test]
fn call_sequences() {
    sequences("call_sequences", SMOKE_SEQUENCES, |ops| {
        let mut w = World::new();
        let r = ops.iter().try_for_each(|op| w.apply(op));
        w.teardown();
        r
    });
}

#[test]
fn fmi3_call_sequences() {
    sequences("fmi3_call_sequences", SMOKE_SEQUENCES_FMI3, |ops| {
        let mut w = World3::new();
        let r = ops.iter().try_for_each(|op| w.apply(op));
        w.teardown();
        r
    });
}

/// The smoke run draws the same cases every time: two runs of one case budget see the same
/// call sequences, and two fuzzers do not share a stream.
#[test]
fn the_smoke_run_is_repeatable() {
    use std::sync::Mutex;
    use support::budget::{Budget, run};
    let draw = |name: &str| {
        let seen = Mutex::new(Vec::new());
        let ops = prop::collection::vec(op(), 1..40);
        run(name, Budget::Cases(64), file!(), REGRESSIONS, ops, |ops| {
            seen.lock().unwrap().push(format!("{ops:?}"));
            Ok(())
        });
        seen.into_inner().unwrap()
    };
    let first = draw("repeatable");
    assert!(first.len() >= 64, "{} cases", first.len()); // and the saved regressions first
    assert_eq!(first, draw("repeatable"), "one budget, two different runs");
    assert_ne!(
        first,
        draw("another fuzzer"),
        "two fuzzers drew the same cases"
    );
}

/// Runs a sequence fuzzer (`case`: one sequence through one standard's world), prints its
/// counts, and fails one that never got past initialisation or never hit an error (it would
/// test little).
fn sequences(
    name: &str,
    smoke_cases: u64,
    case: impl Fn(Vec<generate::Op>) -> Result<(), TestCaseError>,
) {
    let ops = prop::collection::vec(op(), 1..40);
    let budget = support::budget::from_env(smoke_cases);
    let cases = support::budget::run(name, budget, file!(), REGRESSIONS, ops, case);
    let (calls, s, steps) = stats();
    eprintln!(
        "{name}: {cases} cases, {calls} FMI calls (OK {}, Warning {}, Discard {}, Error {}), \
         {steps} successful steps",
        s[0], s[1], s[2], s[3]
    );
    assert!(steps > 0 && s[3] > 0, "{name}: {s:?}");
}

// ---------------------------------------------------------------------------------------------
// The blob fuzzer
// ---------------------------------------------------------------------------------------------

#[test]
fn state_blobs() {
    let seeds = corpus::load();
    // What an FMI 3.0 instance saves: the same seeds under FMI 3.0's kind.
    let seeds3: Vec<(String, Vec<u8>)> = seeds
        .iter()
        .map(|(n, b)| (n.clone(), target::as_fmi3(b)))
        .collect();
    let n = seeds.len();
    let strategy = (
        0..n,
        prop::collection::vec(mutation(), 1..4),
        0..2usize,
        0..3u8,
        prop::bool::weighted(0.5),
        // The target's standard and the seeds': FMI 2.0 both, FMI 3.0 both, FMI 2.0 seeds into
        // FMI 3.0, FMI 3.0 seeds into FMI 2.0.
        0..4u8,
    );
    let accepted = AtomicU64::new(0);
    let cases = support::budget::run(
        "state_blobs",
        support::budget::from_env(SMOKE_BLOBS),
        file!(),
        REGRESSIONS,
        strategy,
        |(seed, mutations, model, which, resealed, standards)| {
            let into_fmi3 = standards == 1 || standards == 2;
            let from = if standards % 2 == 1 { &seeds3 } else { &seeds };
            let mut blob = from[seed].1.clone();
            for m in &mutations {
                mutate(&mut blob, m, from);
            }
            if resealed {
                reseal(&mut blob);
            }
            let h = target::target(model, which, into_fmi3);
            // Intact: a seed of this FMU as this standard writes it.
            let own_seeds = if into_fmi3 { &seeds3 } else { &seeds };
            let intact = own_seeds
                .iter()
                .any(|(name, bytes)| corpus::is_robot(name) == (model == 0) && *bytes == blob);
            let before = h.messages().len();
            let (status, st) = h.deserialize(&blob);
            count(status)?;
            if status != 0 {
                check!(st.is_null(), "a rejected blob produced a state");
                check!(!intact, "an intact seed was rejected: {:?}", h.messages());
                let r = h.messages();
                check!(
                    r[before..]
                        .iter()
                        .any(|(s, text)| text.starts_with(h.deserializer()) && *s == 3),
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
            let s = h.set_state(st);
            count(s)?;
            check!(
                s == 0,
                "deserialised but not restorable: {:?}",
                h.messages()
            );
            h.free_state(st);
            let fail = |s| TestCaseError::fail(format!("serialising a restored state: {s}"));
            let again = h.serialize().map_err(fail)?;
            if intact {
                check!(again == blob, "restore then save changed an intact seed");
            } else {
                let (s, st) = h.deserialize(&again);
                check!(s == 0, "a state this FMU saved was rejected");
                check!(h.set_state(st) == 0, "not restorable");
                h.free_state(st);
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
    let dir = corpus::dir();
    if regenerate::regenerating() {
        // A seed the generator no longer makes goes too.
        let _ = std::fs::remove_dir_all(&dir);
    }
    for (name, bytes) in &fresh {
        regenerate::check_file(&dir.join(name), bytes);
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
        // Accepted by its own FMU only, and by each standard only in that standard's form.
        for (model, desc) in MODELS.iter().enumerate() {
            for (fmi3, blob) in [(false, a.clone()), (true, target::as_fmi3(a))] {
                for into_fmi3 in [false, true] {
                    let h = target::target(model, 1, into_fmi3);
                    let (status, st) = h.deserialize(&blob);
                    let own = corpus::is_robot(name) == (model == 0) && fmi3 == into_fmi3;
                    assert_eq!(
                        status == fmi2OK,
                        own,
                        "{name} (FMI 3.0 form: {fmi3}) into {} (FMI 3.0: {into_fmi3})",
                        desc.model_name
                    );
                    if own {
                        h.free_state(st);
                    }
                }
            }
        }
    }
}
