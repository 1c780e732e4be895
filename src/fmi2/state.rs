//! The FMI 2.0 state machines, Model Exchange (FMI 2.0 §3.2.3) and Co-Simulation (§4.2.4):
//! which function may be called in which state. A call outside its states is an illegal call
//! sequence. A Model Exchange instance never enters a step state and a Co-Simulation instance
//! never Event or Continuous-Time Mode, so one table serves both.

use crate::fmi::Interface;
pub use crate::fmi::state::State;
use crate::fmi::state::mask;

use State::*;

const ANY_BUT_FATAL: u16 = mask(&State::ALL) & !Fatal.bit();
/// FreeInstance, Reset and the FMU-state functions.
const LIFECYCLE: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
const GETTERS: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);
/// fmi2SetReal: in Continuous-Time Mode only continuous inputs, which `Instance::set` checks
/// (the parameters are fixed).
const SET_REAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    StepComplete,
]);
/// fmi2SetInteger, fmi2SetBoolean, fmi2SetString: not in Continuous-Time Mode.
const SETTERS: u16 = mask(&[Instantiated, InitializationMode, EventMode, StepComplete]);
/// The Model Exchange evaluations of the states (the table's GetContinuousStates,
/// GetEventIndicators columns).
const STATE_READ: u16 = mask(&[
    InitializationMode,
    EventMode,
    ContinuousTimeMode,
    Terminated,
    Error,
]);
const STATUS: u16 = mask(&[StepComplete, StepInProgress, StepFailed, Terminated]);

/// Every instance function of the FMI 2.0 co-simulation API, with its allowed states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

impl Function {
    pub fn name(self) -> &'static str {
        use Function::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            EnterEventMode => "fmi2EnterEventMode",
            NewDiscreteStates => "fmi2NewDiscreteStates",
            EnterContinuousTimeMode => "fmi2EnterContinuousTimeMode",
            CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            SetTime => "fmi2SetTime",
            SetContinuousStates => "fmi2SetContinuousStates",
            GetDerivatives => "fmi2GetDerivatives",
            GetEventIndicators => "fmi2GetEventIndicators",
            GetContinuousStates => "fmi2GetContinuousStates",
            GetNominalsOfContinuousStates => "fmi2GetNominalsOfContinuousStates",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
        }
    }

    fn allowed_mask(self) -> u16 {
        use Function::*;
        match self {
            SetDebugLogging => ANY_BUT_FATAL,
            FreeInstance
            | Reset
            | GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => LIFECYCLE,
            SetupExperiment | EnterInitializationMode => mask(&[Instantiated]),
            ExitInitializationMode => mask(&[InitializationMode]),
            Terminate => mask(&[EventMode, ContinuousTimeMode, StepComplete, StepFailed]),
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => GETTERS,
            SetReal => SET_REAL,
            SetInteger | SetBoolean | SetString => SETTERS,
            SetRealInputDerivatives => mask(&[Instantiated, InitializationMode, StepComplete]),
            EnterEventMode => mask(&[EventMode, ContinuousTimeMode]),
            NewDiscreteStates | EnterContinuousTimeMode => mask(&[EventMode]),
            CompletedIntegratorStep | SetContinuousStates => mask(&[ContinuousTimeMode]),
            SetTime => mask(&[EventMode, ContinuousTimeMode]),
            GetEventIndicators | GetContinuousStates => STATE_READ,
            GetDerivatives => mask(&[EventMode, ContinuousTimeMode, Terminated, Error]),
            GetNominalsOfContinuousStates => mask(&[
                Instantiated,
                EventMode,
                ContinuousTimeMode,
                Terminated,
                Error,
            ]),
            GetRealOutputDerivatives => {
                mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error])
            }
            DoStep => mask(&[StepComplete]),
            CancelStep => mask(&[StepInProgress]),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                STATUS
            }
        }
    }

    pub fn allowed_in(self, state: State) -> bool {
        self.allowed_mask() & state.bit() != 0
    }

    /// Model Exchange's functions (FMI 2.0 §3.2.2) and Co-Simulation's (§4.2.2); None for the
    /// common ones (§2.1).
    pub fn interface(self) -> Option<Interface> {
        use Function::*;
        match self {
            EnterEventMode
            | NewDiscreteStates
            | EnterContinuousTimeMode
            | CompletedIntegratorStep
            | SetTime
            | SetContinuousStates
            | GetDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates => Some(Interface::ModelExchange),
            SetRealInputDerivatives
            | GetRealOutputDerivatives
            | DoStep
            | CancelStep
            | GetStatus
            | GetRealStatus
            | GetIntegerStatus
            | GetBooleanStatus
            | GetStringStatus => Some(Interface::CoSimulation),
            _ => None,
        }
    }
}

crate::fmi::state::impl_api!(Function);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_few_rows_of_the_standard_table() {
        assert!(Function::DoStep.allowed_in(StepComplete));
        assert!(!Function::DoStep.allowed_in(InitializationMode));
        assert!(!Function::GetReal.allowed_in(Instantiated));
        assert!(Function::SetReal.allowed_in(Instantiated));
        assert!(!Function::SetReal.allowed_in(Terminated));
        assert!(!Function::CancelStep.allowed_in(StepComplete));
        assert!(Function::Reset.allowed_in(Error));
        assert!(!Function::Reset.allowed_in(Fatal));
        assert!(!Function::SetDebugLogging.allowed_in(Fatal));
        assert!(Function::Terminate.allowed_in(StepFailed));
        assert!(!Function::Terminate.allowed_in(Instantiated));
        assert!(Function::SetReal.allowed_in(ContinuousTimeMode));
        assert!(!Function::SetInteger.allowed_in(ContinuousTimeMode));
        assert!(Function::SetContinuousStates.allowed_in(ContinuousTimeMode));
        assert!(!Function::SetContinuousStates.allowed_in(EventMode));
        assert!(Function::NewDiscreteStates.allowed_in(EventMode));
        assert!(!Function::DoStep.allowed_in(ContinuousTimeMode));
    }
}
