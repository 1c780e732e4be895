//! The FMI 3.0 state machines of Co-Simulation (the common states of FMI 3.0 §2.3 and Step Mode
//! of §4.2) and Model Exchange (Event and Continuous-Time Mode, §3.2): which function may be
//! called in which state. This FMU declares no event mode in Co-Simulation, no clocks, no
//! structural parameters and no intermediate update, so of the standard's states it visits
//! Instantiated, Initialization Mode, Step Mode (`State::StepComplete`, Co-Simulation), Event
//! and Continuous-Time Mode (Model Exchange) and Terminated, plus the error states; the
//! functions legal only in states it never enters (Configuration, Clock Activation,
//! Intermediate Update Mode, Scheduled Execution) are therefore never legal, and a call is an
//! illegal call sequence with a message.

use crate::fmi::Interface;
pub use crate::fmi::state::State;
use crate::fmi::state::mask;

use State::*;

/// Super state FMU State Settable (FMI 3.0 §2.3): SetDebugLogging, Reset, FreeInstance and
/// the FMU-state functions. An fmi3Error leads to Terminated (there is no Error state), so
/// `State::Error` is never entered by an FMI 3.0 instance.
const SETTABLE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    Terminated,
]);
/// fmi3Get{VariableType}: Instantiated (start values), Initialization Mode, Event Mode,
/// Continuous-Time Mode, Step Mode and Terminated.
const GETTERS: u16 = SETTABLE;
/// fmi3Set{VariableType}: Instantiated, Initialization Mode, Event Mode, Step Mode (inputs,
/// tunable).
const SETTERS: u16 = mask(&[Instantiated, InitializationMode, EventMode, StepComplete]);
/// fmi3SetFloat64 also in Continuous-Time Mode, for continuous inputs (`Instance::set` refuses
/// the fixed parameters).
const SET_FLOAT64: u16 = SETTERS | ContinuousTimeMode.bit();
/// Variable dependencies: any state but the error ones.
const DEPENDENCIES: u16 = SETTABLE;
/// Directional and adjoint derivatives: Initialization, Event, Continuous-Time and Step Mode,
/// Terminated.
const DERIVATIVES: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    Terminated,
]);
/// The Model Exchange evaluations: Initialization, Event and Continuous-Time Mode, Terminated.
const EVALUATIONS: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
]);
/// Clock intervals and shifts: Initialization and Event Mode (refused there: no clocks).
const CLOCK_TIMING: u16 = mask(&[InitializationMode, EventMode]);
/// Functions whose only states this FMU never enters (Event, Configuration, Reconfiguration
/// Mode, or another interface type's).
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
    SetDebugLogging = SETTABLE,
    FreeInstance = SETTABLE,
    EnterInitializationMode = mask(&[Instantiated]),
    ExitInitializationMode = mask(&[InitializationMode]),
    EnterEventMode = mask(&[StepComplete, ContinuousTimeMode]),
    Terminate = mask(&[StepComplete, EventMode, ContinuousTimeMode]),
    Reset = SETTABLE,
    GetFloat32 = GETTERS, GetFloat64 = GETTERS, GetInt8 = GETTERS, GetUInt8 = GETTERS,
    GetInt16 = GETTERS, GetUInt16 = GETTERS, GetInt32 = GETTERS, GetUInt32 = GETTERS,
    GetInt64 = GETTERS, GetUInt64 = GETTERS, GetBoolean = GETTERS, GetString = GETTERS,
    GetBinary = GETTERS,
    GetClock = mask(&[EventMode]),
    SetFloat32 = SETTERS, SetFloat64 = SET_FLOAT64, SetInt8 = SETTERS, SetUInt8 = SETTERS,
    SetInt16 = SETTERS, SetUInt16 = SETTERS, SetInt32 = SETTERS, SetUInt32 = SETTERS,
    SetInt64 = SETTERS, SetUInt64 = SETTERS, SetBoolean = SETTERS, SetString = SETTERS,
    SetBinary = SETTERS,
    SetClock = mask(&[EventMode]),
    GetNumberOfVariableDependencies = DEPENDENCIES,
    GetVariableDependencies = DEPENDENCIES,
    GetFMUState = SETTABLE,
    SetFMUState = SETTABLE,
    FreeFMUState = SETTABLE,
    SerializedFMUStateSize = SETTABLE,
    SerializeFMUState = SETTABLE,
    DeserializeFMUState = SETTABLE,
    GetDirectionalDerivative = DERIVATIVES,
    GetAdjointDerivative = DERIVATIVES,
    EnterConfigurationMode = mask(&[Instantiated, EventMode, StepComplete]),
    ExitConfigurationMode = NEVER,
    GetIntervalDecimal = CLOCK_TIMING, GetIntervalFraction = CLOCK_TIMING,
    GetShiftDecimal = CLOCK_TIMING, GetShiftFraction = CLOCK_TIMING,
    SetIntervalDecimal = CLOCK_TIMING, SetIntervalFraction = CLOCK_TIMING,
    SetShiftDecimal = CLOCK_TIMING, SetShiftFraction = CLOCK_TIMING,
    EvaluateDiscreteStates = NEVER,
    UpdateDiscreteStates = mask(&[EventMode]),
    EnterContinuousTimeMode = mask(&[EventMode]),
    CompletedIntegratorStep = mask(&[ContinuousTimeMode]),
    SetTime = mask(&[EventMode, ContinuousTimeMode]),
    SetContinuousStates = mask(&[ContinuousTimeMode]),
    GetContinuousStateDerivatives = EVALUATIONS,
    GetEventIndicators = EVALUATIONS,
    GetContinuousStates = EVALUATIONS,
    GetNominalsOfContinuousStates = EVALUATIONS,
    GetNumberOfEventIndicators = SETTABLE,
    GetNumberOfContinuousStates = SETTABLE,
    EnterStepMode = NEVER,
    GetOutputDerivatives = mask(&[StepComplete, Terminated]),
    DoStep = mask(&[StepComplete]),
    ActivateModelPartition = NEVER,
}

impl Function {
    pub fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }

    /// The functions of Model Exchange only (FMI 3.0 §3.2) and of Co-Simulation only (§4.2);
    /// None for the common ones and those both share (the event functions) or neither uses
    /// here (Scheduled Execution's, refused in every state).
    pub fn interface(self) -> Option<Interface> {
        use Function::*;
        match self {
            EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetContinuousStateDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates
            | GetNumberOfEventIndicators
            | GetNumberOfContinuousStates => Some(Interface::ModelExchange),
            EnterStepMode | GetOutputDerivatives | DoStep => Some(Interface::CoSimulation),
            _ => None,
        }
    }
}

crate::fmi::state::impl_api!(Function);
