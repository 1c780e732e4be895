//! The FMI 3.0 functions (Co-Simulation and Model Exchange; the Scheduled Execution ones exist
//! and refuse), written once for every model. Each converts its C types and hands over to the
//! shared driver (`crate::fmi::ffi`) and `crate::fmi::instance::Instance`, exactly as the FMI 2.0
//! exports do. What this FMU does not implement returns fmi3Error with the reason in the log.
#![allow(non_snake_case)]

use std::ffi::{CStr, c_char};
use std::panic::catch_unwind;

use super::dependencies;
use super::state::Function;
use super::types::*;
use crate::fmi::ffi::{self, call, out, slice_mut};
use crate::fmi::instance::error;
use crate::fmi::logger::{Logger, Sink};
use crate::fmi::variables::Access;
use crate::fmi::{Interface, OK, Standard};

/// `"3.0"`. Safe to call at any time.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3GetVersion() -> *const c_char {
    c"3.0".as_ptr()
}

/// A Model Exchange instance of a model that provides it (the plant), or NULL with the reason.
///
/// # Safety
/// Arguments as in FMI 3.0: strings NUL-terminated, `logMessage` stays callable for the
/// instance's lifetime.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateModelExchange(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = (resourcePath, visible);
    let request = ffi::Request {
        function: "fmi3InstantiateModelExchange",
        token_name: "instantiationToken",
        instance_name: instanceName,
        token: instantiationToken,
        sink: sink(logMessage, instanceEnvironment),
        logging_on: loggingOn,
        standard: Standard::Fmi3,
        interface: Interface::ModelExchange,
        models: &crate::models::MODELS,
    };
    // SAFETY: strings NUL-terminated per FMI.
    unsafe { ffi::instantiate(request, || Ok(())) }
}

/// No Scheduled Execution: this instantiate function logs why and returns NULL.
///
/// # Safety
/// Arguments as in FMI 3.0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    clockUpdate: fmi3ClockUpdateCallback,
    lockPreemption: fmi3LockPreemptionCallback,
    unlockPreemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let _ = (instantiationToken, resourcePath, visible, loggingOn);
    let _ = (clockUpdate, lockPreemption, unlockPreemption);
    // SAFETY: per the contract.
    unsafe {
        refuse_interface(
            instanceName,
            instanceEnvironment,
            logMessage,
            "Scheduled Execution",
        )
    }
}

/// # Safety
/// `name` NULL or NUL-terminated.
unsafe fn refuse_interface(
    name: fmi3String,
    env: fmi3InstanceEnvironment,
    log: fmi3LogMessageCallback,
    interface: &str,
) -> fmi3Instance {
    let _ = catch_unwind(|| {
        // SAFETY: per the contract.
        let name = (!name.is_null()).then(|| unsafe { CStr::from_ptr(name) });
        let logger = Logger::new(
            sink(log, env),
            name.map(CStr::to_owned).unwrap_or_default(),
            true,
        );
        logger.error(&format!(
            "fmi3Instantiate{}: this FMU provides Co-Simulation and Model Exchange, not \
             {interface}",
            interface.replace(' ', "")
        ));
    });
    std::ptr::null_mut()
}

/// # Safety
/// Arguments as in FMI 3.0: strings NUL-terminated, `requiredIntermediateVariables` points to
/// `nRequiredIntermediateVariables` value references, `logMessage` stays callable for the
/// instance's lifetime.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
    instanceName: fmi3String,
    instantiationToken: fmi3String,
    resourcePath: fmi3String,
    visible: fmi3Boolean,
    loggingOn: fmi3Boolean,
    eventModeUsed: fmi3Boolean,
    earlyReturnAllowed: fmi3Boolean,
    requiredIntermediateVariables: *const fmi3ValueReference,
    nRequiredIntermediateVariables: usize,
    instanceEnvironment: fmi3InstanceEnvironment,
    logMessage: fmi3LogMessageCallback,
    intermediateUpdate: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let _ = (
        resourcePath,
        visible,
        requiredIntermediateVariables,
        intermediateUpdate,
    );
    let request = ffi::Request {
        function: "fmi3InstantiateCoSimulation",
        token_name: "instantiationToken",
        instance_name: instanceName,
        token: instantiationToken,
        sink: sink(logMessage, instanceEnvironment),
        logging_on: loggingOn,
        standard: Standard::Fmi3,
        interface: Interface::CoSimulation,
        models: &crate::models::MODELS,
    };
    // SAFETY: strings NUL-terminated per FMI.
    unsafe {
        ffi::instantiate(request, || {
            // What the FMU cannot honour is refused, not silently ignored (docs/fmi3.md §2).
            if eventModeUsed {
                return Err("eventModeUsed = true, but this FMU has no event mode \
                            (hasEventMode=\"false\")"
                    .into());
            }
            if earlyReturnAllowed {
                return Err(
                    "earlyReturnAllowed = true, but this FMU never returns early \
                            (mightReturnEarlyFromDoStep=\"false\")"
                        .into(),
                );
            }
            if nRequiredIntermediateVariables != 0 {
                return Err(format!(
                    "{nRequiredIntermediateVariables} required intermediate variables, but this \
                     FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"
                ));
            }
            Ok(())
        })
    }
}

/// # Safety
/// `instance` is NULL or an instance from `fmi3InstantiateCoSimulation`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeInstance(instance: fmi3Instance) {
    // SAFETY: as documented.
    unsafe { ffi::free_instance(instance) }
}

/// # Safety
/// `categories` points to `nCategories` strings (or `nCategories` is 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetDebugLogging(
    instance: fmi3Instance,
    loggingOn: fmi3Boolean,
    nCategories: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::set_debug_logging(
            instance,
            Function::SetDebugLogging,
            loggingOn,
            nCategories,
            categories,
        )
    }
}

/// FMI 3.0 folds FMI 2.0's fmi2SetupExperiment into this call: the same checks of tolerance,
/// start and stop time. Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterInitializationMode(
    instance: fmi3Instance,
    toleranceDefined: fmi3Boolean,
    tolerance: fmi3Float64,
    startTime: fmi3Float64,
    stopTimeDefined: fmi3Boolean,
    stopTime: fmi3Float64,
) -> fmi3Status {
    call(instance, Function::EnterInitializationMode, |inst| {
        inst.setup_experiment(
            toleranceDefined.then_some(tolerance),
            startTime,
            stopTimeDefined.then_some(stopTime),
        )?;
        inst.enter_initialization_mode()
    })
}

/// Builds the model from the parameters, then Step Mode (Co-Simulation, no event mode) or
/// Event Mode (Model Exchange). Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3ExitInitializationMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::ExitInitializationMode, |i| {
        i.exit_initialization_mode()
    })
}

/// Model Exchange: from Continuous-Time Mode into Event Mode. Co-Simulation has no event mode.
/// Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterEventMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterEventMode, |inst| {
        if inst.interface == Interface::CoSimulation {
            return error(
                "this FMU has no event mode in Co-Simulation (hasEventMode=\"false\", \
                 eventModeUsed refused)",
            );
        }
        inst.enter_event_mode()
    })
}

/// Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Terminate(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::Terminate, |i| i.terminate())
}

/// Back to the start values in Instantiated. Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3Reset(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::Reset, |i| i.reset())
}

/// A getter and a setter per FMI 3.0 type; `$access` is the family of our variables they serve
/// (`Access::None`: no variable has this type, so any value reference is an error).
macro_rules! get_set {
    ($get:ident, $set:ident, $fget:ident, $fset:ident, $t:ty, $access:expr, $to:expr, $from:expr) => {
        /// # Safety
        /// `valueReferences` points to `nValueReferences`, `values` to `nValues` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *mut $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: per the contract.
            unsafe {
                ffi::get(
                    instance,
                    Function::$fget,
                    $access,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $to,
                )
            }
        }

        /// # Safety
        /// `valueReferences` points to `nValueReferences`, `values` to `nValues` elements.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            instance: fmi3Instance,
            valueReferences: *const fmi3ValueReference,
            nValueReferences: usize,
            values: *const $t,
            nValues: usize,
        ) -> fmi3Status {
            // SAFETY: per the contract.
            unsafe {
                ffi::set(
                    instance,
                    Function::$fset,
                    $access,
                    valueReferences,
                    nValueReferences,
                    values,
                    nValues,
                    $from,
                )
            }
        }
    };
}

get_set!(
    fmi3GetFloat64,
    fmi3SetFloat64,
    GetFloat64,
    SetFloat64,
    fmi3Float64,
    Access::Real,
    |x| x,
    |x| x
);
get_set!(
    fmi3GetInt32,
    fmi3SetInt32,
    GetInt32,
    SetInt32,
    fmi3Int32,
    Access::Integer,
    |x| x as fmi3Int32,
    f64::from
);
// Enumerations are read and written as Int64 (FMI 3.0 §2.2.6.2).
get_set!(
    fmi3GetInt64,
    fmi3SetInt64,
    GetInt64,
    SetInt64,
    fmi3Int64,
    Access::Int64,
    |x| x as fmi3Int64,
    |x| x as f64
);
get_set!(
    fmi3GetBoolean,
    fmi3SetBoolean,
    GetBoolean,
    SetBoolean,
    fmi3Boolean,
    Access::Boolean,
    |x| x != 0.0,
    |x| f64::from(u8::from(x))
);
get_set!(
    fmi3GetFloat32,
    fmi3SetFloat32,
    GetFloat32,
    SetFloat32,
    fmi3Float32,
    Access::None,
    |x| x as f32,
    f64::from
);
get_set!(
    fmi3GetInt8,
    fmi3SetInt8,
    GetInt8,
    SetInt8,
    fmi3Int8,
    Access::None,
    |x| x as i8,
    f64::from
);
get_set!(
    fmi3GetUInt8,
    fmi3SetUInt8,
    GetUInt8,
    SetUInt8,
    fmi3UInt8,
    Access::None,
    |x| x as u8,
    f64::from
);
get_set!(
    fmi3GetInt16,
    fmi3SetInt16,
    GetInt16,
    SetInt16,
    fmi3Int16,
    Access::None,
    |x| x as i16,
    f64::from
);
get_set!(
    fmi3GetUInt16,
    fmi3SetUInt16,
    GetUInt16,
    SetUInt16,
    fmi3UInt16,
    Access::None,
    |x| x as u16,
    f64::from
);
get_set!(
    fmi3GetUInt32,
    fmi3SetUInt32,
    GetUInt32,
    SetUInt32,
    fmi3UInt32,
    Access::None,
    |x| x as u32,
    f64::from
);
get_set!(
    fmi3GetUInt64,
    fmi3SetUInt64,
    GetUInt64,
    SetUInt64,
    fmi3UInt64,
    Access::None,
    |x| x as u64,
    |x| x as f64
);
get_set!(
    fmi3GetString,
    fmi3SetString,
    GetString,
    SetString,
    fmi3String,
    Access::None,
    |_| std::ptr::null(),
    |_| 0.0
);

/// No Binary variables: any value reference is an error.
///
/// # Safety
/// Arrays as in FMI 3.0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *mut usize,
    values: *mut fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    // SAFETY: per the contract.
    unsafe {
        ffi::get(
            instance,
            Function::GetBinary,
            Access::None,
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |_| std::ptr::null(),
        )
    }
}

/// No Binary variables: any value reference is an error.
///
/// # Safety
/// Arrays as in FMI 3.0.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetBinary(
    instance: fmi3Instance,
    valueReferences: *const fmi3ValueReference,
    nValueReferences: usize,
    valueSizes: *const usize,
    values: *const fmi3Binary,
    nValues: usize,
) -> fmi3Status {
    let _ = valueSizes;
    // SAFETY: per the contract.
    unsafe {
        ffi::set(
            instance,
            Function::SetBinary,
            Access::None,
            valueReferences,
            nValueReferences,
            values,
            nValues,
            |_| 0.0,
        )
    }
}

/// How many variables the output `valueReference` depends on now: as declared in the model
/// description's `<ModelStructure>` ([`dependencies::of`]).
///
/// # Safety
/// `nDependencies` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
    instance: fmi3Instance,
    valueReference: fmi3ValueReference,
    nDependencies: *mut usize,
) -> fmi3Status {
    call(
        instance,
        Function::GetNumberOfVariableDependencies,
        |inst| {
            let deps = dependencies::of(inst, valueReference)?;
            // SAFETY: per the contract.
            *unsafe { out(nDependencies, "nDependencies")? } = deps.len();
            Ok(OK)
        },
    )
}

/// The declared dependencies of an output (scalars: element index 0; kind `dependent`, as the
/// model description's `dependenciesKind`).
///
/// # Safety
/// The four arrays hold `nDependencies` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetVariableDependencies(
    instance: fmi3Instance,
    dependent: fmi3ValueReference,
    elementIndicesOfDependent: *mut usize,
    independents: *mut fmi3ValueReference,
    elementIndicesOfIndependents: *mut usize,
    dependencyKinds: *mut fmi3DependencyKind,
    nDependencies: usize,
) -> fmi3Status {
    call(instance, Function::GetVariableDependencies, |inst| {
        let deps = dependencies::of(inst, dependent)?;
        if nDependencies != deps.len() {
            return error(format!(
                "nDependencies = {nDependencies}, but vr {dependent} has {} \
                 (fmi3GetNumberOfVariableDependencies)",
                deps.len()
            ));
        }
        let n = deps.len();
        // SAFETY: per the contract.
        let (ed, ind, ei, kinds) = unsafe {
            (
                slice_mut(elementIndicesOfDependent, n, "elementIndicesOfDependent")?,
                slice_mut(independents, n, "independents")?,
                slice_mut(
                    elementIndicesOfIndependents,
                    n,
                    "elementIndicesOfIndependents",
                )?,
                slice_mut(dependencyKinds, n, "dependencyKinds")?,
            )
        };
        for (i, d) in deps.iter().enumerate() {
            ed[i] = 0;
            ind[i] = *d;
            ei[i] = 0;
            kinds[i] = fmi3Dependent;
        }
        Ok(OK)
    })
}

/// # Safety
/// `FMUState` points to NULL or to a state of this instance's FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe { ffi::get_fmu_state(instance, Function::GetFMUState, FMUState) }
}

/// # Safety
/// `instance` is an instance. `FMUState` is only compared with the states it handed out.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
) -> fmi3Status {
    ffi::set_fmu_state(instance, Function::SetFMUState, FMUState)
}

/// # Safety
/// `FMUState` points to NULL or to a state of this FMU; it is NULL afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3FreeFMUState(
    instance: fmi3Instance,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe { ffi::free_fmu_state(instance, Function::FreeFMUState, FMUState) }
}

/// # Safety
/// `FMUState` is a state of this FMU, `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe { ffi::serialized_size(instance, Function::SerializedFMUStateSize, FMUState, size) }
}

/// # Safety
/// `serializedState` points to `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SerializeFMUState(
    instance: fmi3Instance,
    FMUState: fmi3FMUState,
    serializedState: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::serialize(
            instance,
            Function::SerializeFMUState,
            FMUState,
            serializedState,
            size,
        )
    }
}

/// # Safety
/// `serializedState` points to `size` readable bytes, `FMUState` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DeserializeFMUState(
    instance: fmi3Instance,
    serializedState: *const fmi3Byte,
    size: usize,
    FMUState: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::deserialize(
            instance,
            Function::DeserializeFMUState,
            serializedState,
            size,
            FMUState,
        )
    }
}

/// Advances from `currentCommunicationPoint` over `communicationStepSize` with the inputs held,
/// and says truthfully what happened: never an event (no event mode), never a request to stop,
/// never an early return; `lastSuccessfulTime` is where the FMU now is (the start of the step
/// when it failed).
///
/// # Safety
/// The four out-pointers are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3DoStep(
    instance: fmi3Instance,
    currentCommunicationPoint: fmi3Float64,
    communicationStepSize: fmi3Float64,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    eventHandlingNeeded: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    earlyReturn: *mut fmi3Boolean,
    lastSuccessfulTime: *mut fmi3Float64,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    call(instance, Function::DoStep, |inst| {
        // SAFETY: per the contract; checked before the step so a bad pointer changes nothing.
        let (event, terminate, early, last) = unsafe {
            (
                out(eventHandlingNeeded, "eventHandlingNeeded")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(earlyReturn, "earlyReturn")?,
                out(lastSuccessfulTime, "lastSuccessfulTime")?,
            )
        };
        *event = false;
        *terminate = false;
        *early = false;
        let result = inst.do_step(currentCommunicationPoint, communicationStepSize);
        *last = inst.time();
        result
    })
}

/// Refused functions: their reason is logged with fmi3Error. `$f` names the state-table row.
macro_rules! refused {
    ($name:ident, $f:ident, $reason:expr $(, $arg:ident: $t:ty)*) => {
        /// Not provided by this FMU: fmi3Error with the reason (or an illegal call sequence in
        /// every state it can be in).
        ///
        /// # Safety
        /// The pointer arguments are not read.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(instance: fmi3Instance $(, $arg: $t)*) -> fmi3Status {
            let _ = ($($arg,)*);
            call(instance, Function::$f, |_| error($reason))
        }
    };
}

const NO_CLOCKS: &str = "this FMU has no clocks";

refused!(fmi3GetClock, GetClock, NO_CLOCKS, vr: *const fmi3ValueReference, n: usize, values: *mut fmi3Clock);
refused!(fmi3SetClock, SetClock, NO_CLOCKS, vr: *const fmi3ValueReference, n: usize, values: *const fmi3Clock);
refused!(fmi3GetDirectionalDerivative, GetDirectionalDerivative,
    "not provided (providesDirectionalDerivatives=\"false\"): an error, never a wrong number",
    unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference,
    nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
    nSensitivity: usize);
refused!(fmi3GetAdjointDerivative, GetAdjointDerivative,
    "not provided (providesAdjointDerivatives=\"false\"): an error, never a wrong number",
    unknowns: *const fmi3ValueReference, nUnknowns: usize, knowns: *const fmi3ValueReference,
    nKnowns: usize, seed: *const fmi3Float64, nSeed: usize, sensitivity: *mut fmi3Float64,
    nSensitivity: usize);
refused!(
    fmi3EnterConfigurationMode,
    EnterConfigurationMode,
    "this FMU has no structural parameters, so no configuration mode"
);
refused!(
    fmi3ExitConfigurationMode,
    ExitConfigurationMode,
    "never in configuration mode"
);
refused!(fmi3GetIntervalDecimal, GetIntervalDecimal, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier);
refused!(fmi3GetIntervalFraction, GetIntervalFraction, NO_CLOCKS,
    vr: *const fmi3ValueReference, n: usize, counters: *mut fmi3UInt64,
    resolutions: *mut fmi3UInt64, qualifiers: *mut fmi3IntervalQualifier);
refused!(fmi3GetShiftDecimal, GetShiftDecimal, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, shifts: *mut fmi3Float64);
refused!(fmi3GetShiftFraction, GetShiftFraction, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64);
refused!(fmi3SetIntervalDecimal, SetIntervalDecimal, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, intervals: *const fmi3Float64);
refused!(fmi3SetIntervalFraction, SetIntervalFraction, NO_CLOCKS,
    vr: *const fmi3ValueReference, n: usize, counters: *const fmi3UInt64,
    resolutions: *const fmi3UInt64);
refused!(fmi3SetShiftDecimal, SetShiftDecimal, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, shifts: *const fmi3Float64);
refused!(fmi3SetShiftFraction, SetShiftFraction, NO_CLOCKS, vr: *const fmi3ValueReference,
    n: usize, counters: *const fmi3UInt64, resolutions: *const fmi3UInt64);
refused!(
    fmi3EvaluateDiscreteStates,
    EvaluateDiscreteStates,
    "not provided (providesEvaluateDiscreteStates=\"false\")"
);
refused!(
    fmi3EnterStepMode,
    EnterStepMode,
    "no event mode: the FMU is in Step Mode after fmi3ExitInitializationMode"
);
refused!(fmi3GetOutputDerivatives, GetOutputDerivatives,
    "not supported (maxOutputDerivativeOrder=\"0\"): an error, never a made-up derivative",
    vr: *const fmi3ValueReference, nValueReferences: usize, orders: *const fmi3Int32,
    values: *mut fmi3Float64, nValues: usize);
refused!(fmi3ActivateModelPartition, ActivateModelPartition,
    "Scheduled Execution is not provided (Co-Simulation and Model Exchange only)",
    clockReference: fmi3ValueReference, activationTime: fmi3Float64);

/// Updates the discrete states at the current time and says when the next time event is.
///
/// # Safety
/// The six out-pointers are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
    instance: fmi3Instance,
    discreteStatesNeedUpdate: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
    nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
    valuesOfContinuousStatesChanged: *mut fmi3Boolean,
    nextEventTimeDefined: *mut fmi3Boolean,
    nextEventTime: *mut fmi3Float64,
) -> fmi3Status {
    call(instance, Function::UpdateDiscreteStates, |inst| {
        // SAFETY: per the contract; checked before the update so a bad pointer changes nothing.
        let (need, terminate, nominals, values, defined, next) = unsafe {
            (
                out(discreteStatesNeedUpdate, "discreteStatesNeedUpdate")?,
                out(terminateSimulation, "terminateSimulation")?,
                out(
                    nominalsOfContinuousStatesChanged,
                    "nominalsOfContinuousStatesChanged",
                )?,
                out(
                    valuesOfContinuousStatesChanged,
                    "valuesOfContinuousStatesChanged",
                )?,
                out(nextEventTimeDefined, "nextEventTimeDefined")?,
                out(nextEventTime, "nextEventTime")?,
            )
        };
        let update = inst.update_discrete_states()?;
        *need = false;
        *terminate = false;
        *nominals = false;
        *values = update.restart;
        *defined = update.next_event_time.is_some();
        *next = update.next_event_time.unwrap_or(0.0);
        Ok(OK)
    })
}

/// Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3EnterContinuousTimeMode(instance: fmi3Instance) -> fmi3Status {
    call(instance, Function::EnterContinuousTimeMode, |i| {
        i.enter_continuous_time_mode()
    })
}

/// Nothing happens at an integrator step (no step events): never asks for Event Mode.
///
/// # Safety
/// `enterEventMode` and `terminateSimulation` are writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
    instance: fmi3Instance,
    noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
    enterEventMode: *mut fmi3Boolean,
    terminateSimulation: *mut fmi3Boolean,
) -> fmi3Status {
    let _ = noSetFMUStatePriorToCurrentPoint;
    call(instance, Function::CompletedIntegratorStep, |_| {
        // SAFETY: per the contract.
        let (event, terminate) = unsafe {
            (
                out(enterEventMode, "enterEventMode")?,
                out(terminateSimulation, "terminateSimulation")?,
            )
        };
        *event = false;
        *terminate = false;
        Ok(OK)
    })
}

/// Safety: `instance` is an instance or NULL.
#[unsafe(no_mangle)]
pub extern "C" fn fmi3SetTime(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status {
    call(instance, Function::SetTime, |i| i.set_time(time))
}

/// # Safety
/// `continuousStates` points to `nContinuousStates` values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3SetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *const fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::set_continuous_states(
            instance,
            Function::SetContinuousStates,
            continuousStates,
            nContinuousStates,
            "nContinuousStates",
        )
    }
}

/// # Safety
/// `derivatives` points to `nContinuousStates` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
    instance: fmi3Instance,
    derivatives: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            instance,
            Function::GetContinuousStateDerivatives,
            derivatives,
            nContinuousStates,
            "derivatives",
            "nContinuousStates",
            |i, dx| i.get_derivatives(dx),
        )
    }
}

/// The models have no event indicators (nothing is discontinuous in the states):
/// `nEventIndicators` must be 0.
///
/// # Safety
/// `eventIndicators` is not read.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetEventIndicators(
    instance: fmi3Instance,
    eventIndicators: *mut fmi3Float64,
    nEventIndicators: usize,
) -> fmi3Status {
    let _ = eventIndicators;
    // SAFETY: per the contract.
    unsafe {
        ffi::event_indicators(
            instance,
            Function::GetEventIndicators,
            nEventIndicators,
            "nEventIndicators",
        )
    }
}

/// # Safety
/// `continuousStates` points to `nContinuousStates` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetContinuousStates(
    instance: fmi3Instance,
    continuousStates: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            instance,
            Function::GetContinuousStates,
            continuousStates,
            nContinuousStates,
            "continuousStates",
            "nContinuousStates",
            |i, x| i.get_continuous_states(x),
        )
    }
}

/// # Safety
/// `nominals` points to `nContinuousStates` writable values.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
    instance: fmi3Instance,
    nominals: *mut fmi3Float64,
    nContinuousStates: usize,
) -> fmi3Status {
    // SAFETY: per the contract.
    unsafe {
        ffi::state_array(
            instance,
            Function::GetNominalsOfContinuousStates,
            nominals,
            nContinuousStates,
            "nominals",
            "nContinuousStates",
            |i, x| i.get_nominals(x),
        )
    }
}

/// None: nothing is discontinuous in the states.
///
/// # Safety
/// `nEventIndicators` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
    instance: fmi3Instance,
    nEventIndicators: *mut usize,
) -> fmi3Status {
    call(instance, Function::GetNumberOfEventIndicators, |_| {
        // SAFETY: per the contract.
        *unsafe { out(nEventIndicators, "nEventIndicators")? } = 0;
        Ok(OK)
    })
}

/// # Safety
/// `nContinuousStates` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
    instance: fmi3Instance,
    nContinuousStates: *mut usize,
) -> fmi3Status {
    call(instance, Function::GetNumberOfContinuousStates, |inst| {
        // SAFETY: per the contract.
        *unsafe { out(nContinuousStates, "nContinuousStates")? } = inst.state_count();
        Ok(OK)
    })
}

/// The master's logMessage callback with its instanceEnvironment.
struct Logger3 {
    callback: unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String),
    env: fmi3InstanceEnvironment,
}

impl Sink for Logger3 {
    fn emit(&self, _instance: &CStr, status: fmi3Status, category: &CStr, message: &CStr) {
        // SAFETY: the strings are NUL-terminated and outlive the call; FMI 3.0 passes the
        // message itself, never as a format.
        unsafe { (self.callback)(self.env, status, category.as_ptr(), message.as_ptr()) }
    }
}

fn sink(log: fmi3LogMessageCallback, env: fmi3InstanceEnvironment) -> Option<Box<dyn Sink>> {
    log.map(|callback| Box::new(Logger3 { callback, env }) as Box<dyn Sink>)
}
