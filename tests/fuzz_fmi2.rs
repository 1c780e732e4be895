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

mod support;

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

use crf::fmi2::exports::*;
use crf::fmi2::model::ModelDescription;
use crf::fmi2::state::{Function, State};
use crf::fmi2::types::*;
use crf::fmi2::variables::VarType;
use crf::fmus::{controller, robot};
use support::corpus;
use support::host::Host;

const SMOKE_SECONDS: f64 = 30.0;
const REGRESSIONS: &str = "proptest-regressions/fuzz_fmi2.txt";
const SLOTS: usize = 3;
const STATE_SLOTS: usize = 4;
const MODELS: [&ModelDescription; 2] = [&robot::DESCRIPTION, &controller::DESCRIPTION];

// ---------------------------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------------------------

fn special_f64() -> impl Strategy<Value = f64> {
    prop::sample::select(vec![
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        f64::MAX,
        f64::MIN,
        f64::MIN_POSITIVE,
        5e-324,
        1e300,
        -1e300,
        1e-12,
        1.0,
        -1.0,
        60.0,
    ])
}

/// Mostly plausible numbers (so runs get going), often hostile ones.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0f64,
        2 => 0.0..100.0f64,
        2 => special_f64(),
        1 => proptest::num::f64::ANY,
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 1e-5..2e-2f64,
        1 => 0.02..1.0f64,
        1 => special_f64(),
        1 => -1.0..0.0f64,
    ]
}

fn vr() -> impl Strategy<Value = u32> {
    prop_oneof![
        8 => 0u32..110,
        1 => any::<u32>(),
    ]
}

fn name() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        4 => "[a-z]{1,8}".prop_map(Some),
        2 => "\\PC{0,12}".prop_map(Some),
        1 => prop::sample::select(vec!["", " a b ", "%s%n%x", "plant ü 名", "file%20x"])
            .prop_map(|s| Some(s.to_string())),
        1 => Just(None),
    ]
}

#[derive(Debug, Clone)]
enum Guid {
    Model(usize),
    Garbage(String),
    Null,
}

fn guid() -> impl Strategy<Value = Guid> {
    prop_oneof![
        8 => (0..2usize).prop_map(Guid::Model),
        1 => "\\PC{0,40}".prop_map(Guid::Garbage),
        1 => Just(Guid::Null),
    ]
}

/// Damage done to a blob.
#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    FlipBit(usize),
    SetByte(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    /// The first n bytes from another seed (a foreign header on this body).
    Splice(usize, usize),
    Append(Vec<u8>),
    Random(Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => any::<usize>().prop_map(Mutation::Truncate),
        4 => any::<usize>().prop_map(Mutation::FlipBit),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::SetByte(i, b)),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..9))
            .prop_map(|(i, b)| Mutation::Insert(i, b)),
        1 => (any::<usize>(), 1..64usize).prop_map(|(i, n)| Mutation::Delete(i, n)),
        1 => (any::<usize>(), 1..40usize).prop_map(|(s, n)| Mutation::Splice(s, n)),
        1 => prop::collection::vec(any::<u8>(), 1..16).prop_map(Mutation::Append),
        1 => prop::collection::vec(any::<u8>(), 0..2048).prop_map(Mutation::Random),
    ]
}

fn mutate(blob: &mut Vec<u8>, m: &Mutation, seeds: &[(String, Vec<u8>)]) {
    let at = |i: usize, len: usize| if len == 0 { 0 } else { i % len };
    match m {
        Mutation::Truncate(i) => blob.truncate(at(*i, blob.len())),
        Mutation::FlipBit(i) => {
            if !blob.is_empty() {
                let bit = at(*i, blob.len() * 8);
                blob[bit / 8] ^= 1 << (bit % 8);
            }
        }
        Mutation::SetByte(i, b) => {
            if !blob.is_empty() {
                let i = at(*i, blob.len());
                blob[i] = *b;
            }
        }
        Mutation::Insert(i, bytes) => {
            let i = at(*i, blob.len() + 1);
            blob.splice(i..i, bytes.iter().copied());
        }
        Mutation::Delete(i, n) => {
            let i = at(*i, blob.len());
            let end = (i + n).min(blob.len());
            blob.drain(i..end);
        }
        Mutation::Splice(s, n) => {
            let other = &seeds[s % seeds.len()].1;
            let n = (*n).min(other.len()).min(blob.len());
            blob[..n].copy_from_slice(&other[..n]);
        }
        Mutation::Append(bytes) => blob.extend_from_slice(bytes),
        Mutation::Random(bytes) => *blob = bytes.clone(),
    }
}

/// Rewrites the frame's length and CRC-32 so that damage inside the payload reaches the
/// payload parser instead of stopping at the checksum.
fn reseal(blob: &mut [u8]) {
    const HEADER: usize = 16;
    if blob.len() < HEADER + 4 {
        return;
    }
    let body = blob.len() - 4;
    blob[8..16].copy_from_slice(&((body - HEADER) as u64).to_le_bytes());
    let crc = crf::snapshot::crc32(&blob[..body]);
    blob[body..].copy_from_slice(&crc.to_le_bytes());
}

#[derive(Debug, Clone)]
enum Op {
    /// Instantiate + setup + enter + exit with valid arguments: gets runs going.
    Boot {
        slot: usize,
        model: usize,
        algorithm: i32,
    },
    Instantiate {
        slot: usize,
        name: Option<String>,
        guid: Guid,
        fmu_type: i32,
        logging: bool,
    },
    DebugLogging {
        slot: usize,
        on: bool,
        categories: Vec<usize>,
    },
    Setup {
        slot: usize,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    Enter(usize),
    Exit(usize),
    Terminate(usize),
    Reset(usize),
    SetReal(usize, Vec<(u32, f64)>),
    SetInteger(usize, Vec<(u32, i32)>),
    SetBoolean(usize, Vec<(u32, bool)>),
    SetString(usize, Vec<u32>),
    /// Getter family 0..4 (Real, Integer, Boolean, String).
    Get(usize, u8, Vec<u32>),
    /// n steps of h from the FMU's own last successful time.
    Steps {
        slot: usize,
        n: usize,
        h: f64,
    },
    DoStep {
        slot: usize,
        cp: f64,
        h: f64,
    },
    GetState(usize, usize),
    SetState(usize, usize),
    FreeState(usize, usize),
    Serialize(usize, usize),
    Deserialize {
        slot: usize,
        blob: usize,
        state: usize,
        damage: Option<Mutation>,
    },
    /// Status family 0..5 with a status kind.
    Status(usize, u8, i32),
    /// Directional derivative, input derivatives, output derivatives, cancel step.
    Unsupported(usize, u8),
    Free(usize),
}

fn op() -> impl Strategy<Value = Op> {
    let s = || 0..SLOTS;
    let st = || 0..STATE_SLOTS;
    prop_oneof![
        6 => (s(), 0..2usize, 1..4i32).prop_map(|(slot, model, algorithm)| Op::Boot { slot, model, algorithm }),
        2 => (s(), name(), guid(), prop_oneof![4 => Just(1), 1 => Just(0), 1 => any::<i32>()], any::<bool>())
            .prop_map(|(slot, name, guid, fmu_type, logging)| Op::Instantiate { slot, name, guid, fmu_type, logging }),
        1 => (s(), any::<bool>(), prop::collection::vec(0..6usize, 0..4))
            .prop_map(|(slot, on, categories)| Op::DebugLogging { slot, on, categories }),
        2 => (s(), prop::option::of(real()), prop_oneof![3 => Just(0.0), 1 => real()], prop::option::of(real()))
            .prop_map(|(slot, tolerance, start, stop)| Op::Setup { slot, tolerance, start, stop }),
        2 => s().prop_map(Op::Enter),
        2 => s().prop_map(Op::Exit),
        1 => s().prop_map(Op::Terminate),
        1 => s().prop_map(Op::Reset),
        6 => (s(), prop::collection::vec((vr(), real()), 0..6)).prop_map(|(i, v)| Op::SetReal(i, v)),
        2 => (s(), prop::collection::vec((vr(), prop_oneof![-3..40i32, any::<i32>()]), 0..4))
            .prop_map(|(i, v)| Op::SetInteger(i, v)),
        1 => (s(), prop::collection::vec((vr(), any::<bool>()), 0..4)).prop_map(|(i, v)| Op::SetBoolean(i, v)),
        1 => (s(), prop::collection::vec(vr(), 0..3)).prop_map(|(i, v)| Op::SetString(i, v)),
        5 => (s(), 0..4u8, prop::collection::vec(vr(), 0..8)).prop_map(|(i, f, v)| Op::Get(i, f, v)),
        6 => (s(), 1..40usize, step_size()).prop_map(|(slot, n, h)| Op::Steps { slot, n, h }),
        2 => (s(), real(), step_size()).prop_map(|(slot, cp, h)| Op::DoStep { slot, cp, h }),
        2 => (s(), st()).prop_map(|(i, j)| Op::GetState(i, j)),
        2 => (s(), st()).prop_map(|(i, j)| Op::SetState(i, j)),
        1 => (s(), st()).prop_map(|(i, j)| Op::FreeState(i, j)),
        2 => (s(), st()).prop_map(|(i, j)| Op::Serialize(i, j)),
        2 => (s(), any::<usize>(), st(), prop::option::weighted(0.3, mutation()))
            .prop_map(|(slot, blob, state, damage)| Op::Deserialize { slot, blob, state, damage }),
        1 => (s(), 0..5u8, -1..5i32).prop_map(|(i, f, k)| Op::Status(i, f, k)),
        1 => (s(), 0..4u8).prop_map(|(i, f)| Op::Unsupported(i, f)),
        2 => s().prop_map(Op::Free),
    ]
}

// ---------------------------------------------------------------------------------------------
// The sequence fuzzer
// ---------------------------------------------------------------------------------------------

static CALLS: AtomicU64 = AtomicU64::new(0);
/// Statuses seen, by value (OK, Warning, Discard, Error, Fatal, Pending).
static STATUSES: [AtomicU64; 6] = [const { AtomicU64::new(0) }; 6];
static STEPS_OK: AtomicU64 = AtomicU64::new(0);

/// An instance with the test's own idea of its state (None: not known, e.g. after a failed
/// step, which may or may not have moved it to Error).
struct Slot {
    host: Host,
    model: usize,
    state: Option<State>,
}

/// An FMU state pointer, the model it belongs to and the instance state it holds.
struct Saved {
    ptr: fmi2FMUstate,
    model: usize,
    state: Option<State>,
}

struct Blob {
    bytes: Vec<u8>,
    model: usize,
    state: Option<State>,
}

struct World {
    slots: Vec<Option<Slot>>,
    saved: Vec<Option<Saved>>,
    blobs: Vec<Blob>,
}

macro_rules! check {
    ($cond:expr, $($fmt:tt)+) => {
        if !$cond {
            return Err(TestCaseError::fail(format!($($fmt)+)));
        }
    };
}

fn count(status: fmi2Status) -> Result<(), TestCaseError> {
    CALLS.fetch_add(1, Relaxed);
    check!(
        (fmi2OK..=fmi2Pending).contains(&status),
        "status {status} is not an fmi2Status"
    );
    STATUSES[status as usize].fetch_add(1, Relaxed);
    check!(
        status != fmi2Fatal,
        "fmi2Fatal: an internal panic was caught"
    );
    check!(status != fmi2Pending, "fmi2Pending from a synchronous FMU");
    Ok(())
}

/// The state an allowed call leads to when it succeeds.
fn after_ok(f: Function, before: Option<State>) -> Option<State> {
    match f {
        Function::EnterInitializationMode => Some(State::InitializationMode),
        Function::ExitInitializationMode | Function::DoStep => Some(State::StepComplete),
        Function::Terminate => Some(State::Terminated),
        Function::Reset => Some(State::Instantiated),
        _ => before,
    }
}

impl World {
    fn new() -> Self {
        Self {
            slots: (0..SLOTS).map(|_| None).collect(),
            saved: (0..STATE_SLOTS).map(|_| None).collect(),
            blobs: Vec::new(),
        }
    }

    fn c(&self, slot: usize) -> fmi2Component {
        self.slots[slot]
            .as_ref()
            .map_or(std::ptr::null_mut(), |s| s.host.c)
    }

    /// One instance call: the status is valid; a failure is logged with the instance name and
    /// the function's name; the state machine's verdict and the test's shadow state agree.
    fn call(
        &mut self,
        slot: usize,
        f: Function,
        body: impl FnOnce(fmi2Component) -> fmi2Status,
    ) -> Result<fmi2Status, TestCaseError> {
        let c = self.c(slot);
        let before_log = self.slots[slot].as_ref().map_or(0, |s| s.host.log_len());
        let status = body(c);
        count(status)?;
        let Some(s) = self.slots[slot].as_mut() else {
            check!(
                status == fmi2Error,
                "{} on a NULL instance gave {status}",
                f.name()
            );
            return Ok(status);
        };
        let records = s.host.records();
        let new = &records[before_log..];
        for r in new {
            check!(
                r.name == s.host.name,
                "message for instance {:?} arrived as {:?}: {}",
                s.host.name,
                r.name,
                r.text
            );
        }
        let errors: Vec<_> = new
            .iter()
            .filter(|r| r.category == "logStatusError")
            .collect();
        let illegal = errors
            .iter()
            .any(|r| r.text.contains("illegal call sequence"));
        if status == fmi2OK {
            check!(
                errors.is_empty(),
                "{} returned fmi2OK but logged {:?}",
                f.name(),
                errors
            );
        } else {
            check!(
                errors
                    .iter()
                    .any(|r| r.status == status && r.text.starts_with(f.name())),
                "{} returned {status} without a message naming it: {new:?}",
                f.name()
            );
        }
        match s.state {
            Some(state) if !f.allowed_in(state) => {
                check!(
                    status == fmi2Error && illegal,
                    "{} in {state:?} gave {status} ({new:?}), not an illegal-sequence error",
                    f.name()
                );
                s.state = Some(State::Terminated);
            }
            known => {
                check!(
                    !(illegal && known.is_some()),
                    "{} in {known:?} (allowed) was called illegal: {new:?}",
                    f.name()
                );
                s.state = if illegal {
                    Some(State::Terminated)
                } else if status == fmi2OK {
                    after_ok(f, known)
                } else if f == Function::DoStep {
                    None // a rejected argument keeps the state, a failed step enters Error
                } else {
                    known // a rejected call changes nothing
                };
            }
        }
        Ok(status)
    }

    fn free(&mut self, slot: usize) {
        if let Some(mut s) = self.slots[slot].take() {
            s.host.free();
            CALLS.fetch_add(1, Relaxed);
        }
    }

    fn instantiate(
        &mut self,
        slot: usize,
        name: Option<&str>,
        guid: &Guid,
        fmu_type: i32,
        logging: bool,
    ) -> Result<(), TestCaseError> {
        self.free(slot);
        let (model, guid_text) = match guid {
            Guid::Model(m) => (Some(*m), Some(MODELS[*m].guid())),
            Guid::Garbage(g) => (MODELS.iter().position(|d| d.guid() == *g), Some(g.clone())),
            Guid::Null => (None, None),
        };
        let desc = MODELS[model.unwrap_or(0)];
        let host = match name {
            Some(n) => Host::instantiate(desc, n, guid_text.as_deref(), fmu_type, logging),
            None => {
                // A NULL instanceName: instantiate by hand.
                let log: Box<support::host::Log> = Box::default();
                let cb = support::host::callbacks(&*log);
                let g = guid_text
                    .as_ref()
                    .map(|g| std::ffi::CString::new(g.as_str()).unwrap());
                // SAFETY: NULL name, valid GUID or NULL, valid callbacks.
                let c = unsafe {
                    fmi2Instantiate(
                        std::ptr::null(),
                        fmu_type,
                        g.as_ref().map_or(std::ptr::null(), |g| g.as_ptr()),
                        std::ptr::null(),
                        &*cb,
                        0,
                        0,
                    )
                };
                check!(c.is_null(), "a NULL instanceName was accepted");
                let r = log.lock().unwrap().clone();
                check!(
                    r.iter().any(|r| r.text.contains("instanceName is NULL")),
                    "no message for a NULL instanceName: {r:?}"
                );
                CALLS.fetch_add(1, Relaxed);
                return Ok(());
            }
        };
        CALLS.fetch_add(1, Relaxed);
        let expected = model.is_some() && fmu_type == fmi2CoSimulation;
        check!(
            host.c.is_null() != expected,
            "fmi2Instantiate(guid {guid:?}, type {fmu_type}) gave {:?}",
            host.c
        );
        if host.c.is_null() {
            let r = host.records();
            check!(
                r.iter().any(|r| r.status == fmi2Error
                    && r.text.starts_with("fmi2Instantiate")
                    && r.name == host.name),
                "refused instantiate without a message: {r:?}"
            );
        } else {
            self.slots[slot] = Some(Slot {
                host,
                model: model.unwrap(),
                state: Some(State::Instantiated),
            });
        }
        Ok(())
    }

    fn model(&self, slot: usize) -> Option<usize> {
        self.slots[slot].as_ref().map(|s| s.model)
    }

    /// All Real variables of the slot's model: after fmi2OK every one is finite.
    fn check_reals(&mut self, slot: usize, why: &str) -> Result<(), TestCaseError> {
        let Some(m) = self.model(slot) else {
            return Ok(());
        };
        let vrs: Vec<u32> = MODELS[m]
            .variables
            .iter()
            .filter(|v| v.ty == VarType::Real)
            .map(|v| v.vr)
            .collect();
        let mut out = vec![f64::NAN; vrs.len()];
        let status = self.call(slot, Function::GetReal, |c| unsafe {
            fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        })?;
        if status == fmi2OK {
            for (vr, x) in vrs.iter().zip(&out) {
                check!(
                    x.is_finite(),
                    "after {why}: {} (vr {vr}) = {x} with fmi2OK",
                    MODELS[m].variables[*vr as usize].name
                );
            }
        }
        Ok(())
    }

    fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
        match op {
            Op::Boot {
                slot,
                model,
                algorithm,
            } => {
                let slot = *slot;
                self.instantiate(slot, Some("boot"), &Guid::Model(*model), 1, false)?;
                if *model == 1 {
                    let vr = controller::DESCRIPTION.by_name("algorithm").unwrap().vr;
                    self.call(slot, Function::SetInteger, |c| unsafe {
                        fmi2SetInteger(c, &vr, 1, algorithm)
                    })?;
                }
                self.call(slot, Function::SetupExperiment, |c| {
                    fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
                })?;
                self.call(slot, Function::EnterInitializationMode, |c| {
                    fmi2EnterInitializationMode(c)
                })?;
                let s = self.call(slot, Function::ExitInitializationMode, |c| {
                    fmi2ExitInitializationMode(c)
                })?;
                check!(s == fmi2OK, "default parameters rejected");
            }
            Op::Instantiate {
                slot,
                name,
                guid,
                fmu_type,
                logging,
            } => self.instantiate(*slot, name.as_deref(), guid, *fmu_type, *logging)?,
            Op::DebugLogging {
                slot,
                on,
                categories,
            } => {
                let names: Vec<std::ffi::CString> = categories
                    .iter()
                    .map(|i| {
                        let n = [
                            "logStatusError",
                            "logStatusWarning",
                            "logEvents",
                            "logCalls",
                            "logNonsense",
                            "",
                        ][*i];
                        std::ffi::CString::new(n).unwrap()
                    })
                    .collect();
                let ptrs: Vec<fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
                self.call(*slot, Function::SetDebugLogging, |c| unsafe {
                    fmi2SetDebugLogging(c, fmi2Boolean::from(*on), ptrs.len(), ptrs.as_ptr())
                })?;
            }
            Op::Setup {
                slot,
                tolerance,
                start,
                stop,
            } => {
                self.call(*slot, Function::SetupExperiment, |c| {
                    fmi2SetupExperiment(
                        c,
                        fmi2Boolean::from(tolerance.is_some()),
                        tolerance.unwrap_or(0.0),
                        *start,
                        fmi2Boolean::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    )
                })?;
            }
            Op::Enter(i) => {
                self.call(*i, Function::EnterInitializationMode, |c| {
                    fmi2EnterInitializationMode(c)
                })?;
            }
            Op::Exit(i) => {
                let s = self.call(*i, Function::ExitInitializationMode, |c| {
                    fmi2ExitInitializationMode(c)
                })?;
                if s == fmi2OK {
                    self.check_reals(*i, "fmi2ExitInitializationMode")?;
                }
            }
            Op::Terminate(i) => {
                self.call(*i, Function::Terminate, |c| fmi2Terminate(c))?;
            }
            Op::Reset(i) => {
                self.call(*i, Function::Reset, |c| fmi2Reset(c))?;
            }
            Op::SetReal(i, pairs) => {
                let (vrs, xs): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
                self.set_unchanged_on_error(*i, &vrs, |c| unsafe {
                    fmi2SetReal(c, vrs.as_ptr(), vrs.len(), xs.as_ptr())
                })?;
            }
            Op::SetInteger(i, pairs) => {
                let (vrs, xs): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                self.call(*i, Function::SetInteger, |c| unsafe {
                    fmi2SetInteger(c, vrs.as_ptr(), vrs.len(), xs.as_ptr())
                })?;
            }
            Op::SetBoolean(i, pairs) => {
                let vrs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
                let xs: Vec<fmi2Boolean> = pairs.iter().map(|p| fmi2Boolean::from(p.1)).collect();
                self.call(*i, Function::SetBoolean, |c| unsafe {
                    fmi2SetBoolean(c, vrs.as_ptr(), vrs.len(), xs.as_ptr())
                })?;
            }
            Op::SetString(i, vrs) => {
                let xs: Vec<fmi2String> = vrs.iter().map(|_| c"x".as_ptr()).collect();
                let s = self.call(*i, Function::SetString, |c| unsafe {
                    fmi2SetString(c, vrs.as_ptr(), vrs.len(), xs.as_ptr())
                })?;
                check!(
                    vrs.is_empty() || s != fmi2OK,
                    "fmi2SetString accepted vrs {vrs:?} of an FMU without String variables"
                );
            }
            Op::Get(i, family, vrs) => self.get(*i, *family, vrs)?,
            Op::Steps { slot, n, h } => {
                let mut t = f64::NAN;
                let s = self.call(*slot, Function::GetRealStatus, |c| unsafe {
                    fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t)
                })?;
                if s != fmi2OK {
                    return Ok(());
                }
                check!(t.is_finite(), "fmi2LastSuccessfulTime = {t}");
                for _ in 0..*n {
                    if self.do_step(*slot, t, *h)? != fmi2OK {
                        break;
                    }
                    t += h;
                }
            }
            Op::DoStep { slot, cp, h } => {
                self.do_step(*slot, *cp, *h)?;
            }
            Op::GetState(i, j) => {
                let mut ptr = self.saved[*j]
                    .as_ref()
                    .map_or(std::ptr::null_mut(), |s| s.ptr);
                let status = self.call(*i, Function::GetFMUstate, |c| unsafe {
                    fmi2GetFMUstate(c, &mut ptr)
                })?;
                if status == fmi2OK {
                    let model = self.model(*i).unwrap();
                    let state = self.slots[*i].as_ref().unwrap().state;
                    if let Some(old) = &self.saved[*j] {
                        check!(old.ptr == ptr, "an overwritten FMU state moved");
                        check!(
                            old.model == model,
                            "a state of the other FMU was overwritten"
                        );
                    }
                    self.saved[*j] = Some(Saved { ptr, model, state });
                }
            }
            Op::SetState(i, j) => {
                let (ptr, model, state) = self.saved[*j]
                    .as_ref()
                    .map_or((std::ptr::null_mut(), None, None), |s| {
                        (s.ptr, Some(s.model), s.state)
                    });
                let status = self.call(*i, Function::SetFMUstate, |c| unsafe {
                    fmi2SetFMUstate(c, ptr)
                })?;
                if status == fmi2OK {
                    check!(
                        model == self.model(*i),
                        "fmi2SetFMUstate accepted a state of model {model:?}"
                    );
                    self.slots[*i].as_mut().unwrap().state = state;
                }
            }
            Op::FreeState(i, j) => {
                let mut ptr = self.saved[*j]
                    .as_ref()
                    .map_or(std::ptr::null_mut(), |s| s.ptr);
                let status = self.call(*i, Function::FreeFMUstate, |c| unsafe {
                    fmi2FreeFMUstate(c, &mut ptr)
                })?;
                if status == fmi2OK {
                    check!(ptr.is_null(), "fmi2FreeFMUstate left the pointer set");
                    self.saved[*j] = None;
                }
            }
            Op::Serialize(i, j) => self.serialize(*i, *j)?,
            Op::Deserialize {
                slot,
                blob,
                state,
                damage,
            } => self.deserialize(*slot, *blob, *state, damage.as_ref())?,
            Op::Status(i, family, kind) => self.status(*i, *family, *kind)?,
            Op::Unsupported(i, which) => {
                let vr = [0u32];
                let order = [1];
                let mut x = [0.0];
                let (f, status_of): (Function, Box<dyn FnOnce(fmi2Component) -> fmi2Status>) =
                    match which {
                        0 => (
                            Function::GetDirectionalDerivative,
                            Box::new(|c| unsafe {
                                fmi2GetDirectionalDerivative(
                                    c,
                                    vr.as_ptr(),
                                    1,
                                    vr.as_ptr(),
                                    1,
                                    x.as_ptr(),
                                    x.as_mut_ptr(),
                                )
                            }),
                        ),
                        1 => (
                            Function::SetRealInputDerivatives,
                            Box::new(|c| unsafe {
                                fmi2SetRealInputDerivatives(
                                    c,
                                    vr.as_ptr(),
                                    1,
                                    order.as_ptr(),
                                    x.as_ptr(),
                                )
                            }),
                        ),
                        2 => (
                            Function::GetRealOutputDerivatives,
                            Box::new(|c| unsafe {
                                fmi2GetRealOutputDerivatives(
                                    c,
                                    vr.as_ptr(),
                                    1,
                                    order.as_ptr(),
                                    x.as_mut_ptr(),
                                )
                            }),
                        ),
                        _ => (Function::CancelStep, Box::new(|c| fmi2CancelStep(c))),
                    };
                let s = self.call(*i, f, status_of)?;
                check!(s != fmi2OK, "{} succeeded but is not provided", f.name());
            }
            Op::Free(i) => self.free(*i),
        }
        Ok(())
    }

    /// fmi2SetReal; when it fails, the values it named read back unchanged.
    fn set_unchanged_on_error(
        &mut self,
        slot: usize,
        vrs: &[u32],
        body: impl FnOnce(fmi2Component) -> fmi2Status,
    ) -> Result<(), TestCaseError> {
        let readable = |w: &Self| {
            w.slots[slot].as_ref().is_some_and(|s| {
                s.state.is_some_and(|st| Function::GetReal.allowed_in(st))
                    && vrs.iter().all(|vr| {
                        MODELS[s.model]
                            .variable(*vr)
                            .is_some_and(|v| v.ty == VarType::Real)
                    })
            })
        };
        let snapshot = |w: &Self| -> Option<Vec<u64>> {
            let s = w.slots[slot].as_ref()?;
            let mut out = vec![0.0; vrs.len()];
            (s.host.get_real(vrs, &mut out) == fmi2OK)
                .then(|| out.iter().map(|x| x.to_bits()).collect())
        };
        let before = readable(self).then(|| snapshot(self)).flatten();
        let status = self.call(slot, Function::SetReal, body)?;
        if status != fmi2OK
            && let Some(before) = before
            && readable(self)
        {
            check!(
                snapshot(self) == Some(before),
                "a rejected fmi2SetReal changed vrs {vrs:?}"
            );
        }
        Ok(())
    }

    fn get(&mut self, slot: usize, family: u8, vrs: &[u32]) -> Result<(), TestCaseError> {
        let n = vrs.len();
        let p = vrs.as_ptr();
        match family {
            0 => {
                let mut out = vec![f64::NAN; n];
                let s = self.call(slot, Function::GetReal, |c| unsafe {
                    fmi2GetReal(c, p, n, out.as_mut_ptr())
                })?;
                if s == fmi2OK {
                    check!(
                        out.iter().all(|x| x.is_finite()),
                        "fmi2GetReal({vrs:?}) = {out:?} with fmi2OK"
                    );
                }
            }
            1 => {
                let mut out = vec![0; n];
                self.call(slot, Function::GetInteger, |c| unsafe {
                    fmi2GetInteger(c, p, n, out.as_mut_ptr())
                })?;
            }
            2 => {
                let mut out = vec![7; n];
                let s = self.call(slot, Function::GetBoolean, |c| unsafe {
                    fmi2GetBoolean(c, p, n, out.as_mut_ptr())
                })?;
                if s == fmi2OK {
                    check!(
                        out.iter().all(|b| *b == 0 || *b == 1),
                        "fmi2GetBoolean = {out:?}"
                    );
                }
            }
            _ => {
                let mut out = vec![std::ptr::null(); n];
                let s = self.call(slot, Function::GetString, |c| unsafe {
                    fmi2GetString(c, p, n, out.as_mut_ptr())
                })?;
                check!(n == 0 || s != fmi2OK, "fmi2GetString({vrs:?}) succeeded");
            }
        }
        Ok(())
    }

    fn do_step(&mut self, slot: usize, cp: f64, h: f64) -> Result<fmi2Status, TestCaseError> {
        let s = self.call(slot, Function::DoStep, |c| fmi2DoStep(c, cp, h, 0))?;
        if s == fmi2OK {
            STEPS_OK.fetch_add(1, Relaxed);
            check!(h.is_finite() && h > 0.0, "fmi2DoStep accepted h = {h}");
            self.check_reals(slot, "fmi2DoStep")?;
        }
        Ok(s)
    }

    fn serialize(&mut self, slot: usize, j: usize) -> Result<(), TestCaseError> {
        let ptr = self.saved[j]
            .as_ref()
            .map_or(std::ptr::null_mut(), |s| s.ptr);
        let mut size = usize::MAX;
        let s = self.call(slot, Function::SerializedFMUstateSize, |c| unsafe {
            fmi2SerializedFMUstateSize(c, ptr, &mut size)
        })?;
        if s != fmi2OK {
            return Ok(());
        }
        let saved = self.saved[j].as_ref().unwrap();
        check!(
            Some(saved.model) == self.model(slot),
            "sized a state of the other FMU"
        );
        check!(size < 1 << 20, "a state of {size} bytes");
        let (model, state) = (saved.model, saved.state);
        let mut bytes = vec![0u8; size];
        let s = self.call(slot, Function::SerializeFMUstate, |c| unsafe {
            fmi2SerializeFMUstate(c, ptr, bytes.as_mut_ptr() as *mut fmi2Byte, size)
        })?;
        if s == fmi2OK && self.blobs.len() < 8 {
            self.blobs.push(Blob {
                bytes,
                model,
                state,
            });
        }
        Ok(())
    }

    fn deserialize(
        &mut self,
        slot: usize,
        blob: usize,
        j: usize,
        damage: Option<&Mutation>,
    ) -> Result<(), TestCaseError> {
        if self.blobs.is_empty() {
            return Ok(());
        }
        let b = &self.blobs[blob % self.blobs.len()];
        let (model, state) = (b.model, b.state);
        let mut bytes = b.bytes.clone();
        if let Some(m) = damage {
            let seeds: Vec<(String, Vec<u8>)> = self
                .blobs
                .iter()
                .map(|b| (String::new(), b.bytes.clone()))
                .collect();
            mutate(&mut bytes, m, &seeds);
        }
        let intact = self
            .blobs
            .iter()
            .any(|o| o.model == model && o.bytes == bytes);
        let mut ptr: fmi2FMUstate = std::ptr::null_mut();
        let s = self.call(slot, Function::DeSerializeFMUstate, |c| unsafe {
            fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut ptr)
        })?;
        let Some(target) = self.model(slot) else {
            return Ok(());
        };
        if s == fmi2OK {
            check!(
                intact && target == model,
                "fmi2DeSerializeFMUstate accepted a damaged or foreign blob ({damage:?})"
            );
            if let Some(old) = self.saved[j].take() {
                self.free_saved(old);
            }
            self.saved[j] = Some(Saved { ptr, model, state });
        } else {
            check!(ptr.is_null(), "a rejected blob still produced a state");
            let allowed = self.slots[slot]
                .as_ref()
                .and_then(|s| s.state)
                .is_some_and(|st| Function::DeSerializeFMUstate.allowed_in(st));
            check!(
                !(allowed && intact && target == model),
                "an intact blob of the same FMU was rejected"
            );
        }
        Ok(())
    }

    fn status(&mut self, slot: usize, family: u8, kind: i32) -> Result<(), TestCaseError> {
        let (f, s) = match family {
            0 => {
                let mut v = -1;
                let f = Function::GetStatus;
                (
                    f,
                    self.call(slot, f, |c| unsafe { fmi2GetStatus(c, kind, &mut v) })?,
                )
            }
            1 => {
                let mut v = f64::NAN;
                let f = Function::GetRealStatus;
                let s = self.call(slot, f, |c| unsafe { fmi2GetRealStatus(c, kind, &mut v) })?;
                check!(s != fmi2OK || v.is_finite(), "fmi2GetRealStatus = {v}");
                (f, s)
            }
            2 => {
                let mut v = 0;
                let f = Function::GetIntegerStatus;
                (
                    f,
                    self.call(slot, f, |c| unsafe {
                        fmi2GetIntegerStatus(c, kind, &mut v)
                    })?,
                )
            }
            3 => {
                let mut v = 7;
                let f = Function::GetBooleanStatus;
                let s = self.call(slot, f, |c| unsafe {
                    fmi2GetBooleanStatus(c, kind, &mut v)
                })?;
                check!(s != fmi2OK || v == fmi2False, "fmi2GetBooleanStatus = {v}");
                (f, s)
            }
            _ => {
                let mut v = std::ptr::null();
                let f = Function::GetStringStatus;
                (
                    f,
                    self.call(slot, f, |c| unsafe { fmi2GetStringStatus(c, kind, &mut v) })?,
                )
            }
        };
        let _ = (f, s);
        Ok(())
    }

    /// Frees a state through a fresh instance of its model (states outlive their instance).
    fn free_saved(&self, s: Saved) {
        let h = Host::new(MODELS[s.model], "sweeper");
        let mut ptr = s.ptr;
        // SAFETY: a live state of this model.
        assert_eq!(unsafe { fmi2FreeFMUstate(h.c, &mut ptr) }, fmi2OK);
    }

    /// A free always works, in whatever state the case left an instance.
    fn teardown(&mut self) {
        for s in std::mem::take(&mut self.saved).into_iter().flatten() {
            self.free_saved(s);
        }
        for i in 0..SLOTS {
            self.free(i);
        }
    }
}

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
        for model in 0..2 {
            let h = target(model, 1);
            let (status, mut st) = h.deserialize(a);
            let own = corpus::is_robot(name) == (model == 0);
            assert_eq!(
                status == fmi2OK,
                own,
                "{name} into {}",
                MODELS[model].model_name
            );
            if own {
                unsafe { fmi2FreeFMUstate(h.c, &mut st) };
            }
        }
    }
}
