//! Generators of the fuzzers' inputs: numbers (plausible and hostile), value references,
//! names, GUIDs, FMI calls, and the damage done to state blobs.

use proptest::prelude::*;

use super::world::{SLOTS, STATE_SLOTS};

pub fn special_f64() -> impl Strategy<Value = f64> {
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
pub fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0f64,
        2 => 0.0..100.0f64,
        2 => special_f64(),
        1 => proptest::num::f64::ANY,
    ]
}

pub fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => 1e-5..2e-2f64,
        1 => 0.02..1.0f64,
        1 => special_f64(),
        1 => -1.0..0.0f64,
    ]
}

pub fn vr() -> impl Strategy<Value = u32> {
    prop_oneof![
        8 => 0u32..110,
        1 => any::<u32>(),
    ]
}

pub fn name() -> impl Strategy<Value = Option<String>> {
    prop_oneof![
        4 => "[a-z]{1,8}".prop_map(Some),
        2 => "\\PC{0,12}".prop_map(Some),
        1 => prop::sample::select(vec!["", " a b ", "%s%n%x", "plant ü 名", "file%20x"])
            .prop_map(|s| Some(s.to_string())),
        1 => Just(None),
    ]
}

/// The log categories the fuzzers pass to SetDebugLogging, by index: the declared ones, an
/// unknown one, an empty name.
pub fn categories(indices: &[usize]) -> Vec<std::ffi::CString> {
    const NAMES: [&str; 6] = [
        "logStatusError",
        "logStatusWarning",
        "logEvents",
        "logCalls",
        "logNonsense",
        "",
    ];
    indices
        .iter()
        .map(|i| std::ffi::CString::new(NAMES[*i]).unwrap())
        .collect()
}

#[derive(Debug, Clone)]
pub enum Guid {
    Model(usize),
    Garbage(String),
    Null,
}

pub fn guid() -> impl Strategy<Value = Guid> {
    prop_oneof![
        8 => (0..2usize).prop_map(Guid::Model),
        1 => "\\PC{0,40}".prop_map(Guid::Garbage),
        1 => Just(Guid::Null),
    ]
}

/// Damage done to a blob.
#[derive(Debug, Clone)]
pub enum Mutation {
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

pub fn mutation() -> impl Strategy<Value = Mutation> {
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

pub fn mutate(blob: &mut Vec<u8>, m: &Mutation, seeds: &[(String, Vec<u8>)]) {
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
pub fn reseal(blob: &mut [u8]) {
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
pub enum Op {
    /// Instantiate + setup + enter + exit with valid arguments: gets runs going.
    Boot {
        slot: usize,
        model: usize,
        algorithm: i32,
    },
    /// `fmu_type`: FMI 2.0's fmi2Type; for FMI 3.0 1 is co-simulation as provided, 0 Model
    /// Exchange, 2 eventModeUsed, 3 earlyReturnAllowed, others required intermediate variables.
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
    /// fmi2SetupExperiment; FMI 3.0 folds it into fmi3EnterInitializationMode.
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
    /// Getter family 0..5: FMI 2.0 Real, Integer, Boolean, String (3 and 4); FMI 3.0 Float64,
    /// Int32, Boolean, Int64, Int64 with one value too many.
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
    /// FMI 2.0: status family 0..5 with a status kind. FMI 3.0: variable dependencies (count,
    /// list, list with a wrong count) of value reference 4·|kind|.
    Status(usize, u8, i32),
    /// What the FMU does not provide or never allows, 0..8 (FMI 2.0: directional derivative,
    /// input derivatives, output derivatives, cancel step; FMI 3.0: eight of its refusals).
    Unsupported(usize, u8),
    Free(usize),
    /// Instantiate the plant for Model Exchange, initialise, take the first event update and
    /// enter Continuous-Time Mode: gets Model Exchange runs going.
    BootMe(usize),
    /// One Model Exchange call (on any instance: a Co-Simulation one must refuse it).
    Me(usize, Me),
    /// A serialised state of a fresh, initialised instance of the slot's model under the other
    /// interface type, into the slot: refused, with a message naming both interfaces.
    ForeignBlob(usize),
}

/// The Model Exchange calls, with hostile arguments: `null` passes NULL for the array or the
/// out-pointers, `n` is the array length the call is told (the plant has 4 continuous states
/// and no event indicators).
#[derive(Debug, Clone)]
pub enum Me {
    SetTime(f64),
    SetContinuousStates {
        x: Vec<f64>,
        null: bool,
    },
    GetDerivatives {
        n: usize,
        null: bool,
    },
    GetContinuousStates {
        n: usize,
        null: bool,
    },
    GetNominals {
        n: usize,
        null: bool,
    },
    GetEventIndicators {
        n: usize,
        null: bool,
    },
    /// fmi2NewDiscreteStates, fmi3UpdateDiscreteStates.
    UpdateDiscreteStates {
        null: bool,
    },
    EnterEventMode,
    EnterContinuousTimeMode,
    CompletedIntegratorStep {
        null: bool,
    },
    /// fmi3GetNumberOfContinuousStates (true) or ...EventIndicators (FMI 3.0 only; FMI 2.0
    /// calls fmi2GetEventIndicators with 0 instead).
    GetNumberOf {
        states: bool,
        null: bool,
    },
    /// n explicit Euler steps of h from the shadow's time, through SetTime, GetDerivatives,
    /// SetContinuousStates and CompletedIntegratorStep.
    Integrate {
        n: usize,
        h: f64,
    },
}

pub fn me() -> impl Strategy<Value = Me> {
    let null = || prop::bool::weighted(0.1);
    let n = || prop_oneof![6 => Just(4usize), 1 => 0..8usize, 1 => Just(usize::MAX)];
    prop_oneof![
        2 => prop_oneof![3 => 0.0..3.0f64, 1 => special_f64()].prop_map(Me::SetTime),
        2 => (prop::collection::vec(real(), 0..6), null())
            .prop_map(|(x, null)| Me::SetContinuousStates { x, null }),
        2 => (n(), null()).prop_map(|(n, null)| Me::GetDerivatives { n, null }),
        1 => (n(), null()).prop_map(|(n, null)| Me::GetContinuousStates { n, null }),
        1 => (n(), null()).prop_map(|(n, null)| Me::GetNominals { n, null }),
        1 => (prop_oneof![3 => Just(0usize), 1 => 1..5usize], null())
            .prop_map(|(n, null)| Me::GetEventIndicators { n, null }),
        2 => null().prop_map(|null| Me::UpdateDiscreteStates { null }),
        2 => Just(Me::EnterEventMode),
        2 => Just(Me::EnterContinuousTimeMode),
        1 => null().prop_map(|null| Me::CompletedIntegratorStep { null }),
        1 => (any::<bool>(), null()).prop_map(|(states, null)| Me::GetNumberOf { states, null }),
        3 => (1..40usize, step_size()).prop_map(|(n, h)| Me::Integrate { n, h }),
    ]
}

pub fn op() -> impl Strategy<Value = Op> {
    let s = || 0..SLOTS;
    let st = || 0..STATE_SLOTS;
    prop_oneof![
        6 => (s(), 0..2usize, 1..4i32).prop_map(|(slot, model, algorithm)| Op::Boot { slot, model, algorithm }),
        2 => (s(), name(), guid(), prop_oneof![8 => Just(1), 2 => Just(0), 1 => 2..5i32, 1 => any::<i32>()], any::<bool>())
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
        5 => (s(), 0..5u8, prop::collection::vec(vr(), 0..8)).prop_map(|(i, f, v)| Op::Get(i, f, v)),
        6 => (s(), 1..40usize, step_size()).prop_map(|(slot, n, h)| Op::Steps { slot, n, h }),
        2 => (s(), real(), step_size()).prop_map(|(slot, cp, h)| Op::DoStep { slot, cp, h }),
        2 => (s(), st()).prop_map(|(i, j)| Op::GetState(i, j)),
        2 => (s(), st()).prop_map(|(i, j)| Op::SetState(i, j)),
        1 => (s(), st()).prop_map(|(i, j)| Op::FreeState(i, j)),
        2 => (s(), st()).prop_map(|(i, j)| Op::Serialize(i, j)),
        2 => (s(), any::<usize>(), st(), prop::option::weighted(0.3, mutation()))
            .prop_map(|(slot, blob, state, damage)| Op::Deserialize { slot, blob, state, damage }),
        1 => (s(), 0..5u8, -1..5i32).prop_map(|(i, f, k)| Op::Status(i, f, k)),
        1 => (s(), 0..8u8).prop_map(|(i, f)| Op::Unsupported(i, f)),
        2 => s().prop_map(Op::Free),
        3 => s().prop_map(Op::BootMe),
        8 => (s(), me()).prop_map(|(i, m)| Op::Me(i, m)),
        1 => s().prop_map(Op::ForeignBlob),
    ]
}
