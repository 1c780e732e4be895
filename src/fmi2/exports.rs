//! The 34 functions of the FMI 2.0 co-simulation API (25 common, 9 co-simulation), written once
//! for every model. Each checks its pointers, the state machine and catches panics, then hands
//! safe slices to [`Instance`].
#![allow(non_snake_case, non_upper_case_globals)]

use std::ffi::{CStr, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::instance::{Fail, Instance, MAGIC, Outcome, error};
use super::logger::{Category, Logger};
use super::state::{Function, State};
use super::types::*;
use super::variables::Access;

/// Marks our FMU-state objects, so a foreign pointer is rejected rather than trusted.
const STATE_MAGIC: u64 = 0x4352_4631_5354_4154; // "CRF1STAT"

struct SavedState {
    magic: u64,
    model: &'static str,
    blob: Vec<u8>,
}

/// # Safety
/// `c` is NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
unsafe fn instance<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    let inst = c as *mut Instance;
    if inst.is_null() || !(inst as usize).is_multiple_of(align_of::<Instance>()) {
        return None;
    }
    // SAFETY: by the contract above the pointer is a live `Instance`; the magic check catches
    // the common mistakes (a pointer of another kind, a freed instance whose memory is intact).
    let inst = unsafe { &mut *inst };
    (inst.magic == MAGIC).then_some(inst)
}

/// Runs one FMI function: state check, panic barrier, logging of failures.
fn call(c: fmi2Component, f: Function, body: impl FnOnce(&mut Instance) -> Outcome) -> fmi2Status {
    // SAFETY: the master passes what fmi2Instantiate returned (FMI 2.0 calling rules).
    let Some(inst) = (unsafe { instance(c) }) else {
        return fmi2Error; // nothing to log through
    };
    if !f.allowed_in(inst.state) {
        inst.logger.error(&format!(
            "{}: illegal call sequence (the instance is in state {:?})",
            f.name(),
            inst.state
        ));
        // FMI 2.0 §4.2.4: a function that returns fmi2Error puts the instance into Error, where
        // only Reset, FreeInstance, the FMU-state functions and (for debugging) the getters remain.
        if inst.state != State::Fatal {
            inst.state = State::Error;
        }
        return fmi2Error;
    }
    if inst.logger.enabled(Category::Calls) {
        // Into the logger's stack buffer: a traced call allocates no more than an untraced one.
        let name = f.name();
        inst.logger
            .log_args(fmi2OK, Category::Calls, format_args!("{name}"));
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(Fail::Error(m))) => {
            inst.logger.error(&format!("{}: {m}", f.name()));
            fmi2Error
        }
        Ok(Err(Fail::Discard(m))) => {
            inst.logger
                .log(fmi2Discard, Category::Error, &format!("{}: {m}", f.name()));
            fmi2Discard
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            inst.state = State::Fatal;
            inst.logger.log(
                fmi2Fatal,
                Category::Error,
                &format!("{}: internal error, instance unusable: {what}", f.name()),
            );
            fmi2Fatal
        }
    }
}

/// # Safety
/// `p` points to `n` readable values or `n` is 0.
unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: non-null, aligned and sized as checked; validity of the memory is the caller's.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// `p` points to `n` writable values or `n` is 0.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
    if n == 0 {
        return Ok(&mut []);
    }
    check_array(p, n, what)?;
    // SAFETY: as in `slice`.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn check_array<T>(p: *const T, n: usize, what: &str) -> Result<(), Fail> {
    if p.is_null() {
        return error(format!("{what} is NULL but its length is {n}"));
    }
    if !(p as usize).is_multiple_of(align_of::<T>()) {
        return error(format!("{what} is not aligned for its type"));
    }
    if n > isize::MAX as usize / size_of::<T>().max(1) {
        return error(format!("{what} has an impossible length {n}"));
    }
    Ok(())
}

/// # Safety
/// `p` points to a writable `T` or is NULL.
unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Fail> {
    check_array(p, 1, what)?;
    // SAFETY: non-null and aligned; validity is the caller's.
    Ok(unsafe { &mut *p })
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
unsafe fn text(s: fmi2String) -> Option<String> {
    // SAFETY: by the contract above.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// # Safety
/// `s` is NULL or a pointer returned by `fmi2GetFMUstate` / `fmi2DeSerializeFMUstate`.
unsafe fn saved<'a>(s: fmi2FMUstate, model: &str) -> Result<&'a mut SavedState, Fail> {
    let p = s as *mut SavedState;
    if p.is_null() || !(p as usize).is_multiple_of(align_of::<SavedState>()) {
        return error("FMUstate is NULL or not an FMU state of this FMU");
    }
    // SAFETY: by the contract above; the magic rejects foreign pointers.
    let st = unsafe { &mut *p };
    if st.magic != STATE_MAGIC {
        return error("FMUstate is not an FMU state of this FMU (or was freed)");
    }
    if st.model != model {
        return error(format!("FMUstate belongs to {}, not {model}", st.model));
    }
    Ok(st)
}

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
    let made = catch_unwind(|| {
        if functions.is_null()
            || !(functions as usize).is_multiple_of(align_of::<fmi2CallbackFunctions>())
        {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null and aligned; the master owns a valid struct.
        let f = unsafe { &*functions };
        if f.logger.is_none() {
            return std::ptr::null_mut();
        }
        // SAFETY: NUL-terminated per FMI; copied, so the master may free it at once.
        let name = (!instanceName.is_null()).then(|| unsafe { CStr::from_ptr(instanceName) });
        let logger = Logger::new(
            f.logger,
            f.componentEnvironment,
            name.map(CStr::to_owned).unwrap_or_default(),
            loggingOn != fmi2False,
        );
        let fail = |m: String| {
            logger.error(&format!("fmi2Instantiate: {m}"));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return fail("instanceName is NULL".into());
        }
        if fmuType != fmi2CoSimulation {
            return fail(format!(
                "fmuType = {fmuType}: only co-simulation (fmi2CoSimulation = 1) is provided"
            ));
        }
        // SAFETY: NUL-terminated per FMI.
        let Some(guid) = (unsafe { text(fmuGUID) }) else {
            return fail("fmuGUID is NULL".into());
        };
        let Some(desc) = crate::fmus::MODELS.iter().find(|m| m.guid() == guid) else {
            let known: Vec<String> = crate::fmus::MODELS
                .iter()
                .map(|m| format!("{} {}", m.model_identifier, m.guid()))
                .collect();
            return fail(format!(
                "fmuGUID {guid} matches no model of this library ({}); the modelDescription.xml \
                 and the binary are from different builds",
                known.join(", ")
            ));
        };
        Box::into_raw(Box::new(Instance::new(desc, logger))) as fmi2Component
    });
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or an instance from `fmi2Instantiate`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: as documented; freed in any state, so a host can always release memory.
    if let Some(inst) = unsafe { instance(c) } {
        inst.magic = 0;
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: allocated by Box::into_raw in fmi2Instantiate.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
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
    call(c, Function::SetDebugLogging, |inst| {
        // SAFETY: per the contract.
        let list = unsafe { slice(categories, nCategories, "categories")? };
        let mut names = Vec::with_capacity(list.len());
        for (i, s) in list.iter().enumerate() {
            // SAFETY: each element NULL or NUL-terminated.
            match unsafe { text(*s) } {
                Some(n) => names.push(n),
                None => return error(format!("categories[{i}] is NULL")),
            }
        }
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.logger
            .set(loggingOn != fmi2False, &refs)
            .map_err(Fail::Error)?;
        Ok(fmi2OK)
    })
}

/// Start time, optional stop time (a step beyond it is an error) and tolerance (unused: the
/// plant integrates with a fixed RK4 step). Safety: `c` is an instance or NULL.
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

/// Shared body of the getters: `store(i, value)` writes element i of the caller's array.
///
/// # Safety
/// `vr` points to `nvr` value references.
unsafe fn get<T>(
    c: fmi2Component,
    f: Function,
    access: Access,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    convert: fn(f64) -> T,
) -> fmi2Status {
    call(c, f, |inst| {
        // SAFETY: per the contract of the exported getter.
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let dst = unsafe { slice_mut(value, nvr, "value")? };
        inst.get(vrs, access, |i, x| dst[i] = convert(x))
    })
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
    unsafe { get(c, Function::GetReal, Access::Real, vr, nvr, value, |x| x) }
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
        get(
            c,
            Function::GetInteger,
            Access::Integer,
            vr,
            nvr,
            value,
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
        get(
            c,
            Function::GetBoolean,
            Access::Boolean,
            vr,
            nvr,
            value,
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
        get(
            c,
            Function::GetString,
            Access::String,
            vr,
            nvr,
            value,
            |_| std::ptr::null(),
        )
    }
}

/// Shared body of the setters.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements.
unsafe fn set<T: Copy>(
    c: fmi2Component,
    f: Function,
    access: Access,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    convert: fn(T) -> f64,
) -> fmi2Status {
    call(c, f, |inst| {
        // SAFETY: per the contract of the exported setter.
        let vrs = unsafe { slice(vr, nvr, "vr")? };
        let src = unsafe { slice(value, nvr, "value")? };
        inst.set(vrs, access, |i| convert(src[i]))
    })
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
    unsafe { set(c, Function::SetReal, Access::Real, vr, nvr, value, |x| x) }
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
        set(
            c,
            Function::SetInteger,
            Access::Integer,
            vr,
            nvr,
            value,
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
        set(
            c,
            Function::SetBoolean,
            Access::Boolean,
            vr,
            nvr,
            value,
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
        set(
            c,
            Function::SetString,
            Access::String,
            vr,
            nvr,
            value,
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
    call(c, Function::GetFMUstate, |inst| {
        // SAFETY: per the contract.
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        let blob = inst.save_state();
        if slot.is_null() {
            let st = Box::new(SavedState {
                magic: STATE_MAGIC,
                model: inst.desc.model_identifier,
                blob,
            });
            *slot = Box::into_raw(st) as fmi2FMUstate;
        } else {
            // SAFETY: a non-NULL *FMUstate is a state to overwrite (FMI 2.0 §2.1.8).
            unsafe { saved(*slot, inst.desc.model_identifier)? }.blob = blob;
        }
        Ok(fmi2OK)
    })
}

/// # Safety
/// `FMUstate` is a state from `fmi2GetFMUstate` or `fmi2DeSerializeFMUstate`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    call(c, Function::SetFMUstate, |inst| {
        // SAFETY: per the contract.
        let st = unsafe { saved(FMUstate, inst.desc.model_identifier)? };
        inst.restore_state(&st.blob)
    })
}

/// # Safety
/// `FMUstate` points to NULL or to a state of this FMU; it is NULL afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    call(c, Function::FreeFMUstate, |inst| {
        // SAFETY: per the contract.
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        if slot.is_null() {
            return Ok(fmi2OK);
        }
        // SAFETY: checked to be one of our states, allocated by Box::into_raw.
        let st = unsafe { saved(*slot, inst.desc.model_identifier)? };
        st.magic = 0;
        drop(unsafe { Box::from_raw(*slot as *mut SavedState) });
        *slot = std::ptr::null_mut();
        Ok(fmi2OK)
    })
}

/// # Safety
/// `FMUstate` is a state of this FMU, `size` writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    call(c, Function::SerializedFMUstateSize, |inst| {
        // SAFETY: per the contract.
        let st = unsafe { saved(FMUstate, inst.desc.model_identifier)? };
        *unsafe { out(size, "size")? } = st.blob.len();
        Ok(fmi2OK)
    })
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
    call(c, Function::SerializeFMUstate, |inst| {
        // SAFETY: per the contract.
        let st = unsafe { saved(FMUstate, inst.desc.model_identifier)? };
        if size != st.blob.len() {
            return error(format!(
                "size = {size}, but this state serialises to {} bytes (fmi2SerializedFMUstateSize)",
                st.blob.len()
            ));
        }
        let dst = unsafe { slice_mut(serializedState as *mut u8, size, "serializedState")? };
        dst.copy_from_slice(&st.blob);
        Ok(fmi2OK)
    })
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
    call(c, Function::DeSerializeFMUstate, |inst| {
        // SAFETY: per the contract.
        let bytes = unsafe { slice(serializedState as *const u8, size, "serializedState")? };
        let slot = unsafe { out(FMUstate, "FMUstate")? };
        inst.parse_state(bytes)?; // reject garbage now, not at fmi2SetFMUstate
        let st = Box::new(SavedState {
            magic: STATE_MAGIC,
            model: inst.desc.model_identifier,
            blob: bytes.to_vec(),
        });
        *slot = Box::into_raw(st) as fmi2FMUstate;
        Ok(fmi2OK)
    })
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
