//! The FMI 3.0 co-simulation state machine (FMI 3.0 §4.3 and the common states of §3.2): which
//! function may be called in which state. This FMU declares no event mode, no clocks, no
//! structural parameters and no intermediate update, so of the standard's states it visits
//! Instantiated, Initialization Mode, Step Mode (`State::StepComplete`) and Terminated, plus the
//! error states; the functions legal only in states it never enters (Event, Configuration,
//! Intermediate Update Mode, the Model Exchange and Scheduled Execution modes) are therefore
//! never legal, and a call is an illegal call sequence with a message.

pub use crate::fmi::state::State;
use crate::fmi::state::mask;

use State::*;

const ANY_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
]);
/// FreeInstance, Reset and the FMU-state functions.
const LIFECYCLE: u16 = ANY_BUT_FATAL;
/// Getters; in Error for debugging only (as FMI 2.0).
const GETTERS: u16 = mask(&[InitializationMode, StepComplete, Terminated, Error]);
const SETTERS: u16 = mask(&[Instantiated, InitializationMode, StepComplete]);
/// Functions whose only states this FMU never enters.
const NEVER: u16 = 0;

macro_rules! functions {
    ($($f:ident = $mask:expr),* $(,)?) => {
        /// Every instance function of the FMI 3.0 API (all interface types), with its states.
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum Function { $($f),* }

        impl Function {
            pub const ALL: &[Function] = &[$(Function::$f),*];

            pub fn name(self) -> &'static str {
                match self { $(Function::$f => concat!("fmi3", stringify!($f))),* }
            }

            fn allowed_mask(self) -> u16 {
                match self { $(Function::$f => $mask),* }
            }
        }
    };
}

functions! {
    SetDebugLogging = ANY_BUT_FATAL,
    FreeInstance = LIFECYCLE,
    EnterInitializationMode = mask(&[Instantiated]),
    ExitInitializationMode = mask(&[InitializationMode]),
    EnterEventMode = mask(&[StepComplete]),
    Terminate = mask(&[StepComplete]),
    Reset = LIFECYCLE,
    GetFloat32 = GETTERS, GetFloat64 = GETTERS, GetInt8 = GETTERS, GetUInt8 = GETTERS,
    GetInt16 = GETTERS, GetUInt16 = GETTERS, GetInt32 = GETTERS, GetUInt32 = GETTERS,
    GetInt64 = GETTERS, GetUInt64 = GETTERS, GetBoolean = GETTERS, GetString = GETTERS,
    GetBinary = GETTERS,
    GetClock = NEVER,
    SetFloat32 = SETTERS, SetFloat64 = SETTERS, SetInt8 = SETTERS, SetUInt8 = SETTERS,
    SetInt16 = SETTERS, SetUInt16 = SETTERS, SetInt32 = SETTERS, SetUInt32 = SETTERS,
    SetInt64 = SETTERS, SetUInt64 = SETTERS, SetBoolean = SETTERS, SetString = SETTERS,
    SetBinary = SETTERS,
    SetClock = NEVER,
    GetNumberOfVariableDependencies = mask(&[InitializationMode, StepComplete, Terminated]),
    GetVariableDependencies = mask(&[InitializationMode, StepComplete, Terminated]),
    GetFMUState = LIFECYCLE,
    SetFMUState = LIFECYCLE,
    FreeFMUState = LIFECYCLE,
    SerializedFMUStateSize = LIFECYCLE,
    SerializeFMUState = LIFECYCLE,
    DeserializeFMUState = LIFECYCLE,
    GetDirectionalDerivative = mask(&[InitializationMode, StepComplete, Terminated]),
    GetAdjointDerivative = mask(&[InitializationMode, StepComplete, Terminated]),
    EnterConfigurationMode = mask(&[Instantiated, StepComplete]),
    ExitConfigurationMode = NEVER,
    GetIntervalDecimal = NEVER, GetIntervalFraction = NEVER, GetShiftDecimal = NEVER,
    GetShiftFraction = NEVER, SetIntervalDecimal = NEVER, SetIntervalFraction = NEVER,
    SetShiftDecimal = NEVER, SetShiftFraction = NEVER,
    EvaluateDiscreteStates = NEVER,
    UpdateDiscreteStates = NEVER,
    EnterContinuousTimeMode = NEVER,
    CompletedIntegratorStep = NEVER,
    SetTime = NEVER,
    SetContinuousStates = NEVER,
    GetContinuousStateDerivatives = NEVER,
    GetEventIndicators = NEVER,
    GetContinuousStates = NEVER,
    GetNominalsOfContinuousStates = NEVER,
    GetNumberOfEventIndicators = NEVER,
    GetNumberOfContinuousStates = NEVER,
    EnterStepMode = NEVER,
    GetOutputDerivatives = mask(&[StepComplete, Terminated]),
    DoStep = mask(&[StepComplete]),
    ActivateModelPartition = NEVER,
}

impl Function {
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }
}

crate::impl_api!(Function);
