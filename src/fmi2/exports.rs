//! The functions of the FMI 2.0 API, the common ones, the Model Exchange ones and the
//! Co-Simulation ones, written once for every model. Each converts its C types and hands over to the shared driver
//! (`crate::fmi::ffi`: pointer checks, state machine, panic barrier) and `crate::fmi::instance`.
#![allow(non_snake_case, non_upper_case_globals)]

use std::ffi::{CStr, c_char};
use std::panic::catch_unwind;

use super::state::Function;
use super::types::*;
use crate::fmi::ffi::{self, call, out};
use crate::fmi::instance::{Fail, error};
use crate::fmi::logger::Sink;
use crate::fmi::variables::Access;
use crate::fmi::{Interface, Standard};

// ---------------------------------------------------------------------------------------------
// Common functions
// ---------------------------------------------------------------------------------------------

/// `"default"`: the standard platform types of `fmi2TypesPlatform.h`. Safe to call at any time.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `"2.0"`. Safe to call at any time.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// Arguments as in FMI 2.0: `instanceName` and `fmuGUID` NUL-terminated strings, `functions`
/// a valid callback struct whose logger stays callable for the instance's lifetime.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let _ = (fmuResourceLocation, visible);
    let f = catch_unwind(|| {
        if functions.is_null()
            || !(functions as usize).is_multiple_of(align_of::<fmi2CallbackFunctions>())
        {
            return None;
        }
        // SAFETY: non-null and aligned; the master owns a valid struct.
        let f = unsafe { &*functions };
        // Without a logger there is nothing to say why: NULL at once.
        f.logger
            .is_some()
            .then_some((f.logger, f.componentEnvironment))
    });
    let Ok(Some((logger, env))) = f else {
        return std::ptr::null_mut();
    };
    let request = ffi::Request {
        function: "fmi2Instantiate",
        token_name: "fmuGUID",
        instance_name: instanceName,
        token: fmuGUID,
        sink: logger.map(|callback| Box::new(Logger2 { callback, env }) as Box<dyn Sink>),
        logging_on: loggingOn != fmi2False,
        standard: Standard::Fmi2,
        interface: match fmuType {
            fmi2ModelExchange => Interface::ModelExchange,
            _ => Interface::CoSimulation,
        },
        models: &crate::models::MODELS,
    };
    // SAFETY: strings NUL-terminated per FMI.
    unsafe {
        ffi::instantiate(request, || {
            if fmuType == fmi2CoSimulation || fmuType == fmi2ModelExchange {
                Ok(())
            } else {
                Err(format!(
                    "fmuType = {fmuType} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        })
    }
}

/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: as documented.
    unsafe { ffi::free_instance(c) }
}

/// # Safety
/// `categories` points to `nCategories` strings (or `nCategories` is 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::set_debug_logging(
            c,
            Function::SetDebugLogging,
            loggingOn != fmi2False,
            nCategories,
            categories,
        )
    }
}

/// Start time, optional stop time (a step beyond it is an error) and tolerance (unused: the
/// plant integrates with a fixed-step scheme, `integrator` and `internal_step`). Safety: `c` is
/// an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    call(c, Function::SetupExperiment, |inst| {
        inst.setup_experiment(
            (toleranceDefined != fmi2False).then_some(tolerance),
            startTime,
            (stopTimeDefined != fmi2False).then_some(stopTime),
        )
    })
}

/// Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::EnterInitializationMode, |i| {
        i.enter_initialization_mode()
    })
}

/// Builds the model from the parameters; a rejected parameter is logged by name and leaves the
/// instance in initialisation mode. Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::ExitInitializationMode, |i| {
        i.exit_initialization_mode()
    })
}

/// Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    call(c, Function::Terminate, |i| i.terminate())
}

/// Back to the start values in Instantiated; a second run is bit-identical to the first.
/// Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    call(c, Function::Reset, |i| i.reset())
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        ffi::get(
            c,
            Function::GetReal,
            Access::Real,
            vr,
            nvr,
            value,
            nvr,
            |x| x,
        )
    }
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        ffi::get(
            c,
            Function::GetInteger,
            Access::Integer,
            vr,
            nvr,
            value,
            nvr,
            |x| x as fmi2Integer,
        )
    }
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        ffi::get(
            c,
            Function::GetBoolean,
            Access::Boolean,
            vr,
            nvr,
            value,
            nvr,
            |x| fmi2Boolean::from(x != 0.0),
        )
    }
}

/// This FMU has no String variables: any value reference is an error.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        ffi::get(
            c,
            Function::GetString,
            Access::String,
            vr,
            nvr,
            value,
            nvr,
            |_| std::ptr::null(),
        )
    }
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        ffi::set(
            c,
            Function::SetReal,
            Access::Real,
            vr,
            nvr,
            value,
            nvr,
            |x| x,
        )
    }
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        ffi::set(
            c,
            Function::SetInteger,
            Access::Integer,
            vr,
            nvr,
            value,
            nvr,
            f64::from,
        )
    }
}

/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        ffi::set(
            c,
            Function::SetBoolean,
            Access::Boolean,
            vr,
            nvr,
            value,
            nvr,
            |x| f64::from(u8::from(x != fmi2False)),
        )
    }
}

/// This FMU has no String variables: any value reference is an error.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        ffi::set(
            c,
            Function::SetString,
            Access::String,
            vr,
            nvr,
            value,
            nvr,
            |_| 0.0,
        )
    }
}

/// # Safety
/// `FMUstate` points to NULL or to a state of this instance's FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { ffi::get_fmu_state(c, Function::GetFMUstate, FMUstate) }
}

/// # Safety
/// `c` is an instance. `FMUstate` is only compared with the states this instance handed out.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    ffi::set_fmu_state(c, Function::SetFMUstate, FMUstate)
}

/// # Safety
/// `FMUstate` points to NULL or to a state of this FMU; it is NULL afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { ffi::free_fmu_state(c, Function::FreeFMUstate, FMUstate) }
}

/// # Safety
/// `FMUstate` is a state of this FMU, `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { ffi::serialized_size(c, Function::SerializedFMUstateSize, FMUstate, size) }
}

/// # Safety
/// `serializedState` points to `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::serialize(
            c,
            Function::SerializeFMUstate,
            FMUstate,
            serializedState as *mut u8,
            size,
        )
    }
}

/// # Safety
/// `serializedState` points to `size` readable bytes, `FMUstate` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::deserialize(
            c,
            Function::DeSerializeFMUstate,
            serializedState as *const u8,
            size,
            FMUstate,
        )
    }
}

/// `providesDirectionalDerivative="false"`: always an error, never a wrong number.
///
/// # Safety
/// Pointer arguments as in FMI 2.0 (they are not read).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    dvKnown: *const fmi2Real,
    dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let _ = (
        vUnknown_ref,
        nUnknown,
        vKnown_ref,
        nKnown,
        dvKnown,
        dvUnknown,
    );
    call(c, Function::GetDirectionalDerivative, |_| {
        error("not provided (providesDirectionalDerivative=\"false\")")
    })
}

// ---------------------------------------------------------------------------------------------
// Model Exchange functions
// ---------------------------------------------------------------------------------------------

/// From Continuous-Time Mode (or again in Event Mode) into Event Mode. Safety: `c` is an
/// instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::EnterEventMode, |i| i.enter_event_mode())
}

/// Updates the discrete states at the current time and says when the next time event is.
///
/// # Safety
/// `fmi2eventInfo` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    fmi2eventInfo: *mut fmi2EventInfo,
) -> fmi2Status {
    call(c, Function::NewDiscreteStates, |inst| {
        // SAFETY: per the contract; checked before the update so a bad pointer changes nothing.
        let info = unsafe { out(fmi2eventInfo, "fmi2eventInfo")? };
        let update = inst.update_discrete_states()?;
        *info = fmi2EventInfo {
            newDiscreteStatesNeeded: fmi2False,
            terminateSimulation: fmi2False,
            nominalsOfContinuousStatesChanged: fmi2False,
            valuesOfContinuousStatesChanged: fmi2Boolean::from(update.restart),
            nextEventTimeDefined: fmi2Boolean::from(update.next_event_time.is_some()),
            nextEventTime: update.next_event_time.unwrap_or(0.0),
        };
        Ok(fmi2OK)
    })
}

/// Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    call(c, Function::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

/// Nothing happens at an integrator step (no step events): never asks for Event Mode.
///
/// # Safety
/// `enterEventMode` and `terminateSimulation` are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    enterEventMode: *mut fmi2Boolean,
    terminateSimulation: *mut fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    call(c, Function::CompletedIntegratorStep, |_| {
        // SAFETY: per the contract.
        let (event, terminate) = unsafe {
            (
                out(enterEventMode, "enterEventMode")?,
                out(terminateSimulation, "terminateSimulation")?,
            )
        };
        *event = fmi2False;
        *terminate = fmi2False;
        Ok(fmi2OK)
    })
}

/// Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    call(c, Function::SetTime, |i| i.set_time(time))
}

/// # Safety
/// `x` points to `nx` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe { ffi::set_continuous_states(c, Function::SetContinuousStates, x, nx, "nx") }
}

/// # Safety
/// `derivatives` points to `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    derivatives: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            c,
            Function::GetDerivatives,
            derivatives,
            nx,
            "derivatives",
            "nx",
            |i, dx| i.get_derivatives(dx),
        )
    }
}

/// The models have no event indicators (nothing is discontinuous in the states): `ni` must be
/// 0.
///
/// # Safety
/// `eventIndicators` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    eventIndicators: *mut fmi2Real,
    ni: usize,
) -> fmi2Status {
    let _ = eventIndicators;
    // SAFETY: per the contract.
    unsafe { ffi::event_indicators(c, Function::GetEventIndicators, ni, "ni") }
}

/// # Safety
/// `x` points to `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    x: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            c,
            Function::GetContinuousStates,
            x,
            nx,
            "x",
            "nx",
            |i, x| i.get_continuous_states(x),
        )
    }
}

/// # Safety
/// `x_nominal` points to `nx` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    x_nominal: *mut fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            c,
            Function::GetNominalsOfContinuousStates,
            x_nominal,
            nx,
            "x_nominal",
            "nx",
            |i, x| i.get_nominals(x),
        )
    }
}

// ---------------------------------------------------------------------------------------------
// Co-simulation functions
// ---------------------------------------------------------------------------------------------

/// `canInterpolateInputs="false"`: input derivatives are not used; an error says so.
///
/// # Safety
/// Pointer arguments as in FMI 2.0 (they are not read).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    call(c, Function::SetRealInputDerivatives, |_| {
        error(
            "not supported (canInterpolateInputs=\"false\"): inputs are held constant over a step",
        )
    })
}

/// `maxOutputDerivativeOrder="0"`: an error, never a made-up derivative.
///
/// # Safety
/// Pointer arguments as in FMI 2.0 (they are not read).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    let _ = (vr, nvr, order, value);
    call(c, Function::GetRealOutputDerivatives, |_| {
        error("not supported (maxOutputDerivativeOrder=\"0\")")
    })
}

/// Advances from `currentCommunicationPoint` (checked against the FMU's time) over
/// `communicationStepSize` with the inputs held. Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    call(c, Function::DoStep, |inst| {
        inst.do_step(currentCommunicationPoint, communicationStepSize)
    })
}

/// Steps are synchronous, so there is never a step to cancel: only legal in StepInProgress,
/// which this FMU never enters. Safety: `c` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    call(c, Function::CancelStep, |_| Ok(fmi2OK))
}

/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    call(c, Function::GetStatus, |_| {
        // SAFETY: per the contract.
        let _ = unsafe { out(value, "value")? };
        match s {
            fmi2DoStepStatus => Err(Fail::Discard(
                "fmi2DoStepStatus is only defined after fmi2DoStep returned fmi2Pending, \
                 which this FMU never does"
                    .into(),
            )),
            _ => error(format!("status kind {s} has no fmi2Status value")),
        }
    })
}

/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    call(c, Function::GetRealStatus, |inst| {
        // SAFETY: per the contract.
        let v = unsafe { out(value, "value")? };
        match s {
            fmi2LastSuccessfulTime => {
                *v = inst.time();
                Ok(fmi2OK)
            }
            _ => error(format!("status kind {s} has no Real value")),
        }
    })
}

/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    call(c, Function::GetIntegerStatus, |_| {
        // SAFETY: per the contract.
        let _ = unsafe { out(value, "value")? };
        error(format!(
            "status kind {s}: FMI 2.0 defines no Integer status"
        ))
    })
}

/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    call(c, Function::GetBooleanStatus, |_| {
        // SAFETY: per the contract.
        let v = unsafe { out(value, "value")? };
        match s {
            // The slave never asks to end the simulation.
            fmi2Terminated => {
                *v = fmi2False;
                Ok(fmi2OK)
            }
            _ => error(format!("status kind {s} has no Boolean value")),
        }
    })
}

/// # Safety
/// `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    call(c, Function::GetStringStatus, |_| {
        // SAFETY: per the contract.
        let _ = unsafe { out(value, "value")? };
        match s {
            fmi2PendingStatus => Err(Fail::Discard(
                "fmi2PendingStatus is only defined while a step is pending, which never happens"
                    .into(),
            )),
            _ => error(format!("status kind {s} has no String value")),
        }
    })
}

/// The master's fmi2CallbackLogger with its componentEnvironment.
struct Logger2 {
    callback: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    env: fmi2ComponentEnvironment,
}

impl Sink for Logger2 {
    fn emit(&self, instance: &CStr, status: fmi2Status, category: &CStr, message: &CStr) {
        // SAFETY: all strings are NUL-terminated and outlive the call; the format "%s" consumes
        // exactly the one `const char*` passed, so no message text is taken as a format.
        unsafe {
            (self.callback)(
                self.env,
                instance.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
