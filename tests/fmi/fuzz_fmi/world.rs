//! The sequence fuzzer's world: up to three instances, four FMU-state slots and a pool of
//! serialized blobs, with the test's own idea of each instance's state, and every call checked
//! against the invariants.

use std::cell::Cell;

use proptest::test_runner::TestCaseError;

use crf::fmi::Interface;
use crf::fmi::model::ModelDescription;
use crf::fmi::variables::VarType;
use crf::fmi2::exports::*;
use crf::fmi2::state::{Function, State};
use crf::fmi2::types::*;
use crf::models::{controller, robot};

use super::generate::{Guid, Me, Mutation, Op};
use super::pool::Pool;
use crate::support;
use crate::support::host::Host;

pub const SLOTS: usize = 3;
pub const STATE_SLOTS: usize = 4;
pub const MODELS: [&ModelDescription; 2] = [&robot::DESCRIPTION, &controller::DESCRIPTION];

// Per thread, so that the fuzzers (each a test, each on its own thread) count apart.
thread_local! {
    pub static CALLS: Cell<u64> = const { Cell::new(0) };
    /// Statuses seen, by value (OK, Warning, Discard, Error, Fatal, Pending).
    pub static STATUSES: [Cell<u64>; 6] = const { [const { Cell::new(0) }; 6] };
    pub static STEPS_OK: Cell<u64> = const { Cell::new(0) };
}

pub fn bump(counter: &'static std::thread::LocalKey<Cell<u64>>) {
    counter.with(|c| c.set(c.get() + 1));
}

/// This thread's calls, statuses (by value) and successful steps.
pub fn stats() -> (u64, Vec<u64>, u64) {
    (
        CALLS.with(Cell::get),
        STATUSES.with(|s| s.iter().map(Cell::get).collect()),
        STEPS_OK.with(Cell::get),
    )
}

/// An instance with the test's own idea of its state (None: not known, e.g. after a failed
/// step, which may or may not have moved it to Error).
pub struct Slot {
    /// The world's id of this instantiation: the owner of the states it makes.
    id: u64,
    host: Host,
    model: usize,
    /// A Model Exchange instance (else Co-Simulation).
    me: bool,
    /// The time the last fmi2SetTime set (None: not known).
    me_time: Option<f64>,
    state: Option<State>,
}

/// The key the FMU-state pool files a state under: the model and the interface, so a blob is
/// "of the same FMU" only for an instance of the same model and interface type.
pub fn pool_key(model: usize, me: bool) -> usize {
    model + MODELS.len() * usize::from(me)
}

pub struct World {
    slots: Vec<Option<Slot>>,
    /// FMU states and blobs, with the instance state each holds (None: not known).
    pool: Pool<Option<State>>,
    /// The id the next instantiation gets.
    next_id: u64,
}

pub fn count(status: fmi2Status) -> Result<(), TestCaseError> {
    bump(&CALLS);
    check!(
        (fmi2OK..=fmi2Pending).contains(&status),
        "status {status} is not an fmi2Status"
    );
    STATUSES.with(|s| s[status as usize].set(s[status as usize].get() + 1));
    check!(
        status != fmi2Fatal,
        "fmi2Fatal: an internal panic was caught"
    );
    check!(status != fmi2Pending, "fmi2Pending from a synchronous FMU");
    Ok(())
}

/// The state an allowed call leads to when it succeeds, in either standard (`function` is the
/// exported name; the lifecycle functions are named alike after the `fmi2`/`fmi3` prefix), for
/// a Model Exchange instance (`me`) or a Co-Simulation one.
pub fn after_ok(function: &str, before: Option<State>, me: bool) -> Option<State> {
    match &function[4..] {
        "EnterInitializationMode" => Some(State::InitializationMode),
        "ExitInitializationMode" if me => Some(State::EventMode),
        "ExitInitializationMode" | "DoStep" => Some(State::StepComplete),
        "EnterEventMode" => Some(State::EventMode),
        "EnterContinuousTimeMode" => Some(State::ContinuousTimeMode),
        "Terminate" => Some(State::Terminated),
        "Reset" => Some(State::Instantiated),
        _ => before,
    }
}

/// The messages of one call, as (status, category, text).
pub type Messages<'a> = Vec<(i32, &'a str, &'a str)>;

/// Checks what one call logged: an OK logs no error, any other status an error message of that
/// status naming the function. Returns whether the FMU called it an illegal call sequence.
pub fn check_messages(function: &str, status: i32, new: &Messages) -> Result<bool, TestCaseError> {
    let errors: Vec<_> = new.iter().filter(|r| r.1 == "logStatusError").collect();
    if status == 0 {
        check!(
            errors.is_empty(),
            "{function} returned OK but logged {errors:?}"
        );
    } else {
        check!(
            errors
                .iter()
                .any(|r| r.0 == status && r.2.starts_with(function)),
            "{function} returned {status} without a message naming it: {new:?}"
        );
    }
    Ok(errors.iter().any(|r| r.2.contains("illegal call sequence")))
}

/// The shadow's verdict on a call: in a state the table forbids it (`allowed` false) it must be
/// refused as an illegal call sequence; where it is allowed the FMU must not call it illegal.
pub fn check_verdict(
    function: &str,
    known: Option<State>,
    allowed: bool,
    status: i32,
    illegal: bool,
    new: &Messages,
) -> Result<(), TestCaseError> {
    match known {
        Some(state) if !allowed => check!(
            status == 3 && illegal,
            "{function} in {state:?} gave {status} ({new:?}), not an illegal-sequence error"
        ),
        Some(state) => check!(
            !illegal,
            "{function} in {state:?} (allowed) was called illegal: {new:?}"
        ),
        None => {}
    }
    Ok(())
}

impl World {
    pub fn new() -> Self {
        Self {
            slots: (0..SLOTS).map(|_| None).collect(),
            pool: Pool::new(),
            next_id: 0,
        }
    }

    pub fn c(&self, slot: usize) -> fmi2Component {
        self.slots[slot]
            .as_ref()
            .map_or(std::ptr::null_mut(), |s| s.host.c)
    }

    /// One instance call: the status is valid; a failure is logged with the instance name and
    /// the function's name; the state machine's verdict and the test's shadow state agree.
    pub fn call(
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
        let messages: Messages = new
            .iter()
            .map(|r| (r.status, r.category.as_str(), r.text.as_str()))
            .collect();
        let illegal = check_messages(f.name(), status, &messages)?;
        let own = f
            .interface()
            .is_none_or(|i| (i == Interface::ModelExchange) == s.me);
        let allowed = s.state.is_none_or(|st| own && f.allowed_in(st));
        check_verdict(f.name(), s.state, allowed, status, illegal, &messages)?;
        s.state = if illegal {
            Some(State::Error)
        } else if status == fmi2OK {
            after_ok(f.name(), s.state, s.me)
        } else if f == Function::DoStep || f == Function::NewDiscreteStates {
            None // a rejected argument keeps the state, a failed step or event enters Error
        } else {
            s.state // a rejected call changes nothing
        };
        Ok(status)
    }

    pub fn free(&mut self, slot: usize) {
        if let Some(mut s) = self.slots[slot].take() {
            self.pool.forget_owner(s.id);
            s.host.free();
            bump(&CALLS);
        }
    }

    pub fn instantiate(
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
                bump(&CALLS);
                return Ok(());
            }
        };
        bump(&CALLS);
        let expected = model.is_some_and(|m| {
            fmu_type == fmi2CoSimulation
                || (fmu_type == fmi2ModelExchange && MODELS[m].model_exchange.is_some())
        });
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
            self.next_id += 1;
            self.slots[slot] = Some(Slot {
                id: self.next_id,
                host,
                model: model.unwrap(),
                me: fmu_type == fmi2ModelExchange,
                me_time: Some(0.0),
                state: Some(State::Instantiated),
            });
        }
        Ok(())
    }

    pub fn model(&self, slot: usize) -> Option<usize> {
        self.slots[slot].as_ref().map(|s| s.model)
    }

    fn owner(&self, slot: usize) -> Option<u64> {
        self.slots[slot].as_ref().map(|s| s.id)
    }

    /// All Real variables of the slot's model: after fmi2OK every one is finite.
    pub fn check_reals(&mut self, slot: usize, why: &str) -> Result<(), TestCaseError> {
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
                    MODELS[m].variable(*vr).map_or("time", |v| v.name)
                );
            }
        }
        Ok(())
    }

    pub fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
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
                let names = super::generate::categories(categories);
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
                let mut ptr = self.pool.ptr(*j);
                let status = self.call(*i, Function::GetFMUstate, |c| unsafe {
                    fmi2GetFMUstate(c, &mut ptr)
                })?;
                if status == fmi2OK {
                    let s = self.slots[*i].as_ref().unwrap();
                    let (model, id, state) = (pool_key(s.model, s.me), s.id, s.state);
                    self.pool.got(*j, ptr, (model, id), state)?;
                }
            }
            Op::SetState(i, j) => {
                let ptr = self.pool.ptr(*j);
                let (owner, state) = self
                    .pool
                    .owner_and_state(*j)
                    .map_or((None, None), |(o, s)| (Some(o), s));
                let status = self.call(*i, Function::SetFMUstate, |c| unsafe {
                    fmi2SetFMUstate(c, ptr)
                })?;
                if status == fmi2OK {
                    check!(
                        owner == self.owner(*i),
                        "fmi2SetFMUstate accepted a state of instance {owner:?}"
                    );
                    let s = self.slots[*i].as_mut().unwrap();
                    s.state = state;
                    s.me_time = None;
                }
            }
            Op::FreeState(i, j) => {
                let mut ptr = self.pool.ptr(*j);
                let ptr_was = ptr;
                let status = self.call(*i, Function::FreeFMUstate, |c| unsafe {
                    fmi2FreeFMUstate(c, &mut ptr)
                })?;
                if status == fmi2OK {
                    check!(ptr.is_null(), "fmi2FreeFMUstate left the pointer set");
                    check!(
                        ptr_was.is_null()
                            || self.pool.owner_and_state(*j).map(|o| o.0) == self.owner(*i),
                        "fmi2FreeFMUstate freed a state of another instance"
                    );
                    self.pool.saved[*j] = None;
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
            Op::BootMe(slot) => {
                let slot = *slot;
                self.instantiate(slot, Some("me"), &Guid::Model(0), fmi2ModelExchange, false)?;
                self.call(slot, Function::SetupExperiment, |c| {
                    fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
                })?;
                self.call(slot, Function::EnterInitializationMode, |c| {
                    fmi2EnterInitializationMode(c)
                })?;
                let s = self.call(slot, Function::ExitInitializationMode, |c| {
                    fmi2ExitInitializationMode(c)
                })?;
                check!(s == fmi2OK, "default parameters rejected (Model Exchange)");
                self.me(slot, &Me::UpdateDiscreteStates { null: false })?;
                self.me(slot, &Me::EnterContinuousTimeMode)?;
            }
            Op::Me(slot, call) => self.me(*slot, call)?,
            Op::ForeignBlob(slot) => self.foreign_blob(*slot)?,
        }
        Ok(())
    }

    /// A blob of the slot's model saved by an instance of the other interface type: refused
    /// with "saved by a <other> instance; this is a <own> instance" (or as an illegal call).
    fn foreign_blob(&mut self, slot: usize) -> Result<(), TestCaseError> {
        let Some((me, model, state, _)) = self.me_view(slot) else {
            return Ok(());
        };
        let desc = MODELS[model];
        if desc.model_exchange.is_none() {
            return Ok(());
        }
        let other = if me {
            fmi2CoSimulation
        } else {
            fmi2ModelExchange
        };
        let guid = desc.guid();
        let helper = Host::instantiate(desc, "foreign", Some(&guid), other, false);
        check!(
            !helper.c.is_null(),
            "helper refused: {:?}",
            helper.records()
        );
        let booted = [
            fmi2SetupExperiment(helper.c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(helper.c),
            fmi2ExitInitializationMode(helper.c),
        ];
        check!(booted == [fmi2OK; 3], "helper: {booted:?}");
        let bytes = helper.serialize();
        check!(bytes.is_ok(), "helper's state: {bytes:?}");
        let bytes = bytes.unwrap();
        let mut ptr: fmi2FMUstate = std::ptr::null_mut();
        let s = self.call(slot, Function::DeSerializeFMUstate, |c| unsafe {
            fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut ptr)
        })?;
        check!(
            s == fmi2Error && ptr.is_null(),
            "a blob of the other interface gave {s}"
        );
        let names = ["Co-Simulation", "Model Exchange"];
        let want = format!(
            "rejected FMU state: saved by a {} instance; this is a {} instance",
            names[usize::from(!me)],
            names[usize::from(me)]
        );
        let r = self.slots[slot].as_ref().unwrap().host.records();
        let text = r.last().map_or("", |r| r.text.as_str());
        let allowed = state.map(|st| Function::DeSerializeFMUstate.allowed_in(st));
        // Where the shadow does not know the state, either refusal will do.
        let legal = text.contains(&want);
        let illegal = text.contains("illegal call sequence");
        check!(
            match allowed {
                Some(true) => legal,
                Some(false) => illegal,
                None => legal || illegal,
            },
            "a blob of the other interface: {text:?}, not {want:?}"
        );
        Ok(())
    }

    /// The slot's interface, model and shadow state (None: an empty slot).
    fn me_view(&self, slot: usize) -> Option<(bool, usize, Option<State>, Option<f64>)> {
        self.slots[slot]
            .as_ref()
            .map(|s| (s.me, s.model, s.state, s.me_time))
    }

    /// One Model Exchange call with its argument checks: a wrong length or a NULL array is
    /// refused, NaN states are refused, what an fmi2OK hands out is finite (nominals as
    /// declared, the next event after the current time).
    pub fn me(&mut self, slot: usize, call: &Me) -> Result<(), TestCaseError> {
        let view = self.me_view(slot);
        // Known to be legal here: a state the table allows (the shadow's state is known).
        let legal = |f: Function| view.is_some_and(|v| v.2.is_some_and(|st| f.allowed_in(st)));
        let n_states = view.map_or(0, |v| MODELS[v.1].states().len());
        match call {
            Me::SetTime(t) => {
                let f = Function::SetTime;
                let s = self.call(slot, f, |c| fmi2SetTime(c, *t))?;
                if legal(f) {
                    check!((s == fmi2OK) == t.is_finite(), "fmi2SetTime({t}) gave {s}");
                }
                if s == fmi2OK {
                    self.slots[slot].as_mut().unwrap().me_time = Some(*t);
                }
            }
            Me::SetContinuousStates { x, null } => {
                let f = Function::SetContinuousStates;
                let p = if *null { std::ptr::null() } else { x.as_ptr() };
                let s = self.call(slot, f, |c| unsafe {
                    fmi2SetContinuousStates(c, p, x.len())
                })?;
                let valid = x.len() == n_states
                    && (!*null || x.is_empty())
                    && x.iter().all(|v| v.is_finite());
                check!(
                    s != fmi2OK || valid,
                    "fmi2SetContinuousStates accepted {x:?} (NULL: {null})"
                );
                if legal(f) && valid && view.is_some_and(|v| v.0) {
                    check!(s == fmi2OK, "fmi2SetContinuousStates refused {x:?}");
                }
            }
            Me::GetDerivatives { n, null } => {
                self.me_array(
                    slot,
                    Function::GetDerivatives,
                    *n,
                    *null,
                    n_states,
                    |c, p, n| unsafe { fmi2GetDerivatives(c, p, n) },
                )?;
            }
            Me::GetContinuousStates { n, null } => {
                self.me_array(
                    slot,
                    Function::GetContinuousStates,
                    *n,
                    *null,
                    n_states,
                    |c, p, n| unsafe { fmi2GetContinuousStates(c, p, n) },
                )?;
            }
            Me::GetNominals { n, null } => {
                let got = self.me_array(
                    slot,
                    Function::GetNominalsOfContinuousStates,
                    *n,
                    *null,
                    n_states,
                    |c, p, n| unsafe { fmi2GetNominalsOfContinuousStates(c, p, n) },
                )?;
                if let (Some(x), Some(v)) = (got, view) {
                    let declared: Vec<f64> =
                        MODELS[v.1].states().iter().map(|s| s.nominal).collect();
                    check!(x == declared, "nominals {x:?}, declared {declared:?}");
                }
            }
            Me::GetEventIndicators { n, null } => {
                self.me_array(
                    slot,
                    Function::GetEventIndicators,
                    *n,
                    *null,
                    0,
                    |c, p, n| unsafe { fmi2GetEventIndicators(c, p, n) },
                )?;
            }
            Me::GetNumberOf { null, .. } => {
                // FMI 2.0 has no count queries (the counts are in the model description): an
                // empty fmi2GetEventIndicators instead.
                self.me_array(
                    slot,
                    Function::GetEventIndicators,
                    0,
                    *null,
                    0,
                    |c, p, n| unsafe { fmi2GetEventIndicators(c, p, n) },
                )?;
            }
            Me::UpdateDiscreteStates { null } => {
                let mut info = fmi2EventInfo {
                    newDiscreteStatesNeeded: 7,
                    terminateSimulation: 7,
                    nominalsOfContinuousStatesChanged: 7,
                    valuesOfContinuousStatesChanged: 7,
                    nextEventTimeDefined: 7,
                    nextEventTime: f64::NAN,
                };
                let p: *mut fmi2EventInfo = if *null {
                    std::ptr::null_mut()
                } else {
                    &mut info
                };
                let f = Function::NewDiscreteStates;
                let s = self.call(slot, f, |c| unsafe { fmi2NewDiscreteStates(c, p) })?;
                check!(s != fmi2OK || !*null, "fmi2NewDiscreteStates accepted NULL");
                if s == fmi2OK {
                    let flags = [
                        info.newDiscreteStatesNeeded,
                        info.terminateSimulation,
                        info.nominalsOfContinuousStatesChanged,
                        info.valuesOfContinuousStatesChanged,
                        info.nextEventTimeDefined,
                    ];
                    check!(
                        flags.iter().all(|b| *b == fmi2True || *b == fmi2False),
                        "fmi2NewDiscreteStates left flags {flags:?}"
                    );
                    if info.nextEventTimeDefined == fmi2True {
                        let t = view.and_then(|v| v.3);
                        check!(
                            info.nextEventTime.is_finite()
                                && t.is_none_or(|t| info.nextEventTime > t),
                            "next event at {} from t = {t:?}",
                            info.nextEventTime
                        );
                    }
                } else if legal(f) && !*null {
                    // A failed event update, like a failed step, enters Error.
                    let st = self.slots[slot].as_ref().and_then(|s| s.state);
                    check!(st.is_none(), "shadow kept a state after a failed event");
                }
            }
            Me::EnterEventMode => {
                let f = Function::EnterEventMode;
                let s = self.call(slot, f, |c| fmi2EnterEventMode(c))?;
                check!(!legal(f) || s == fmi2OK, "fmi2EnterEventMode gave {s}");
            }
            Me::EnterContinuousTimeMode => {
                let f = Function::EnterContinuousTimeMode;
                let s = self.call(slot, f, |c| fmi2EnterContinuousTimeMode(c))?;
                check!(
                    !legal(f) || s == fmi2OK,
                    "fmi2EnterContinuousTimeMode gave {s}"
                );
            }
            Me::CompletedIntegratorStep { null } => {
                let (mut event, mut terminate) = (7, 7);
                let (pe, pt): (*mut fmi2Boolean, *mut fmi2Boolean) = if *null {
                    (std::ptr::null_mut(), &mut terminate)
                } else {
                    (&mut event, &mut terminate)
                };
                let f = Function::CompletedIntegratorStep;
                let s = self.call(slot, f, |c| unsafe {
                    fmi2CompletedIntegratorStep(c, fmi2True, pe, pt)
                })?;
                check!(
                    s != fmi2OK || !*null,
                    "fmi2CompletedIntegratorStep accepted NULL"
                );
                check!(
                    !legal(f) || *null || s == fmi2OK,
                    "fmi2CompletedIntegratorStep gave {s}"
                );
                if s == fmi2OK {
                    check!(
                        [event, terminate]
                            .iter()
                            .all(|b| *b == fmi2True || *b == fmi2False),
                        "fmi2CompletedIntegratorStep left ({event}, {terminate})"
                    );
                }
            }
            Me::Integrate { n, h } => {
                let Some(t0) = view.and_then(|v| v.3) else {
                    return Ok(());
                };
                let mut x = [0.0; 4];
                let f = Function::GetContinuousStates;
                if self.call(slot, f, |c| unsafe {
                    fmi2GetContinuousStates(c, x.as_mut_ptr(), 4)
                })? != fmi2OK
                {
                    return Ok(());
                }
                let mut t = t0;
                for _ in 0..*n {
                    let mut dx = [0.0; 4];
                    let f = Function::GetDerivatives;
                    if self.call(slot, f, |c| unsafe {
                        fmi2GetDerivatives(c, dx.as_mut_ptr(), 4)
                    })? != fmi2OK
                    {
                        break;
                    }
                    for (xi, di) in x.iter_mut().zip(dx) {
                        *xi += h * di;
                    }
                    t += h;
                    self.me(slot, &Me::SetTime(t))?;
                    let f = Function::SetContinuousStates;
                    if self.call(slot, f, |c| unsafe {
                        fmi2SetContinuousStates(c, x.as_ptr(), 4)
                    })? != fmi2OK
                    {
                        break;
                    }
                    self.me(slot, &Me::CompletedIntegratorStep { null: false })?;
                }
            }
        }
        Ok(())
    }

    /// A call that fills an array of `n` values told `expected` (with NULL for `null`): a wrong
    /// length or NULL (with n > 0) is refused; what an fmi2OK writes is finite. Returns the
    /// values an fmi2OK wrote.
    fn me_array(
        &mut self,
        slot: usize,
        f: Function,
        n: usize,
        null: bool,
        expected: usize,
        body: impl FnOnce(fmi2Component, *mut f64, usize) -> fmi2Status,
    ) -> Result<Option<Vec<f64>>, TestCaseError> {
        // Room for any length but the impossible one, so a missing length check cannot write
        // past the buffer unnoticed.
        let mut buf = vec![f64::NAN; n.clamp(4, 16)];
        let p = if null {
            std::ptr::null_mut()
        } else {
            buf.as_mut_ptr()
        };
        let s = self.call(slot, f, |c| body(c, p, n))?;
        let valid = n == expected && (!null || n == 0);
        check!(
            s != fmi2OK || valid,
            "{} accepted n = {n} (expected {expected}), NULL: {null}",
            f.name()
        );
        if s != fmi2OK {
            return Ok(None);
        }
        let got = buf[..n].to_vec();
        check!(
            got.iter().all(|v| v.is_finite()),
            "{} gave {got:?} with fmi2OK",
            f.name()
        );
        Ok(Some(got))
    }

    /// fmi2SetReal; when it fails, the values it named read back unchanged.
    pub fn set_unchanged_on_error(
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

    pub fn get(&mut self, slot: usize, family: u8, vrs: &[u32]) -> Result<(), TestCaseError> {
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

    pub fn do_step(&mut self, slot: usize, cp: f64, h: f64) -> Result<fmi2Status, TestCaseError> {
        let s = self.call(slot, Function::DoStep, |c| fmi2DoStep(c, cp, h, 0))?;
        if s == fmi2OK {
            bump(&STEPS_OK);
            check!(h.is_finite() && h > 0.0, "fmi2DoStep accepted h = {h}");
            self.check_reals(slot, "fmi2DoStep")?;
        }
        Ok(s)
    }

    pub fn serialize(&mut self, slot: usize, j: usize) -> Result<(), TestCaseError> {
        let ptr = self.pool.ptr(j);
        let mut size = usize::MAX;
        let s = self.call(slot, Function::SerializedFMUstateSize, |c| unsafe {
            fmi2SerializedFMUstateSize(c, ptr, &mut size)
        })?;
        if s != fmi2OK {
            return Ok(());
        }
        self.pool.sized(j, self.owner(slot), size)?;
        let mut bytes = vec![0u8; size];
        let s = self.call(slot, Function::SerializeFMUstate, |c| unsafe {
            fmi2SerializeFMUstate(c, ptr, bytes.as_mut_ptr() as *mut fmi2Byte, size)
        })?;
        if s == fmi2OK {
            self.pool.serialized(j, bytes)?;
        }
        Ok(())
    }

    pub fn deserialize(
        &mut self,
        slot: usize,
        blob: usize,
        j: usize,
        damage: Option<&Mutation>,
    ) -> Result<(), TestCaseError> {
        let Some(picked) = self.pool.pick(blob, damage) else {
            return Ok(());
        };
        let bytes = &picked.0.bytes;
        let allowed = self.slots[slot]
            .as_ref()
            .and_then(|s| s.state)
            .is_some_and(|st| Function::DeSerializeFMUstate.allowed_in(st));
        let mut ptr: fmi2FMUstate = std::ptr::null_mut();
        let s = self.call(slot, Function::DeSerializeFMUstate, |c| unsafe {
            fmi2DeSerializeFMUstate(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut ptr)
        })?;
        let Some((me, model, _, _)) = self.me_view(slot) else {
            return Ok(());
        };
        // An intact blob of the same model saved by the other interface: refused, saying why.
        if picked.1
            && picked.0.model % MODELS.len() == model
            && picked.0.model != pool_key(model, me)
        {
            let text = self.slots[slot].as_ref().unwrap().host.records();
            check!(
                s == fmi2Error
                    && text.last().is_some_and(|r| {
                        r.text.contains("rejected FMU state: saved by a")
                            || r.text.contains("illegal call sequence")
                    }),
                "a blob of the other interface gave {s}: {:?}",
                text.last()
            );
        }
        let target = (pool_key(model, me), self.owner(slot).unwrap());
        self.pool
            .deserialized(j, s == fmi2OK, ptr, picked, target, allowed)
    }

    pub fn status(&mut self, slot: usize, family: u8, kind: i32) -> Result<(), TestCaseError> {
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

    /// A free always works, in whatever state the case left an instance.
    pub fn teardown(&mut self) {
        // Each instance frees its own states.
        for i in 0..SLOTS {
            self.free(i);
        }
    }
}
