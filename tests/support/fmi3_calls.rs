//! Every FMI 3.0 instance function called with valid arguments, for the tests that need each
//! one called in a given state: the calling-sequence matrix (`tests/fmi/fmi3_sequence.rs`) and
//! the panic test (`tests/panic/fmi3_panic.rs`), through the host of `support/fmi3.rs`.

use std::ptr::{null, null_mut};

use crf::fmi::model::ModelDescription;
use crf::fmi::state::State;
use crf::fmi::variables::{Causality, VarType};
use crf::fmi3::exports::*;
use crf::fmi3::types::*;

use super::fmi3::Host3;

/// An FMU state of the model in Step Mode at t = 1 ms, owned by a helper instance, and its
/// bytes.
pub struct StateArgs {
    pub helper: Host3,
    pub bytes: Vec<u8>,
}

impl StateArgs {
    pub fn new(desc: &'static ModelDescription) -> Self {
        let helper = Host3::new(desc, "helper");
        helper.init();
        assert_eq!(helper.step(0.0, 1e-3).0, fmi3OK);
        let bytes = helper.serialize().unwrap();
        Self { helper, bytes }
    }

    /// A Model Exchange state of the model in Event Mode at t = 0 (just initialised).
    pub fn new_me(desc: &'static ModelDescription) -> Self {
        let helper = Host3::new_me(desc, "helper");
        helper.init();
        let bytes = helper.serialize().unwrap();
        Self { helper, bytes }
    }

    /// A new state object holding the helper's state, for a call on `c` in `state`. An FMU state
    /// is valid only in the instance that made it, so it is deserialised into `c` wherever the
    /// FMU-state functions are legal (super state FMU State Settable, FMI 3.0 §2.3: every state
    /// this FMU enters but Fatal); in Fatal every call is refused whatever its arguments, and the
    /// helper's own state object is passed.
    pub fn fresh(&self, c: fmi3Instance, state: State) -> Created {
        let mut s: fmi3FMUState = null_mut();
        // SAFETY: `c` and the helper are live; the bytes are the helper's state.
        unsafe {
            if state != State::Fatal {
                let st = fmi3DeserializeFMUState(c, self.bytes.as_ptr(), self.bytes.len(), &mut s);
                assert_eq!(st, fmi3OK);
                Created { owner: c, state: s }
            } else {
                assert_eq!(fmi3GetFMUState(self.helper.c, &mut s), fmi3OK);
                Created {
                    owner: self.helper.c,
                    state: s,
                }
            }
        }
    }
}

/// An FMU state a call left behind, and the instance that owns it (only that one may free it).
pub struct Created {
    pub owner: fmi3Instance,
    pub state: fmi3FMUState,
}

impl Created {
    /// Frees the state through its owner.
    ///
    /// # Safety
    /// The owner is a live instance.
    pub unsafe fn free(mut self) -> fmi3Status {
        // SAFETY: per the contract.
        unsafe { fmi3FreeFMUState(self.owner, &mut self.state) }
    }
}

pub fn first(desc: &ModelDescription, ty: VarType, causality: Causality) -> u32 {
    let kind = std::mem::discriminant(&ty);
    desc.variables
        .iter()
        .find(|v| std::mem::discriminant(&v.ty) == kind && v.causality == causality)
        .unwrap_or_else(|| panic!("{}: no {ty:?} {causality:?}", desc.model_name))
        .vr
}

/// How many dependencies an output has in `state` by the model description's rules (FMI 3.0
/// §2.4.8): its `<Output dependencies>` once initialised; before, as an `<InitialUnknown>`
/// without the attribute, every known of Initialization Mode (inputs, initial = exact, time).
pub fn dependency_count(desc: &ModelDescription, output: u32, state: State) -> usize {
    if matches!(state, State::Instantiated | State::InitializationMode) {
        // The computed variables (outputs, the derivatives) are unknowns, not knowns.
        let knowns = desc.variables.iter().filter(|v| !v.is_computed());
        knowns.count() + 1
    } else {
        desc.variable(output).unwrap().depends_on.len()
    }
}

/// Calls `function` with valid arguments (a variable of its type where the model has one, else
/// nvr = 0, a valid no-op) on an instance in `state` at time `t`; returns its status (None for
/// fmi3FreeInstance) and any FMU state it created.
///
/// # Safety
/// `c` is a live instance, freed by this very call for fmi3FreeInstance.
pub unsafe fn call_valid(
    function: &str,
    c: fmi3Instance,
    desc: &ModelDescription,
    t: f64,
    state: State,
    args: &StateArgs,
) -> (Option<fmi3Status>, Option<Created>) {
    let input = first(desc, VarType::Real, Causality::Input);
    let output = first(desc, VarType::Real, Causality::Output);
    let int32 = first(desc, VarType::Integer, Causality::Parameter);
    let boolean = first(desc, VarType::Boolean, Causality::Parameter);
    let enumeration = desc
        .variables
        .iter()
        .find(|v| matches!(v.ty, VarType::Enumeration(_)))
        .map(|v| v.vr);
    let vr = [output];
    // The model's own counts: a legal call is a valid one (no event indicators).
    let nx = desc.states().len();
    let (mut x, mut xs) = (0.0f64, [0.0f64; 4]);
    let states = [0.3, 0.2, 0.0, 0.0];
    let (mut n, mut ns) = (0usize, [0usize; 4]);
    let (mut b, mut b2, mut b3, mut b4, mut b5) = (false, false, false, false, false);
    let (mut u, mut u2) = (0u64, 0u64);
    let mut q: fmi3IntervalQualifier = 0;
    let mut created = None;
    let mut take = |s: Created| {
        if !s.state.is_null() {
            created = Some(s);
        }
    };
    let own = |s: fmi3FMUState| Created { owner: c, state: s };
    // SAFETY: every pointer points to live, sized, aligned local data.
    let status = unsafe {
        match function {
            "fmi3SetDebugLogging" => fmi3SetDebugLogging(c, false, 0, null()),
            "fmi3FreeInstance" => {
                fmi3FreeInstance(c);
                return (None, None);
            }
            "fmi3Reset" => fmi3Reset(c),
            "fmi3EnterInitializationMode" => {
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            "fmi3ExitInitializationMode" => fmi3ExitInitializationMode(c),
            "fmi3EnterEventMode" => fmi3EnterEventMode(c),
            "fmi3Terminate" => fmi3Terminate(c),
            "fmi3DoStep" => {
                let (mut e, mut s, mut r, mut l) = (false, false, false, 0.0);
                fmi3DoStep(c, t, 1e-3, false, &mut e, &mut s, &mut r, &mut l)
            }
            "fmi3EnterStepMode" => fmi3EnterStepMode(c),
            "fmi3EnterConfigurationMode" => fmi3EnterConfigurationMode(c),
            "fmi3ExitConfigurationMode" => fmi3ExitConfigurationMode(c),
            "fmi3GetFMUState" => {
                let mut s: fmi3FMUState = null_mut();
                let st = fmi3GetFMUState(c, &mut s);
                take(own(s));
                st
            }
            "fmi3SetFMUState" => {
                let s = args.fresh(c, state);
                let st = fmi3SetFMUState(c, s.state);
                take(s);
                st
            }
            "fmi3FreeFMUState" => {
                let mut s = args.fresh(c, state);
                let st = fmi3FreeFMUState(c, &mut s.state);
                take(s);
                st
            }
            "fmi3SerializedFMUStateSize" => {
                let s = args.fresh(c, state);
                let st = fmi3SerializedFMUStateSize(c, s.state, &mut n);
                take(s);
                st
            }
            "fmi3SerializeFMUState" => {
                let s = args.fresh(c, state);
                let mut buf = vec![0u8; args.bytes.len()];
                let st = fmi3SerializeFMUState(c, s.state, buf.as_mut_ptr(), buf.len());
                take(s);
                st
            }
            "fmi3DeserializeFMUState" => {
                let mut s: fmi3FMUState = null_mut();
                let st = fmi3DeserializeFMUState(c, args.bytes.as_ptr(), args.bytes.len(), &mut s);
                take(own(s));
                st
            }
            "fmi3GetNumberOfVariableDependencies" => {
                fmi3GetNumberOfVariableDependencies(c, output, &mut n)
            }
            "fmi3GetVariableDependencies" => {
                let k = dependency_count(desc, output, state);
                let (mut ed, mut ind, mut ei) = (vec![9; k], vec![0; k], vec![9; k]);
                let mut kinds = vec![0; k];
                fmi3GetVariableDependencies(
                    c,
                    output,
                    ed.as_mut_ptr(),
                    ind.as_mut_ptr(),
                    ei.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    k,
                )
            }
            "fmi3GetDirectionalDerivative" => {
                fmi3GetDirectionalDerivative(c, &output, 1, &input, 1, &1.0, 1, &mut x, 1)
            }
            "fmi3GetAdjointDerivative" => {
                fmi3GetAdjointDerivative(c, &output, 1, &input, 1, &1.0, 1, &mut x, 1)
            }
            "fmi3GetOutputDerivatives" => {
                fmi3GetOutputDerivatives(c, vr.as_ptr(), 1, &1, &mut x, 1)
            }
            "fmi3GetIntervalDecimal" => fmi3GetIntervalDecimal(c, &0, 1, &mut x, &mut q),
            "fmi3GetIntervalFraction" => fmi3GetIntervalFraction(c, &0, 1, &mut u, &mut u2, &mut q),
            "fmi3GetShiftDecimal" => fmi3GetShiftDecimal(c, &0, 1, &mut x),
            "fmi3GetShiftFraction" => fmi3GetShiftFraction(c, &0, 1, &mut u, &mut u2),
            "fmi3SetIntervalDecimal" => fmi3SetIntervalDecimal(c, &0, 1, &1.0),
            "fmi3SetIntervalFraction" => fmi3SetIntervalFraction(c, &0, 1, &1, &1000),
            "fmi3SetShiftDecimal" => fmi3SetShiftDecimal(c, &0, 1, &0.0),
            "fmi3SetShiftFraction" => fmi3SetShiftFraction(c, &0, 1, &0, &1000),
            "fmi3GetClock" => fmi3GetClock(c, &0, 1, &mut b),
            "fmi3SetClock" => fmi3SetClock(c, &0, 1, &true),
            "fmi3EvaluateDiscreteStates" => fmi3EvaluateDiscreteStates(c),
            "fmi3UpdateDiscreteStates" => {
                fmi3UpdateDiscreteStates(c, &mut b, &mut b2, &mut b3, &mut b4, &mut b5, &mut x)
            }
            "fmi3EnterContinuousTimeMode" => fmi3EnterContinuousTimeMode(c),
            "fmi3CompletedIntegratorStep" => fmi3CompletedIntegratorStep(c, false, &mut b, &mut b2),
            "fmi3SetTime" => fmi3SetTime(c, t),
            "fmi3SetContinuousStates" => fmi3SetContinuousStates(c, states.as_ptr(), nx),
            "fmi3GetContinuousStateDerivatives" => {
                fmi3GetContinuousStateDerivatives(c, xs.as_mut_ptr(), nx)
            }
            "fmi3GetEventIndicators" => fmi3GetEventIndicators(c, xs.as_mut_ptr(), 0),
            "fmi3GetContinuousStates" => fmi3GetContinuousStates(c, xs.as_mut_ptr(), nx),
            "fmi3GetNominalsOfContinuousStates" => {
                fmi3GetNominalsOfContinuousStates(c, xs.as_mut_ptr(), nx)
            }
            "fmi3GetNumberOfEventIndicators" => fmi3GetNumberOfEventIndicators(c, &mut ns[0]),
            "fmi3GetNumberOfContinuousStates" => fmi3GetNumberOfContinuousStates(c, &mut ns[1]),
            "fmi3ActivateModelPartition" => fmi3ActivateModelPartition(c, 0, t),
            "fmi3GetFloat64" => fmi3GetFloat64(c, &output, 1, &mut x, 1),
            "fmi3SetFloat64" => fmi3SetFloat64(c, &input, 1, &0.25, 1),
            "fmi3GetInt32" => {
                let mut i = 0;
                fmi3GetInt32(c, &int32, 1, &mut i, 1)
            }
            "fmi3GetBoolean" => fmi3GetBoolean(c, &boolean, 1, &mut b, 1),
            "fmi3GetInt64" => {
                let mut i = 0;
                match enumeration {
                    Some(e) => fmi3GetInt64(c, &e, 1, &mut i, 1),
                    None => fmi3GetInt64(c, null(), 0, null_mut(), 0),
                }
            }
            // The other types name no variable of ours; nvr = 0 exercises the state check.
            "fmi3GetFloat32" => fmi3GetFloat32(c, null(), 0, null_mut(), 0),
            "fmi3GetInt8" => fmi3GetInt8(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt8" => fmi3GetUInt8(c, null(), 0, null_mut(), 0),
            "fmi3GetInt16" => fmi3GetInt16(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt16" => fmi3GetUInt16(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt32" => fmi3GetUInt32(c, null(), 0, null_mut(), 0),
            "fmi3GetUInt64" => fmi3GetUInt64(c, null(), 0, null_mut(), 0),
            "fmi3GetString" => fmi3GetString(c, null(), 0, null_mut(), 0),
            "fmi3GetBinary" => fmi3GetBinary(c, null(), 0, null_mut(), null_mut(), 0),
            "fmi3SetFloat32" => fmi3SetFloat32(c, null(), 0, null(), 0),
            "fmi3SetInt8" => fmi3SetInt8(c, null(), 0, null(), 0),
            "fmi3SetUInt8" => fmi3SetUInt8(c, null(), 0, null(), 0),
            "fmi3SetInt16" => fmi3SetInt16(c, null(), 0, null(), 0),
            "fmi3SetUInt16" => fmi3SetUInt16(c, null(), 0, null(), 0),
            "fmi3SetInt32" => fmi3SetInt32(c, null(), 0, null(), 0),
            "fmi3SetUInt32" => fmi3SetUInt32(c, null(), 0, null(), 0),
            "fmi3SetInt64" => fmi3SetInt64(c, null(), 0, null(), 0),
            "fmi3SetUInt64" => fmi3SetUInt64(c, null(), 0, null(), 0),
            "fmi3SetBoolean" => fmi3SetBoolean(c, null(), 0, null(), 0),
            "fmi3SetString" => fmi3SetString(c, null(), 0, null(), 0),
            "fmi3SetBinary" => fmi3SetBinary(c, null(), 0, null(), null(), 0),
            other => panic!("no call for {other}"),
        }
    };
    (Some(status), created)
}
