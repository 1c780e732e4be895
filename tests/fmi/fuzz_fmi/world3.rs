//! The sequence fuzzer's FMI 3.0 world: the same generated calls (`generate::Op`) as the FMI 2.0
//! world, each made through the FMI 3.0 export that corresponds to it, against a shadow of the
//! FMI 3.0 state machine. The shadow knows the state after every call, for FMI 3.0 leaves no
//! doubt: an fmi3Error always enters Terminated (FMI 3.0 §2.3). Checked besides what both
//! worlds check (`world::check_messages`, `world::check_verdict`): the state the FMU is in
//! equals the shadow's; a message arrives only in the log of the instance called; fmi3DoStep
//! reports no event, no termination request, no early return and the time it reached; a state
//! deserialised from a blob serialises back to the same bytes.

use std::ptr::null_mut;

use proptest::test_runner::TestCaseError;

use crf::fmi::Interface;
use crf::fmi::state::State;
use crf::fmi::variables::{Causality, VarType};
use crf::fmi3::exports::*;
use crf::fmi3::state::Function;
use crf::fmi3::types::*;
use crf::models::controller;

use super::generate::{Guid, Me, Mutation, Op};
use super::pool::Pool;
use super::world::{
    CALLS, MODELS, Messages, SLOTS, STEPS_OK, after_ok, bump, check_messages, check_verdict, count,
    pool_key,
};
use crate::support::fmi3::{Host3, Options};

struct Slot {
    /// The world's id of this instantiation: the owner of the states it makes.
    id: u64,
    host: Host3,
    model: usize,
    /// A Model Exchange instance (else Co-Simulation).
    me: bool,
    state: State,
    /// The FMU's time as the test knows it (`lastSuccessfulTime`, the start time, the time
    /// fmi3SetTime set).
    time: f64,
}

/// The shadow's view of an FMU state: the instance state and time it holds.
type Held = (State, f64);

pub struct World3 {
    slots: Vec<Option<Slot>>,
    pool: Pool<Held>,
    /// The id the next instantiation gets.
    next_id: u64,
}

impl World3 {
    pub fn new() -> Self {
        Self {
            slots: (0..SLOTS).map(|_| None).collect(),
            pool: Pool::new(),
            next_id: 0,
        }
    }

    fn c(&self, slot: usize) -> fmi3Instance {
        self.slots[slot].as_ref().map_or(null_mut(), |s| s.host.c)
    }

    fn model(&self, slot: usize) -> Option<usize> {
        self.slots[slot].as_ref().map(|s| s.model)
    }

    fn owner(&self, slot: usize) -> Option<u64> {
        self.slots[slot].as_ref().map(|s| s.id)
    }

    /// One instance call, checked against the shadow.
    fn call(
        &mut self,
        slot: usize,
        f: Function,
        body: impl FnOnce(fmi3Instance) -> fmi3Status,
    ) -> Result<fmi3Status, TestCaseError> {
        self.call_to(slot, f, None, body)
    }

    /// As [`World3::call`]; `restored` is the state a successful call enters when the function
    /// alone does not say (fmi3SetFMUState: the state saved).
    fn call_to(
        &mut self,
        slot: usize,
        f: Function,
        restored: Option<State>,
        body: impl FnOnce(fmi3Instance) -> fmi3Status,
    ) -> Result<fmi3Status, TestCaseError> {
        let logs: Vec<usize> = (0..SLOTS)
            .map(|i| self.slots[i].as_ref().map_or(0, |s| s.host.log_len()))
            .collect();
        let status = body(self.c(slot));
        count(status)?;
        check!(status <= fmi3Fatal, "{status} is not an fmi3Status");
        for (i, n) in logs.iter().enumerate() {
            if i != slot
                && let Some(o) = &self.slots[i]
            {
                check!(
                    o.host.log_len() == *n,
                    "{} on slot {slot} logged to slot {i}",
                    f.name()
                );
            }
        }
        let Some(s) = self.slots[slot].as_mut() else {
            check!(status == fmi3Error, "{} on NULL gave {status}", f.name());
            return Ok(status);
        };
        let records = s.host.records();
        let messages: Messages = records[logs[slot]..]
            .iter()
            .map(|r| (r.status, r.category.as_str(), r.text.as_str()))
            .collect();
        let illegal = check_messages(f.name(), status, &messages)?;
        let own = f
            .interface()
            .is_none_or(|i| (i == Interface::ModelExchange) == s.me);
        let allowed = own && f.allowed_in(s.state);
        check_verdict(f.name(), Some(s.state), allowed, status, illegal, &messages)?;
        s.state = if status == fmi3OK {
            restored
                .or(after_ok(f.name(), Some(s.state), s.me))
                .unwrap()
        } else {
            State::Terminated
        };
        check!(
            s.host.state() == s.state,
            "after {} ({status}): the FMU is in {:?}, the standard says {:?}",
            f.name(),
            s.host.state(),
            s.state
        );
        Ok(status)
    }

    fn free(&mut self, slot: usize) {
        if let Some(mut s) = self.slots[slot].take() {
            self.pool.forget_owner(s.id);
            s.host.free();
            bump(&CALLS);
        }
    }

    /// `kind` picks the interface and flags: 1 co-simulation as this FMU provides it, 0 Model
    /// Exchange, 2 eventModeUsed, 3 earlyReturnAllowed, others required intermediate variables.
    fn instantiate(
        &mut self,
        slot: usize,
        name: Option<&str>,
        guid: &Guid,
        kind: i32,
        logging: bool,
    ) -> Result<(), TestCaseError> {
        self.free(slot);
        let (model, token) = match guid {
            Guid::Model(m) => (Some(*m), Some(MODELS[*m].guid())),
            Guid::Garbage(g) => (MODELS.iter().position(|d| d.guid() == *g), Some(g.clone())),
            Guid::Null => (None, None),
        };
        let desc = MODELS[model.unwrap_or(0)];
        bump(&CALLS);
        if kind == 0 {
            let host = Host3::instantiate_me(desc, name, token.as_deref(), logging);
            let expected =
                model.is_some_and(|m| MODELS[m].model_exchange.is_some()) && name.is_some();
            check!(
                host.c.is_null() != expected,
                "fmi3InstantiateModelExchange(token {guid:?}, name {name:?}) gave {:?}",
                host.c
            );
            if host.c.is_null() {
                let r = host.records();
                check!(
                    r.iter().any(|r| r.status == fmi3Error
                        && r.text.starts_with("fmi3InstantiateModelExchange: ")),
                    "refused instantiation without a message: {r:?}"
                );
            } else {
                self.next_id += 1;
                self.slots[slot] = Some(Slot {
                    id: self.next_id,
                    host,
                    model: model.unwrap(),
                    me: true,
                    state: State::Instantiated,
                    time: 0.0,
                });
            }
            return Ok(());
        }
        let o = Options {
            event_mode_used: kind == 2,
            early_return_allowed: kind == 3,
            required_intermediate: if !(0..=3).contains(&kind) {
                vec![0]
            } else {
                vec![]
            },
            logging_on: logging,
        };
        let host = Host3::instantiate(desc, name, token.as_deref(), &o);
        let expected = model.is_some() && name.is_some() && kind == 1;
        check!(
            host.c.is_null() != expected,
            "fmi3InstantiateCoSimulation(token {guid:?}, kind {kind}, name {name:?}) gave {:?}",
            host.c
        );
        if host.c.is_null() {
            let r = host.records();
            check!(
                r.iter().any(|r| r.status == fmi3Error
                    && r.text.starts_with("fmi3InstantiateCoSimulation: ")),
                "refused instantiation without a message: {r:?}"
            );
        } else {
            self.next_id += 1;
            self.slots[slot] = Some(Slot {
                id: self.next_id,
                host,
                model: model.unwrap(),
                me: false,
                state: State::Instantiated,
                time: 0.0,
            });
        }
        Ok(())
    }

    /// Every Float64 variable: after fmi3OK each is finite.
    fn check_reals(&mut self, slot: usize, why: &str) -> Result<(), TestCaseError> {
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
        let s = self.call(slot, Function::GetFloat64, |c| unsafe {
            fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        })?;
        if s == fmi3OK {
            for (vr, x) in vrs.iter().zip(&out) {
                check!(x.is_finite(), "after {why}: vr {vr} = {x} with fmi3OK");
            }
        }
        Ok(())
    }

    fn enter(
        &mut self,
        slot: usize,
        tol: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<fmi3Status, TestCaseError> {
        let s = self.call(slot, Function::EnterInitializationMode, |c| {
            fmi3EnterInitializationMode(
                c,
                tol.is_some(),
                tol.unwrap_or(0.0),
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        })?;
        if s == fmi3OK {
            self.slots[slot].as_mut().unwrap().time = start;
        }
        Ok(s)
    }

    fn do_step(&mut self, slot: usize, cp: f64, h: f64) -> Result<fmi3Status, TestCaseError> {
        let before = self.slots[slot].as_ref().map(|s| (s.state, s.time));
        let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
        let s = self.call(slot, Function::DoStep, |c| unsafe {
            fmi3DoStep(c, cp, h, false, &mut ev, &mut term, &mut early, &mut last)
        })?;
        let Some((state, t0)) = before else {
            return Ok(s);
        };
        if state == State::StepComplete {
            // The step ran or was refused for its arguments: the report is truthful either way.
            check!(
                !ev && !term && !early,
                "fmi3DoStep reported event {ev}, terminate {term}, early return {early}"
            );
            let want = if s == fmi3OK { cp + h } else { t0 };
            check!(
                last == want,
                "lastSuccessfulTime = {last} after {s}, not {want} (from {t0}, cp {cp}, h {h})"
            );
        }
        if s == fmi3OK {
            bump(&STEPS_OK);
            check!(h.is_finite() && h > 0.0, "fmi3DoStep accepted h = {h}");
            self.slots[slot].as_mut().unwrap().time = last;
            self.check_reals(slot, "fmi3DoStep")?;
        }
        Ok(s)
    }

    /// fmi3SetFloat64; when it fails, the values it named read back unchanged (the getters
    /// still answer in Terminated).
    fn set_reals(&mut self, slot: usize, vrs: &[u32], xs: &[f64]) -> Result<(), TestCaseError> {
        // Outputs are left out: reading one may fail (not finite after a failed step), and that
        // fmi3Error would end the instance behind the shadow's back.
        let real = |w: &Self| {
            w.model(slot).is_some_and(|m| {
                vrs.iter().all(|vr| {
                    MODELS[m]
                        .variable(*vr)
                        .is_some_and(|v| v.ty == VarType::Real && v.causality != Causality::Output)
                })
            })
        };
        let snapshot = |w: &Self| -> Option<Vec<u64>> {
            let s = w.slots[slot].as_ref()?;
            let mut out = vec![0.0; vrs.len()];
            (s.host.get_float64(vrs, &mut out) == fmi3OK)
                .then(|| out.iter().map(|x| x.to_bits()).collect())
        };
        let before = real(self).then(|| snapshot(self)).flatten();
        let status = self.call(slot, Function::SetFloat64, |c| unsafe {
            fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), xs.as_ptr(), xs.len())
        })?;
        if status != fmi3OK
            && let Some(before) = before
        {
            check!(
                snapshot(self) == Some(before),
                "a refused fmi3SetFloat64 changed vrs {vrs:?}"
            );
        }
        Ok(())
    }

    fn get(&mut self, slot: usize, family: u8, vrs: &[u32]) -> Result<(), TestCaseError> {
        let (n, p) = (vrs.len(), vrs.as_ptr());
        match family {
            0 => {
                let mut out = vec![f64::NAN; n];
                let s = self.call(slot, Function::GetFloat64, |c| unsafe {
                    fmi3GetFloat64(c, p, n, out.as_mut_ptr(), n)
                })?;
                check!(
                    s != fmi3OK || out.iter().all(|x| x.is_finite()),
                    "fmi3GetFloat64({vrs:?}) = {out:?} with fmi3OK"
                );
            }
            1 => {
                let mut out = vec![0; n];
                self.call(slot, Function::GetInt32, |c| unsafe {
                    fmi3GetInt32(c, p, n, out.as_mut_ptr(), n)
                })?;
            }
            2 => {
                let mut out = vec![0u8; n];
                let s = self.call(slot, Function::GetBoolean, |c| unsafe {
                    fmi3GetBoolean(c, p, n, out.as_mut_ptr() as *mut bool, n)
                })?;
                check!(
                    s != fmi3OK || out.iter().all(|b| *b <= 1),
                    "fmi3GetBoolean = {out:?}"
                );
            }
            _ => {
                // One more value than references: refused whatever the references.
                let mut out = vec![0i64; n + usize::from(family > 3)];
                let s = self.call(slot, Function::GetInt64, |c| unsafe {
                    fmi3GetInt64(c, p, n, out.as_mut_ptr(), out.len())
                })?;
                check!(
                    s != fmi3OK || out.len() == n,
                    "fmi3GetInt64 accepted nValues = {} for {n} references",
                    out.len()
                );
            }
        }
        Ok(())
    }

    fn serialize(&mut self, slot: usize, j: usize) -> Result<(), TestCaseError> {
        let ptr = self.pool.ptr(j);
        let mut size = usize::MAX;
        let s = self.call(slot, Function::SerializedFMUStateSize, |c| unsafe {
            fmi3SerializedFMUStateSize(c, ptr, &mut size)
        })?;
        if s != fmi3OK {
            return Ok(());
        }
        self.pool.sized(j, self.owner(slot), size)?;
        let mut bytes = vec![0u8; size];
        let s = self.call(slot, Function::SerializeFMUState, |c| unsafe {
            fmi3SerializeFMUState(c, ptr, bytes.as_mut_ptr(), size)
        })?;
        if s == fmi3OK {
            self.pool.serialized(j, bytes)?;
        }
        Ok(())
    }

    fn deserialize(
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
            .is_some_and(|s| Function::DeserializeFMUState.allowed_in(s.state));
        let mut ptr: fmi3FMUState = null_mut();
        let s = self.call(slot, Function::DeserializeFMUState, |c| unsafe {
            fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut ptr)
        })?;
        let Some((me, model)) = self.slots[slot].as_ref().map(|s| (s.me, s.model)) else {
            return Ok(());
        };
        // An intact blob of the same model saved by the other interface: refused, saying why.
        if picked.1
            && picked.0.model % MODELS.len() == model
            && picked.0.model != pool_key(model, me)
        {
            let r = self.slots[slot].as_ref().unwrap().host.records();
            check!(
                s == fmi3Error
                    && r.last().is_some_and(|r| {
                        r.text.contains("rejected FMU state: saved by a")
                            || r.text.contains("illegal call sequence")
                    }),
                "a blob of the other interface gave {s}: {:?}",
                r.last()
            );
        }
        let target = (pool_key(model, me), self.owner(slot).unwrap());
        self.pool
            .deserialized(j, s == fmi3OK, ptr, picked, target, allowed)
    }

    /// Runtime dependencies: the count, the list with the right count, with a wrong one.
    fn dependencies(&mut self, slot: usize, family: u8, kind: i32) -> Result<(), TestCaseError> {
        let vr = kind.unsigned_abs() * 4;
        let mut n = usize::MAX;
        let s = self.call(
            slot,
            Function::GetNumberOfVariableDependencies,
            |c| unsafe { fmi3GetNumberOfVariableDependencies(c, vr, &mut n) },
        )?;
        if s != fmi3OK || family == 0 {
            return Ok(());
        }
        check!(n < 1024, "{n} dependencies");
        let k = n + usize::from(family > 1);
        let (mut ed, mut ind, mut ei, mut kinds) = (vec![0; k], vec![0; k], vec![0; k], vec![0; k]);
        let s = self.call(slot, Function::GetVariableDependencies, |c| unsafe {
            fmi3GetVariableDependencies(
                c,
                vr,
                ed.as_mut_ptr(),
                ind.as_mut_ptr(),
                ei.as_mut_ptr(),
                kinds.as_mut_ptr(),
                k,
            )
        })?;
        check!(
            (s == fmi3OK) == (k == n),
            "{k} of {n} dependencies gave {s}"
        );
        Ok(())
    }

    /// What this FMU declares absent and what is never legal here: never fmi3OK.
    fn unsupported(&mut self, slot: usize, which: u8) -> Result<(), TestCaseError> {
        let vr = [0u32];
        let mut x = [0.0f64; 4];
        let mut b = [false; 5];
        let (f, body): (Function, Box<dyn FnOnce(fmi3Instance) -> fmi3Status>) = match which {
            0 => (
                Function::GetDirectionalDerivative,
                Box::new(|c| unsafe {
                    fmi3GetDirectionalDerivative(c, &vr[0], 1, &vr[0], 1, &1.0, 1, &mut x[0], 1)
                }),
            ),
            1 => (
                Function::GetOutputDerivatives,
                Box::new(|c| unsafe { fmi3GetOutputDerivatives(c, &vr[0], 1, &1, &mut x[0], 1) }),
            ),
            2 => (
                Function::EnterEventMode,
                Box::new(|c| fmi3EnterEventMode(c)),
            ),
            3 => (
                Function::EnterConfigurationMode,
                Box::new(|c| unsafe { fmi3EnterConfigurationMode(c) }),
            ),
            4 => (Function::SetTime, Box::new(|c| fmi3SetTime(c, 0.0))),
            5 => (
                Function::UpdateDiscreteStates,
                Box::new(|c| unsafe {
                    let [b0, b1, b2, b3, b4] = &mut b;
                    fmi3UpdateDiscreteStates(c, b0, b1, b2, b3, b4, &mut x[1])
                }),
            ),
            6 => (
                Function::GetClock,
                Box::new(|c| unsafe { fmi3GetClock(c, &vr[0], 1, &mut b[0]) }),
            ),
            _ => (
                Function::GetIntervalDecimal,
                Box::new(|c| unsafe {
                    let mut q = 0;
                    fmi3GetIntervalDecimal(c, &vr[0], 1, &mut x[2], &mut q)
                }),
            ),
        };
        let me = self.slots[slot].as_ref().is_some_and(|s| s.me);
        let s = self.call(slot, f, body)?;
        // Event Mode, SetTime and the event update are Model Exchange's own.
        let provided = me && matches!(which, 2 | 4 | 5);
        check!(
            s != fmi3OK || provided,
            "{} succeeded but is not provided",
            f.name()
        );
        Ok(())
    }

    pub fn apply(&mut self, op: &Op) -> Result<(), TestCaseError> {
        match op {
            Op::Boot {
                slot,
                model,
                algorithm,
            } => {
                self.instantiate(*slot, Some("boot"), &Guid::Model(*model), 1, false)?;
                if *model == 1 {
                    let vr = controller::DESCRIPTION.by_name("algorithm").unwrap().vr;
                    let a = i64::from(*algorithm);
                    self.call(*slot, Function::SetInt64, |c| unsafe {
                        fmi3SetInt64(c, &vr, 1, &a, 1)
                    })?;
                }
                self.enter(*slot, None, 0.0, None)?;
                let s = self.call(*slot, Function::ExitInitializationMode, |c| {
                    fmi3ExitInitializationMode(c)
                })?;
                check!(s == fmi3OK, "default parameters refused");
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
                let ptrs: Vec<fmi3String> = names.iter().map(|n| n.as_ptr()).collect();
                self.call(*slot, Function::SetDebugLogging, |c| unsafe {
                    fmi3SetDebugLogging(c, *on, ptrs.len(), ptrs.as_ptr())
                })?;
            }
            Op::Setup {
                slot,
                tolerance,
                start,
                stop,
            } => {
                self.enter(*slot, *tolerance, *start, *stop)?;
            }
            Op::Enter(i) => {
                self.enter(*i, None, 0.0, None)?;
            }
            Op::Exit(i) => {
                let s = self.call(*i, Function::ExitInitializationMode, |c| {
                    fmi3ExitInitializationMode(c)
                })?;
                if s == fmi3OK {
                    self.check_reals(*i, "fmi3ExitInitializationMode")?;
                }
            }
            Op::Terminate(i) => {
                self.call(*i, Function::Terminate, |c| fmi3Terminate(c))?;
            }
            Op::Reset(i) => {
                if self.call(*i, Function::Reset, |c| fmi3Reset(c))? == fmi3OK {
                    self.slots[*i].as_mut().unwrap().time = 0.0;
                }
            }
            Op::SetReal(i, pairs) => {
                let (vrs, xs): (Vec<u32>, Vec<f64>) = pairs.iter().copied().unzip();
                self.set_reals(*i, &vrs, &xs)?;
            }
            Op::SetInteger(i, pairs) => {
                let (vrs, xs): (Vec<u32>, Vec<i32>) = pairs.iter().copied().unzip();
                self.call(*i, Function::SetInt32, |c| unsafe {
                    fmi3SetInt32(c, vrs.as_ptr(), vrs.len(), xs.as_ptr(), xs.len())
                })?;
            }
            Op::SetBoolean(i, pairs) => {
                let vrs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
                let xs: Vec<bool> = pairs.iter().map(|p| p.1).collect();
                self.call(*i, Function::SetBoolean, |c| unsafe {
                    fmi3SetBoolean(c, vrs.as_ptr(), vrs.len(), xs.as_ptr(), xs.len())
                })?;
            }
            Op::SetString(i, vrs) => {
                let xs: Vec<fmi3String> = vrs.iter().map(|_| c"x".as_ptr()).collect();
                let s = self.call(*i, Function::SetString, |c| unsafe {
                    fmi3SetString(c, vrs.as_ptr(), vrs.len(), xs.as_ptr(), xs.len())
                })?;
                check!(
                    vrs.is_empty() || s != fmi3OK,
                    "fmi3SetString accepted vrs {vrs:?} of an FMU without String variables"
                );
            }
            Op::Get(i, family, vrs) => self.get(*i, *family, vrs)?,
            Op::Steps { slot, n, h } => {
                let Some(mut t) = self.slots[*slot].as_ref().map(|s| s.time) else {
                    return Ok(());
                };
                for _ in 0..*n {
                    if self.do_step(*slot, t, *h)? != fmi3OK {
                        break;
                    }
                    t = self.slots[*slot].as_ref().unwrap().time;
                }
            }
            Op::DoStep { slot, cp, h } => {
                self.do_step(*slot, *cp, *h)?;
            }
            Op::GetState(i, j) => {
                let mut ptr = self.pool.ptr(*j);
                let status = self.call(*i, Function::GetFMUState, |c| unsafe {
                    fmi3GetFMUState(c, &mut ptr)
                })?;
                if status == fmi3OK {
                    let s = self.slots[*i].as_ref().unwrap();
                    let (model, id, held) = (pool_key(s.model, s.me), s.id, (s.state, s.time));
                    self.pool.got(*j, ptr, (model, id), held)?;
                }
            }
            Op::SetState(i, j) => {
                let ptr = self.pool.ptr(*j);
                let (owner, (state, time)) = self
                    .pool
                    .owner_and_state(*j)
                    .map_or((None, (State::Instantiated, 0.0)), |(o, h)| (Some(o), h));
                let status = self.call_to(*i, Function::SetFMUState, Some(state), |c| unsafe {
                    fmi3SetFMUState(c, ptr)
                })?;
                if status == fmi3OK {
                    check!(
                        owner == self.owner(*i),
                        "fmi3SetFMUState accepted a state of instance {owner:?}"
                    );
                    self.slots[*i].as_mut().unwrap().time = time;
                }
            }
            Op::FreeState(i, j) => {
                let mut ptr = self.pool.ptr(*j);
                let ptr_was = ptr;
                let status = self.call(*i, Function::FreeFMUState, |c| unsafe {
                    fmi3FreeFMUState(c, &mut ptr)
                })?;
                if status == fmi3OK {
                    check!(ptr.is_null(), "fmi3FreeFMUState left the pointer set");
                    check!(
                        ptr_was.is_null()
                            || self.pool.owner_and_state(*j).map(|o| o.0) == self.owner(*i),
                        "fmi3FreeFMUState freed a state of another instance"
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
            Op::Status(i, family, kind) => self.dependencies(*i, *family, *kind)?,
            Op::Unsupported(i, which) => self.unsupported(*i, *which)?,
            Op::Free(i) => self.free(*i),
            Op::BootMe(slot) => {
                let slot = *slot;
                self.instantiate(slot, Some("me"), &Guid::Model(0), 0, false)?;
                self.enter(slot, None, 0.0, None)?;
                let s = self.call(slot, Function::ExitInitializationMode, |c| {
                    fmi3ExitInitializationMode(c)
                })?;
                check!(s == fmi3OK, "default parameters refused (Model Exchange)");
                self.me(slot, &Me::UpdateDiscreteStates { null: false })?;
                self.me(slot, &Me::EnterContinuousTimeMode)?;
            }
            Op::Me(slot, call) => self.me(*slot, call)?,
            Op::ForeignBlob(slot) => self.foreign_blob(*slot)?,
        }
        Ok(())
    }

    /// As the FMI 2.0 world's: a blob of the other interface type is refused with a message.
    fn foreign_blob(&mut self, slot: usize) -> Result<(), TestCaseError> {
        let Some((me, model, state)) = self.slots[slot].as_ref().map(|s| (s.me, s.model, s.state))
        else {
            return Ok(());
        };
        let desc = MODELS[model];
        if desc.model_exchange.is_none() {
            return Ok(());
        }
        let guid = desc.guid();
        let mut helper = if me {
            Host3::instantiate(desc, Some("foreign"), Some(&guid), &Options::default())
        } else {
            Host3::instantiate_me(desc, Some("foreign"), Some(&guid), false)
        };
        check!(
            !helper.c.is_null(),
            "helper refused: {:?}",
            helper.records()
        );
        helper.init();
        let bytes = helper.serialize();
        helper.free();
        check!(bytes.is_ok(), "helper's state: {bytes:?}");
        let bytes = bytes.unwrap();
        let mut ptr: fmi3FMUState = null_mut();
        let s = self.call(slot, Function::DeserializeFMUState, |c| unsafe {
            fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut ptr)
        })?;
        check!(
            s == fmi3Error && ptr.is_null(),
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
        let allowed = Some(Function::DeserializeFMUState.allowed_in(state));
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

    /// One Model Exchange call with its argument checks, as the FMI 2.0 world's.
    fn me(&mut self, slot: usize, call: &Me) -> Result<(), TestCaseError> {
        let view = self.slots[slot]
            .as_ref()
            .map(|s| (s.me, s.model, s.state, s.time));
        let legal = |f: Function| view.is_some_and(|v| f.allowed_in(v.2));
        let is_me = view.is_some_and(|v| v.0);
        let n_states = view.map_or(0, |v| MODELS[v.1].states().len());
        match call {
            Me::SetTime(t) => {
                let f = Function::SetTime;
                let s = self.call(slot, f, |c| fmi3SetTime(c, *t))?;
                if legal(f) {
                    check!((s == fmi3OK) == t.is_finite(), "fmi3SetTime({t}) gave {s}");
                }
                if s == fmi3OK {
                    self.slots[slot].as_mut().unwrap().time = *t;
                }
            }
            Me::SetContinuousStates { x, null } => {
                let f = Function::SetContinuousStates;
                let p = if *null { std::ptr::null() } else { x.as_ptr() };
                let s = self.call(slot, f, |c| unsafe {
                    fmi3SetContinuousStates(c, p, x.len())
                })?;
                let valid = x.len() == n_states
                    && (!*null || x.is_empty())
                    && x.iter().all(|v| v.is_finite());
                check!(
                    s != fmi3OK || valid,
                    "fmi3SetContinuousStates accepted {x:?} (NULL: {null})"
                );
                if legal(f) && valid && is_me {
                    check!(s == fmi3OK, "fmi3SetContinuousStates refused {x:?}");
                }
            }
            Me::GetDerivatives { n, null } => {
                let f = Function::GetContinuousStateDerivatives;
                self.me_array(slot, f, *n, *null, n_states, |c, p, n| unsafe {
                    fmi3GetContinuousStateDerivatives(c, p, n)
                })?;
            }
            Me::GetContinuousStates { n, null } => {
                let f = Function::GetContinuousStates;
                self.me_array(slot, f, *n, *null, n_states, |c, p, n| unsafe {
                    fmi3GetContinuousStates(c, p, n)
                })?;
            }
            Me::GetNominals { n, null } => {
                let f = Function::GetNominalsOfContinuousStates;
                let got = self.me_array(slot, f, *n, *null, n_states, |c, p, n| unsafe {
                    fmi3GetNominalsOfContinuousStates(c, p, n)
                })?;
                if let (Some(x), Some(v)) = (got, view) {
                    let declared: Vec<f64> =
                        MODELS[v.1].states().iter().map(|s| s.nominal).collect();
                    check!(x == declared, "nominals {x:?}, declared {declared:?}");
                }
            }
            Me::GetEventIndicators { n, null } => {
                let f = Function::GetEventIndicators;
                self.me_array(slot, f, *n, *null, 0, |c, p, n| unsafe {
                    fmi3GetEventIndicators(c, p, n)
                })?;
            }
            Me::GetNumberOf { states, null } => {
                let mut n = usize::MAX;
                let p: *mut usize = if *null { null_mut() } else { &mut n };
                let (f, s) = if *states {
                    let f = Function::GetNumberOfContinuousStates;
                    (
                        f,
                        self.call(slot, f, |c| unsafe {
                            fmi3GetNumberOfContinuousStates(c, p)
                        })?,
                    )
                } else {
                    let f = Function::GetNumberOfEventIndicators;
                    (
                        f,
                        self.call(slot, f, |c| unsafe { fmi3GetNumberOfEventIndicators(c, p) })?,
                    )
                };
                check!(s != fmi3OK || !*null, "{} accepted NULL", f.name());
                if s == fmi3OK {
                    let want = if *states { n_states } else { 0 };
                    check!(
                        n == want,
                        "{} = {n}, the model description says {want}",
                        f.name()
                    );
                }
            }
            Me::UpdateDiscreteStates { null } => {
                let mut b = [true; 5];
                let mut next = f64::NAN;
                let f = Function::UpdateDiscreteStates;
                let [b0, b1, b2, b3, b4] = &mut b;
                let p0: *mut bool = if *null { null_mut() } else { b0 };
                let s = self.call(slot, f, |c| unsafe {
                    fmi3UpdateDiscreteStates(c, p0, b1, b2, b3, b4, &mut next)
                })?;
                check!(
                    s != fmi3OK || !*null,
                    "fmi3UpdateDiscreteStates accepted NULL"
                );
                if s == fmi3OK && b[4] {
                    let t = view.map(|v| v.3);
                    check!(
                        next.is_finite() && t.is_none_or(|t| next > t),
                        "next event at {next} from t = {t:?}"
                    );
                }
            }
            Me::EnterEventMode => {
                let f = Function::EnterEventMode;
                let s = self.call(slot, f, |c| fmi3EnterEventMode(c))?;
                check!(
                    !legal(f) || !is_me || s == fmi3OK,
                    "fmi3EnterEventMode gave {s}"
                );
            }
            Me::EnterContinuousTimeMode => {
                let f = Function::EnterContinuousTimeMode;
                let s = self.call(slot, f, |c| fmi3EnterContinuousTimeMode(c))?;
                check!(
                    !legal(f) || s == fmi3OK,
                    "fmi3EnterContinuousTimeMode gave {s}"
                );
            }
            Me::CompletedIntegratorStep { null } => {
                let (mut event, mut terminate) = (true, true);
                let pe: *mut bool = if *null { null_mut() } else { &mut event };
                let f = Function::CompletedIntegratorStep;
                let s = self.call(slot, f, |c| unsafe {
                    fmi3CompletedIntegratorStep(c, true, pe, &mut terminate)
                })?;
                check!(
                    s != fmi3OK || !*null,
                    "fmi3CompletedIntegratorStep accepted NULL"
                );
                check!(
                    !legal(f) || *null || s == fmi3OK,
                    "fmi3CompletedIntegratorStep gave {s}"
                );
            }
            Me::Integrate { n, h } => {
                let Some(t0) = view.map(|v| v.3) else {
                    return Ok(());
                };
                let mut x = [0.0; 4];
                let f = Function::GetContinuousStates;
                if self.call(slot, f, |c| unsafe {
                    fmi3GetContinuousStates(c, x.as_mut_ptr(), 4)
                })? != fmi3OK
                {
                    return Ok(());
                }
                let mut t = t0;
                for _ in 0..*n {
                    let mut dx = [0.0; 4];
                    let f = Function::GetContinuousStateDerivatives;
                    if self.call(slot, f, |c| unsafe {
                        fmi3GetContinuousStateDerivatives(c, dx.as_mut_ptr(), 4)
                    })? != fmi3OK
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
                        fmi3SetContinuousStates(c, x.as_ptr(), 4)
                    })? != fmi3OK
                    {
                        break;
                    }
                    self.me(slot, &Me::CompletedIntegratorStep { null: false })?;
                }
            }
        }
        Ok(())
    }

    /// A call that fills an array of `n` values, `expected` being right (see the FMI 2.0
    /// world's `me_array`).
    fn me_array(
        &mut self,
        slot: usize,
        f: Function,
        n: usize,
        null: bool,
        expected: usize,
        body: impl FnOnce(fmi3Instance, *mut f64, usize) -> fmi3Status,
    ) -> Result<Option<Vec<f64>>, TestCaseError> {
        let mut buf = vec![f64::NAN; n.clamp(4, 16)];
        let p = if null { null_mut() } else { buf.as_mut_ptr() };
        let s = self.call(slot, f, |c| body(c, p, n))?;
        let valid = n == expected && (!null || n == 0);
        check!(
            s != fmi3OK || valid,
            "{} accepted n = {n} (expected {expected}), NULL: {null}",
            f.name()
        );
        if s != fmi3OK {
            return Ok(None);
        }
        let got = buf[..n].to_vec();
        check!(
            got.iter().all(|v| v.is_finite()),
            "{} gave {got:?} with fmi3OK",
            f.name()
        );
        Ok(Some(got))
    }

    /// A free always works, in whatever state the case left an instance.
    pub fn teardown(&mut self) {
        // Each instance frees its own states.
        for i in 0..SLOTS {
            self.free(i);
        }
    }
}
