//! The C boundary, written once for both adapters: pointer checks, the call driver (instance
//! check, state machine, panic barrier, logging of failures) and the bodies of the functions
//! whose C signatures agree between FMI 2.0 and FMI 3.0 (getters, setters, debug logging, FMU
//! states). An adapter's export only names its function and converts its C types.

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::instance::{Fail, Instance, MAGIC, Outcome, error};
use super::logger::{Category, Logger, Sink};
use super::model::ModelDescription;
use super::state::{Api, State};
use super::variables::Access;
use super::{DISCARD, ERROR, FATAL, Interface, OK, Standard, Status};

/// # Safety
/// `c` is NULL or a pointer returned by an instantiate function and not yet freed.
pub unsafe fn instance<'a>(c: *mut c_void) -> Option<&'a mut Instance> {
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
pub(crate) fn call<F: Api>(
    c: *mut c_void,
    f: F,
    body: impl FnOnce(&mut Instance) -> Outcome,
) -> Status {
    // SAFETY: the master passes what the instantiate function returned (calling rules of both
    // standards).
    let Some(inst) = (unsafe { instance(c) }) else {
        return ERROR; // nothing to log through
    };
    let foreign = f.interface().is_some_and(|i| i != inst.interface);
    if foreign || !f.allowed_in(inst.state) {
        let why = if foreign {
            format!(
                "a {} function, and this is a {} instance",
                f.interface().map_or("", |i| i.name()),
                inst.interface.name()
            )
        } else {
            format!("the instance is in state {:?}", inst.state)
        };
        inst.logger
            .error(&format!("{}: illegal call sequence ({why})", f.name()));
        // FMI 2.0 §4.2.4: a function that returns an error puts the instance into Error, where
        // only Reset, FreeInstance, the FMU-state functions and (for debugging) the getters
        // remain; FMI 3.0 calls that state Terminated.
        if inst.state != State::Fatal {
            inst.state = inst.error_state();
        }
        return ERROR;
    }
    if inst.logger.enabled(Category::Calls) {
        // Into the logger's stack buffer: a traced call allocates no more than an untraced one.
        let name = f.name();
        inst.logger
            .log_args(OK, Category::Calls, format_args!("{name}"));
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(Fail::Error(m))) => {
            inst.logger.error(&format!("{}: {m}", f.name()));
            // FMI 3.0 §2.3: any fmi3Error in FMU State Settable enters Terminated, a refused
            // argument included (the importer assumes so). FMI 2.0 lets an argument error keep
            // the state (docs/reliability.md §1); its failed steps set Error themselves.
            if inst.standard == Standard::Fmi3 && inst.state != State::Fatal {
                inst.state = State::Terminated;
            }
            ERROR
        }
        Ok(Err(Fail::Discard(m))) => {
            inst.logger
                .log(DISCARD, Category::Error, &format!("{}: {m}", f.name()));
            DISCARD
        }
        Err(panic) => {
            let what = panic_text(&*panic);
            inst.state = State::Fatal;
            inst.logger.log(
                FATAL,
                Category::Error,
                &format!("{}: internal error, instance unusable: {what}", f.name()),
            );
            FATAL
        }
    }
}

/// The text of a caught panic.
pub fn panic_text(panic: &(dyn std::any::Any + Send)) -> &str {
    crate::panic::message(panic).unwrap_or("unknown panic")
}

/// # Safety
/// `c` is NULL or an instance, not used afterwards.
pub unsafe fn free_instance(c: *mut c_void) {
    // SAFETY: as documented; freed in any state, so a host can always release memory.
    if let Some(inst) = unsafe { instance(c) } {
        inst.magic = 0;
        let _ = catch_unwind(AssertUnwindSafe(|| {
            // SAFETY: allocated by Box::into_raw when instantiated.
            drop(unsafe { Box::from_raw(c as *mut Instance) });
        }));
    }
}

/// What an instantiate function was given, in both standards' terms: the model is found by
/// `token` (FMI 2.0's GUID, FMI 3.0's instantiation token: the same table hash).
pub struct Request {
    /// The function's name, in front of every message.
    pub function: &'static str,
    /// The token's parameter name in the standard ("fmuGUID", "instantiationToken").
    pub token_name: &'static str,
    pub instance_name: *const c_char,
    pub token: *const c_char,
    /// The master's callback as its standard calls it; None when it passed none.
    pub sink: Option<Box<dyn Sink>>,
    pub logging_on: bool,
    pub standard: Standard,
    /// The interface type asked for; a model without Model Exchange refuses it.
    pub interface: Interface,
    /// The models this library holds, one of which the token must name.
    pub models: &'static [&'static ModelDescription],
}

/// The instantiate functions' common body, behind a panic barrier: copies the instance name,
/// builds the logger, runs the standard's own `check` of its arguments, finds the model by its
/// token, and returns the new instance, or NULL after logging why.
///
/// # Safety
/// `instance_name` and `token` are NULL or NUL-terminated.
pub unsafe fn instantiate(r: Request, check: impl FnOnce() -> Result<(), String>) -> *mut c_void {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: NUL-terminated per FMI; copied, so the master may free it at once.
        let name = (!r.instance_name.is_null()).then(|| unsafe { CStr::from_ptr(r.instance_name) });
        let logger = Logger::new(
            r.sink,
            name.map(CStr::to_owned).unwrap_or_default(),
            r.logging_on,
        );
        let fail = |m: String| {
            logger.error(&format!("{}: {m}", r.function));
            std::ptr::null_mut()
        };
        if name.is_none() {
            return fail("instanceName is NULL".into());
        }
        if let Err(m) = check() {
            return fail(m);
        }
        // SAFETY: NUL-terminated per FMI.
        let Some(token) = (unsafe { text(r.token) }) else {
            return fail(format!("{} is NULL", r.token_name));
        };
        let Some(desc) = r.models.iter().find(|m| m.guid() == token) else {
            let known: Vec<String> = r
                .models
                .iter()
                .map(|m| format!("{} {}", m.model_identifier, m.guid()))
                .collect();
            return fail(format!(
                "{} {token} matches no model of this library ({}); the modelDescription.xml \
                 and the binary are from different builds",
                r.token_name,
                known.join(", ")
            ));
        };
        if r.interface == Interface::ModelExchange && desc.model_exchange.is_none() {
            return fail(format!(
                "{} provides Co-Simulation only, not Model Exchange",
                desc.model_identifier
            ));
        }
        let inst = Instance::with_standard(desc, logger, r.standard, r.interface);
        Box::into_raw(Box::new(inst)) as *mut c_void
    }));
    made.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `p` points to `n` readable values or `n` is 0.
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    if n == 0 {
        return Ok(&[]);
    }
    check_array(p, n, what)?;
    // SAFETY: non-null, aligned and sized as checked; validity of the memory is the caller's.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// `p` points to `n` writable values or `n` is 0.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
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
pub unsafe fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Fail> {
    check_array(p, 1, what)?;
    // SAFETY: non-null and aligned; validity is the caller's.
    Ok(unsafe { &mut *p })
}

/// # Safety
/// `s` is NULL or a NUL-terminated string.
pub unsafe fn text(s: *const c_char) -> Option<String> {
    // SAFETY: by the contract above.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Every variable is a scalar, so FMI 3.0's `nValues` must equal `nValueReferences` (FMI 2.0
/// has no `nValues` and passes `nvr` twice).
fn check_scalar_count(nvr: usize, nvalues: usize) -> Result<(), Fail> {
    if nvr == nvalues {
        Ok(())
    } else {
        Err(count_mismatch(nvr, nvalues))
    }
}

#[cold]
#[inline(never)]
fn count_mismatch(nvr: usize, nvalues: usize) -> Fail {
    Fail::Error(format!(
        "nValues = {nvalues}, but the {nvr} value references name {nvr} scalars"
    ))
}

/// The getter/setter arrays under their parameter names in the standard's header.
fn array_names(standard: Standard) -> (&'static str, &'static str) {
    match standard {
        Standard::Fmi2 => ("vr", "value"),
        Standard::Fmi3 => ("valueReferences", "values"),
    }
}

/// Shared body of the getters: element i of the caller's array gets `convert(value)`.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[allow(clippy::too_many_arguments)] // the C getter's four plus what the adapter names
pub unsafe fn get<F: Api, T>(
    c: *mut c_void,
    f: F,
    access: Access,
    vr: *const u32,
    nvr: usize,
    value: *mut T,
    nvalues: usize,
    convert: fn(f64) -> T,
) -> Status {
    call(c, f, |inst| {
        check_scalar_count(nvr, nvalues)?;
        let (vr_name, value_name) = array_names(inst.standard);
        // SAFETY: per the contract of the exported getter.
        let vrs = unsafe { slice(vr, nvr, vr_name)? };
        let dst = unsafe { slice_mut(value, nvr, value_name)? };
        inst.get(vrs, access, |i, x| dst[i] = convert(x))
    })
}

/// Shared body of the setters.
///
/// # Safety
/// `vr` and `value` point to `nvr` elements.
#[allow(clippy::too_many_arguments)] // the C setter's four plus what the adapter names
pub unsafe fn set<F: Api, T: Copy>(
    c: *mut c_void,
    f: F,
    access: Access,
    vr: *const u32,
    nvr: usize,
    value: *const T,
    nvalues: usize,
    convert: fn(T) -> f64,
) -> Status {
    call(c, f, |inst| {
        check_scalar_count(nvr, nvalues)?;
        let (vr_name, value_name) = array_names(inst.standard);
        // SAFETY: per the contract of the exported setter.
        let vrs = unsafe { slice(vr, nvr, vr_name)? };
        let src = unsafe { slice(value, nvr, value_name)? };
        inst.set(vrs, access, |i| convert(src[i]))
    })
}

/// Shared body of SetDebugLogging.
///
/// # Safety
/// `categories` points to `n` strings (or `n` is 0).
pub unsafe fn set_debug_logging<F: Api>(
    c: *mut c_void,
    f: F,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    call(c, f, |inst| {
        // SAFETY: per the contract.
        let list = unsafe { slice(categories, n, "categories")? };
        let mut names = Vec::with_capacity(list.len());
        for (i, s) in list.iter().enumerate() {
            // SAFETY: each element NULL or NUL-terminated.
            match unsafe { text(*s) } {
                Some(n) => names.push(n),
                None => return error(format!("categories[{i}] is NULL")),
            }
        }
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.logger.set(on, &refs).map_err(Fail::Error)?;
        Ok(OK)
    })
}

/// The master's `FMUstate*` argument, checked before it is read: NULL, misaligned, or pointing
/// into one of this instance's states (a state passed where its address belongs) are refused.
///
/// # Safety
/// `slot` is NULL or points to the master's writable `FMUstate` variable.
unsafe fn state_slot<'a>(
    inst: &Instance,
    slot: *mut *mut c_void,
) -> Result<&'a mut *mut c_void, Fail> {
    inst.saved.check_slot(slot as *const c_void)?;
    // SAFETY: per the contract; not one of our own objects, checked above.
    unsafe { out(slot, "FMUstate") }
}

/// # Safety
/// `slot` points to NULL or to a state of this instance.
pub unsafe fn get_fmu_state<F: Api>(c: *mut c_void, f: F, slot: *mut *mut c_void) -> Status {
    call(c, f, |inst| {
        // SAFETY: per the contract.
        let slot = unsafe { state_slot(inst, slot)? };
        let blob = inst.save_state();
        if slot.is_null() {
            *slot = inst.saved.add(blob);
        } else {
            // A non-NULL *FMUstate is a state to overwrite (FMI 2.0 §2.1.8, FMI 3.0 alike).
            inst.saved.replace(*slot, blob)?;
        }
        Ok(OK)
    })
}

/// `state` is compared with the instance's own states, never read through.
pub fn set_fmu_state<F: Api>(c: *mut c_void, f: F, state: *mut c_void) -> Status {
    call(c, f, |inst| {
        let parsed = inst.parse_state(inst.saved.blob(state)?)?;
        inst.restore(parsed)
    })
}

/// # Safety
/// `slot` points to NULL or to a state of this instance; it is NULL afterwards.
pub unsafe fn free_fmu_state<F: Api>(c: *mut c_void, f: F, slot: *mut *mut c_void) -> Status {
    call(c, f, |inst| {
        // SAFETY: per the contract.
        let slot = unsafe { state_slot(inst, slot)? };
        if slot.is_null() {
            return Ok(OK);
        }
        inst.saved.remove(*slot)?;
        *slot = std::ptr::null_mut();
        Ok(OK)
    })
}

/// # Safety
/// `size` is writable; `state` is only compared with the instance's own states.
pub unsafe fn serialized_size<F: Api>(
    c: *mut c_void,
    f: F,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    call(c, f, |inst| {
        let n = inst.saved.blob(state)?.len();
        // SAFETY: per the contract.
        *unsafe { out(size, "size")? } = n;
        Ok(OK)
    })
}

/// # Safety
/// `bytes` points to `size` writable bytes; `state` is only compared with the instance's own
/// states.
pub unsafe fn serialize<F: Api>(
    c: *mut c_void,
    f: F,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    call(c, f, |inst| {
        let blob = inst.saved.blob(state)?;
        if size != blob.len() {
            return error(format!(
                "size = {size}, but this state serialises to {} bytes (the size function)",
                blob.len()
            ));
        }
        // SAFETY: per the contract.
        let dst = unsafe { slice_mut(bytes, size, "serializedState")? };
        dst.copy_from_slice(blob);
        Ok(OK)
    })
}

/// # Safety
/// `bytes` points to `size` readable bytes, `slot` is writable.
pub unsafe fn deserialize<F: Api>(
    c: *mut c_void,
    f: F,
    bytes: *const u8,
    size: usize,
    slot: *mut *mut c_void,
) -> Status {
    call(c, f, |inst| {
        // SAFETY: per the contract.
        let bytes = unsafe { slice(bytes, size, "serializedState")? };
        let slot = unsafe { state_slot(inst, slot)? };
        inst.parse_state(bytes)?; // reject garbage now, not when it is set
        *slot = inst.saved.add(bytes.to_vec());
        Ok(OK)
    })
}

/// Shared body of the functions that fill an array of the continuous states' length
/// (`GetContinuousStates`, `GetDerivatives`, `GetNominalsOfContinuousStates`).
///
/// # Safety
/// `x` points to `n` writable values (or `n` is 0).
pub unsafe fn state_array<F: Api>(
    c: *mut c_void,
    f: F,
    x: *mut f64,
    n: usize,
    name: &'static str,
    count_name: &'static str,
    body: fn(&mut Instance, &mut [f64]) -> Outcome,
) -> Status {
    call(c, f, |inst| {
        inst.check_count(count_name, n, inst.state_count())?;
        // SAFETY: per the contract.
        let x = unsafe { slice_mut(x, n, name)? };
        body(inst, x)
    })
}

/// Shared body of SetContinuousStates.
///
/// # Safety
/// `x` points to `n` readable values (or `n` is 0).
pub unsafe fn set_continuous_states<F: Api>(
    c: *mut c_void,
    f: F,
    x: *const f64,
    n: usize,
    count_name: &'static str,
) -> Status {
    call(c, f, |inst| {
        inst.check_count(count_name, n, inst.state_count())?;
        // SAFETY: per the contract.
        let x = unsafe { slice(x, n, "x")? };
        inst.set_continuous_states(x)
    })
}

/// Shared body of GetEventIndicators: the models have none, so only an empty array is right.
///
/// # Safety
/// `z` is not read (its length must be 0).
pub unsafe fn event_indicators<F: Api>(
    c: *mut c_void,
    f: F,
    n: usize,
    count_name: &'static str,
) -> Status {
    call(c, f, |inst| {
        inst.check_count(count_name, n, 0)?;
        Ok(OK)
    })
}
