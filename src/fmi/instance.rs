//! One FMU instance: the value store, the state machine, stepping (Co-Simulation), continuous
//! states and events (Model Exchange) and FMU states. Safe Rust; `exports` turns the C
//! arguments into slices and statuses.

use super::logger::{Category, Logger};
use super::model::{ModelDescription, Slave};
use super::saved::SavedStates;
use super::state::State;
use super::variables::{Access, Causality, SetPhase, VarType, Variable};
use super::{Interface, OK, Standard, Status};
use crate::snapshot::{Reader, SnapshotError, Writer};

/// How a call failed; the message is logged with the function's name in front.
#[derive(Debug, Clone, PartialEq)]
pub enum Fail {
    Error(String),
    Discard(String),
}

pub type Outcome = Result<Status, Fail>;

pub fn error<T>(message: impl Into<String>) -> Result<T, Fail> {
    Err(Fail::Error(message.into()))
}

pub struct Instance {
    /// Guards against a pointer that is not (or no longer) an instance of ours.
    pub magic: u64,
    pub desc: &'static ModelDescription,
    /// The standard the instance was created through.
    pub standard: Standard,
    /// Co-Simulation or Model Exchange, fixed at instantiation.
    pub interface: Interface,
    pub logger: Logger,
    pub state: State,
    values: Vec<f64>,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    slave: Option<Box<dyn Slave>>,
    /// Outputs must be recomputed before they are read (inputs, time or state changed).
    outputs_stale: bool,
    /// The FMU states this instance has handed out and not freed; freed with it.
    pub saved: SavedStates,
}

/// Test builds with `fault-injection` can make the model panic here; nothing in the default build.
macro_rules! fault_site {
    ($site:ident) => {
        #[cfg(feature = "fault-injection")]
        $crate::fmi::fault::trip($crate::fmi::fault::Site::$site);
    };
}

pub const MAGIC: u64 = 0x4352_4631_494E_5354; // "CRF1INST"

/// The bit of a saved instance state word that marks a Model Exchange instance.
const ME_BIT: u64 = 0x100;

/// Communication points are compared with a tolerance far above the rounding of one t + h (the
/// FMU re-synchronises on every step, so rounding never accumulates), while a skipped or shifted
/// step is caught.
pub fn time_tolerance(t: f64, h: f64) -> f64 {
    (1024.0 * f64::EPSILON * t.abs().max(h.abs())).min(0.5 * h.abs())
}

impl Instance {
    /// An FMI 2.0 Co-Simulation instance.
    pub fn new(desc: &'static ModelDescription, logger: Logger) -> Self {
        Self::with_standard(desc, logger, Standard::Fmi2, Interface::CoSimulation)
    }

    pub fn with_standard(
        desc: &'static ModelDescription,
        logger: Logger,
        standard: Standard,
        interface: Interface,
    ) -> Self {
        Self {
            magic: MAGIC,
            desc,
            standard,
            interface,
            logger,
            state: State::Instantiated,
            values: desc.start_values(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            slave: None,
            outputs_stale: true,
            saved: SavedStates::default(),
        }
    }

    /// The state an error leaves the instance in: FMI 2.0's Error (§4.2.4), FMI 3.0's
    /// Terminated (FMI 3.0 §2.3: "If any function called in super state FMU State Settable
    /// returns fmi3Error, the FMU enters state Terminated").
    pub fn error_state(&self) -> State {
        match self.standard {
            Standard::Fmi2 => State::Error,
            Standard::Fmi3 => State::Terminated,
        }
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    fn phase(&self) -> SetPhase {
        match self.state {
            State::Instantiated | State::InitializationMode => SetPhase::BeforeInit,
            _ => SetPhase::Running,
        }
    }

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Outcome {
        if let Some(tol) = tolerance
            && !(tol.is_finite() && tol > 0.0)
        {
            return error(format!("tolerance = {tol} must be finite and > 0"));
        }
        if !start.is_finite() {
            return error(format!("startTime = {start} is not finite"));
        }
        if let Some(stop) = stop
            && !(stop.is_finite() && stop >= start)
        {
            return error(format!(
                "stopTime = {stop} must be finite and >= startTime = {start}"
            ));
        }
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        Ok(OK)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.time = self.start_time;
        self.state = State::InitializationMode;
        self.outputs_stale = true;
        Ok(OK)
    }

    fn build(&self) -> Result<Box<dyn Slave>, Fail> {
        fault_site!(Build);
        (self.desc.build)(&self.values, self.start_time).map_err(|e| {
            Fail::Error(match e.vr.and_then(|vr| self.desc.variable(vr)) {
                Some(v) => format!("vr {} ({}): {}", v.vr, v.name, e.message),
                None => e.message,
            })
        })
    }

    /// Builds the model from the parameters; a bad parameter leaves the instance in
    /// initialisation mode so the master can correct it. Co-Simulation continues in Step Mode,
    /// Model Exchange in Event Mode (FMI 2.0 §3.2.3, FMI 3.0 §3.2), where the master's first
    /// event update takes the model's initial discrete states.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        self.slave = Some(self.build()?);
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        self.outputs_stale = true;
        Ok(OK)
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        Ok(OK)
    }

    pub fn reset(&mut self) -> Outcome {
        self.values = self.desc.start_values();
        self.slave = None;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.outputs_stale = true;
        self.state = State::Instantiated;
        Ok(OK)
    }

    /// The variable behind `vr` if it is served by this getter/setter family. Inlined into the
    /// get/set loops; the messages are built out of line, only on failure.
    #[inline]
    fn variable(&self, vr: u32, access: Access) -> Result<&'static Variable, Fail> {
        match self.desc.variable(vr) {
            Some(v) if v.ty.access_in(self.standard) == access => Ok(v),
            found => Err(self.bad_variable(vr, access, found)),
        }
    }

    /// Whether `vr` is the independent variable `time`, which this standard declares but the
    /// table does not hold (FMI 3.0's; FMI 2.0's is implicit and has no value reference).
    #[inline]
    fn is_time(&self, vr: u32) -> bool {
        self.standard == Standard::Fmi3 && vr == self.desc.time_vr()
    }

    /// The stored value of `vr`, or the current time for `time`.
    #[inline]
    fn value(&self, vr: u32) -> f64 {
        if self.is_time(vr) {
            self.time
        } else {
            self.values[vr as usize]
        }
    }

    #[cold]
    #[inline(never)]
    fn bad_variable(&self, vr: u32, access: Access, found: Option<&Variable>) -> Fail {
        Fail::Error(match found {
            None if self.is_time(vr) => {
                format!("vr {vr} (time) is of type Float64, not {}", access.name())
            }
            None => format!(
                "vr {vr} is not a variable of {} (its value references are {})",
                self.desc.model_name,
                self.desc.vr_range(self.standard)
            ),
            Some(v) => format!(
                "vr {vr} ({}) is of type {}, not {}",
                v.name,
                v.ty.type_name(self.standard),
                access.name()
            ),
        })
    }

    /// Brings at least the outputs among `vrs` up to date.
    fn refresh_outputs(&mut self, vrs: &[u32]) -> Result<(), Fail> {
        if !self.outputs_stale {
            return Ok(());
        }
        fault_site!(Outputs);
        let event_mode = self.state == State::EventMode;
        match &mut self.slave {
            Some(slave) if self.interface == Interface::ModelExchange => {
                slave.model_exchange_outputs(self.time, &mut self.values, event_mode);
                self.outputs_stale = false;
            }
            Some(slave) => {
                self.outputs_stale =
                    !slave.update_requested_outputs(self.time, &mut self.values, vrs);
            }
            // Initialisation mode: the initial outputs of the parameters set so far.
            None => {
                let mut provisional = self.build()?;
                provisional.update_outputs(self.time, &mut self.values);
                self.outputs_stale = false;
            }
        }
        Ok(())
    }

    /// Reads values through one getter family; outputs are brought up to date first. Generic
    /// over `out`, so each exported getter gets its own inlined copy of the loop.
    #[inline]
    pub fn get(&mut self, vrs: &[u32], access: Access, mut out: impl FnMut(usize, f64)) -> Outcome {
        let mut any_output = false;
        for vr in vrs {
            if self.is_time(*vr) && access == Access::Real {
                continue;
            }
            any_output |= self.variable(*vr, access)?.is_computed();
        }
        if any_output {
            self.refresh_outputs(vrs)?;
        }
        // After a failed step the model's state may be non-finite: say so rather than hand out
        // a NaN with OK (set and restore only ever store finite values; time is always finite).
        if let Some(vr) = vrs.iter().find(|vr| !self.value(**vr).is_finite()) {
            let name = self.desc.variable(*vr).map_or("time", |v| v.name);
            return error(format!(
                "vr {vr} ({name}) = {} is not finite (the model failed in the last step)",
                self.value(*vr)
            ));
        }
        for (i, vr) in vrs.iter().enumerate() {
            out(i, self.value(*vr));
        }
        Ok(OK)
    }

    /// Writes values through one setter family. Every value is checked before any is applied,
    /// so a rejected call changes nothing. Generic over `value`, as `get`.
    #[inline]
    pub fn set(&mut self, vrs: &[u32], access: Access, value: impl Fn(usize) -> f64) -> Outcome {
        let phase = self.phase();
        for (i, vr) in vrs.iter().enumerate() {
            if self.is_time(*vr) && access == Access::Real {
                return error(format!(
                    "vr {vr} (time) is the independent variable and cannot be set: it starts at \
                     the startTime of fmi3EnterInitializationMode and advances with fmi3DoStep"
                ));
            }
            let v = self.variable(*vr, access)?;
            check_settable(v, phase, value(i))?;
        }
        for (i, vr) in vrs.iter().enumerate() {
            self.values[*vr as usize] = value(i);
        }
        if !vrs.is_empty() {
            self.outputs_stale = true;
        }
        Ok(OK)
    }

    pub fn do_step(&mut self, cp: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return error(format!(
                "communicationStepSize = {h} must be finite and > 0"
            ));
        }
        let tol = time_tolerance(self.time, h);
        if !cp.is_finite() || (cp - self.time).abs() > tol {
            return error(format!(
                "currentCommunicationPoint = {cp:.17} but the FMU is at t = {:.17} (tolerance {tol:.3e})",
                self.time
            ));
        }
        if !(cp + h).is_finite() {
            return error(format!(
                "a step from {cp} over {h} ends at t = {}: time would overflow",
                cp + h
            ));
        }
        if let Some(stop) = self.stop_time
            && cp + h > stop + time_tolerance(stop, h)
        {
            return error(format!(
                "a step from {cp} over {h} ends after stopTime = {stop}"
            ));
        }
        // The master's clock is authoritative: stepping from cp (not from our own t + h) keeps
        // the FMU from drifting against a master that computes t_k = k·h instead of adding h.
        let t = cp;
        // Outputs read at this point already did the step's first half (compared bit for bit:
        // a master clock off by a rounding from ours recomputes, exactly as before).
        let outputs_current = !self.outputs_stale && t.to_bits() == self.time.to_bits();
        let slave = self.slave.as_mut().expect("StepComplete has a slave");
        slave.check_step(h).map_err(Fail::Error)?;
        fault_site!(Step);
        if let Err(e) = slave.do_step(t, h, &self.values, outputs_current) {
            // The model did move: its outputs must be recomputed before anyone reads them.
            self.state = self.error_state();
            self.outputs_stale = true;
            return error(format!("step from t = {t} over {h} failed: {e}"));
        }
        let logger = &self.logger;
        slave.take_event(&mut |event| logger.log_args(OK, Category::Events, event));
        self.time = t + h;
        self.outputs_stale = true;
        Ok(OK)
    }

    // -----------------------------------------------------------------------------------------
    // Model Exchange
    // -----------------------------------------------------------------------------------------

    /// The number of continuous states.
    pub fn state_count(&self) -> usize {
        self.desc.states().len()
    }

    /// Refuses an array whose length is not the number of continuous states (or, for event
    /// indicators, zero: the models have none).
    pub fn check_count(&self, what: &str, n: usize, expected: usize) -> Result<(), Fail> {
        if n == expected {
            return Ok(());
        }
        error(format!(
            "{what} = {n}, but {} has {expected}",
            self.desc.model_name
        ))
    }

    /// `fmi2SetTime`, `fmi3SetTime`.
    pub fn set_time(&mut self, t: f64) -> Outcome {
        if !t.is_finite() {
            return error(format!("time = {t} is not finite"));
        }
        self.time = t;
        self.outputs_stale = true;
        Ok(OK)
    }

    /// `fmi2SetContinuousStates`, `fmi3SetContinuousStates`: every value is checked before the
    /// model sees any.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return error(format!(
                "x[{i}] ({}) = {} is not finite",
                self.state_name(i),
                x[i]
            ));
        }
        let slave = self
            .slave
            .as_mut()
            .expect("Continuous-Time Mode has a model");
        slave.set_continuous_states(x);
        self.outputs_stale = true;
        Ok(OK)
    }

    fn state_name(&self, i: usize) -> &'static str {
        let state = self.desc.states().get(i);
        state
            .and_then(|s| self.desc.variable(s.state))
            .map_or("?", |v| v.name)
    }

    /// Runs `f` on the model: the running one, or before initialisation ends one built from the
    /// parameters set so far (the initial states and derivatives of Initialization Mode; that
    /// build allocates, the running model never does).
    fn with_model<R>(
        &mut self,
        f: impl FnOnce(&mut dyn Slave, &mut [f64], f64) -> R,
    ) -> Result<R, Fail> {
        let t = self.time;
        if self.slave.is_none() {
            let mut provisional = self.build()?;
            provisional.update_outputs(t, &mut self.values);
            return Ok(f(provisional.as_mut(), &mut self.values, t));
        }
        let slave = self.slave.as_mut().expect("checked above");
        Ok(f(slave.as_mut(), &mut self.values, t))
    }

    /// `fmi2GetContinuousStates`, `fmi3GetContinuousStates`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Outcome {
        self.with_model(|m, _, _| m.continuous_states(x))?;
        Ok(OK)
    }

    /// `fmi2GetNominalsOfContinuousStates`, `fmi3GetNominalsOfContinuousStates`: declared, so
    /// known from instantiation on.
    pub fn get_nominals(&self, x: &mut [f64]) -> Outcome {
        for (out, s) in x.iter_mut().zip(self.desc.states()) {
            *out = s.nominal;
        }
        Ok(OK)
    }

    /// `fmi2GetDerivatives`, `fmi3GetContinuousStateDerivatives`. A non-finite derivative is
    /// refused, not handed to the solver.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        fault_site!(Outputs);
        let t = self.time;
        self.with_model(|m, values, t| m.derivatives(t, values, dx))?;
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return error(format!(
                "der({}) = {} at t = {t}: the model cannot go on from these states",
                self.state_name(i),
                dx[i]
            ));
        }
        Ok(OK)
    }

    /// `fmi2EnterEventMode`, `fmi3EnterEventMode` (Model Exchange).
    pub fn enter_event_mode(&mut self) -> Outcome {
        self.state = State::EventMode;
        self.outputs_stale = true;
        Ok(OK)
    }

    /// `fmi2EnterContinuousTimeMode`, `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.state = State::ContinuousTimeMode;
        self.outputs_stale = true;
        Ok(OK)
    }

    /// `fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`: the model's discrete states at
    /// this instant, when the next time event is, and whether the integrator must restart.
    /// The nominals never change; one update settles the event.
    pub fn update_discrete_states(&mut self) -> Result<EventUpdate, Fail> {
        let t = self.time;
        let slave = self.slave.as_mut().expect("Event Mode has a model");
        fault_site!(Step);
        let result = match slave.event_update(t, &self.values) {
            Ok(result) => result,
            Err(e) => {
                self.state = self.error_state();
                self.outputs_stale = true;
                return error(format!("the event at t = {t} failed: {e}"));
            }
        };
        let logger = &self.logger;
        slave.take_event(&mut |event| logger.log_args(OK, Category::Events, event));
        self.outputs_stale = true;
        Ok(EventUpdate {
            next_event_time: result.next_event_time,
            restart: result.restart,
        })
    }

    /// The complete instance state as a sealed blob (see `crate::snapshot`).
    pub fn save_state(&self) -> Vec<u8> {
        let mut w = Writer::new(self.kind());
        w.u64(guid_hash(self.desc));
        w.u64(self.state as u64 | self.interface_bit());
        w.f64(self.time);
        w.f64(self.start_time);
        w.bool(self.stop_time.is_some());
        w.f64(self.stop_time.unwrap_or(0.0));
        w.u64(self.values.len() as u64);
        w.f64s(&self.values);
        w.bool(self.slave.is_some());
        if let Some(slave) = &self.slave {
            fault_site!(Save);
            slave.save(&mut w);
            if self.interface == Interface::ModelExchange {
                slave.save_event_state(&mut w);
            }
        }
        w.finish()
    }

    /// Marks the saved instance state of a Model Exchange instance, so that each interface
    /// refuses the other's FMU states (Co-Simulation states keep the layout they always had).
    fn interface_bit(&self) -> u64 {
        match self.interface {
            Interface::CoSimulation => 0,
            Interface::ModelExchange => ME_BIT,
        }
    }

    /// The snapshot kind of this model under this instance's standard.
    fn kind(&self) -> u16 {
        self.standard.state_kind(self.desc.state_kind)
    }

    fn other_standard_kind(&self) -> u16 {
        let other = match self.standard {
            Standard::Fmi2 => Standard::Fmi3,
            Standard::Fmi3 => Standard::Fmi2,
        };
        other.state_kind(self.desc.state_kind)
    }

    /// Checks a blob from `save_state` completely (frame, GUID, every value, the model's own
    /// state) without touching the instance.
    pub fn parse_state(&self, blob: &[u8]) -> Result<ParsedState, Fail> {
        let bad = |e: SnapshotError| Fail::Error(format!("rejected FMU state: {e}"));
        let mut r = match Reader::open(blob, self.kind()) {
            Err(SnapshotError::Kind { found, .. }) if found == self.other_standard_kind() => {
                return error(format!(
                    "rejected FMU state: saved by an instance of another FMI standard; this is \
                     an {} instance",
                    self.standard.name()
                ));
            }
            r => r.map_err(bad)?,
        };
        if r.u64().map_err(bad)? != guid_hash(self.desc) {
            return error("rejected FMU state: saved by an FMU with a different GUID");
        }
        let word = r.u64().map_err(bad)?;
        if word & ME_BIT != self.interface_bit() {
            let saved_by = match self.interface {
                Interface::CoSimulation => Interface::ModelExchange,
                Interface::ModelExchange => Interface::CoSimulation,
            };
            return error(format!(
                "rejected FMU state: saved by a {} instance; this is a {} instance",
                saved_by.name(),
                self.interface.name()
            ));
        }
        let state = u8::try_from(word & !ME_BIT)
            .ok()
            .and_then(State::from_u8)
            // Only the states this FMU can be in when it saves one, in its interface.
            .filter(|s| {
                let me_only = matches!(s, State::EventMode | State::ContinuousTimeMode);
                let cs_only = matches!(s, State::StepComplete);
                !matches!(
                    s,
                    State::StepInProgress | State::StepFailed | State::StepCanceled | State::Fatal
                ) && match self.interface {
                    Interface::CoSimulation => !me_only,
                    Interface::ModelExchange => !cs_only,
                }
            })
            .ok_or_else(|| bad(SnapshotError::Invalid("instance state")))?;
        let time = r.f64().map_err(bad)?;
        let start_time = r.f64().map_err(bad)?;
        let has_stop = r.bool().map_err(bad)?;
        let stop = r.f64().map_err(bad)?;
        if r.u64().map_err(bad)? != self.values.len() as u64 {
            return error("rejected FMU state: different number of variables");
        }
        let mut values = vec![0.0; self.values.len()];
        r.f64s(&mut values).map_err(bad)?;
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return error(format!("rejected FMU state: value of vr {i} is not finite"));
        }
        if ![time, start_time, stop].iter().all(|x| x.is_finite()) {
            return error("rejected FMU state: non-finite time");
        }
        let slave = if r.bool().map_err(bad)? {
            let mut slave = (self.desc.build)(&values, start_time)
                .map_err(|e| Fail::Error(format!("rejected FMU state: {}", e.message)))?;
            slave.load(&mut r).map_err(bad)?;
            if self.interface == Interface::ModelExchange {
                slave.load_event_state(&mut r).map_err(bad)?;
            }
            Some(slave)
        } else {
            None
        };
        r.finish().map_err(bad)?;
        let running = matches!(
            state,
            State::StepComplete
                | State::StepFailed
                | State::StepCanceled
                | State::EventMode
                | State::ContinuousTimeMode
        );
        if running && slave.is_none() {
            return error("rejected FMU state: a running state without its model");
        }
        Ok(ParsedState {
            state,
            time,
            start_time,
            stop_time: has_stop.then_some(stop),
            values,
            slave,
        })
    }

    /// Restores a blob from `save_state` (in this or another process) once
    /// [`Self::parse_state`] has checked it: all or nothing.
    pub fn restore(&mut self, p: ParsedState) -> Outcome {
        self.state = p.state;
        self.time = p.time;
        self.start_time = p.start_time;
        self.stop_time = p.stop_time;
        self.values = p.values;
        self.slave = p.slave;
        self.outputs_stale = true;
        Ok(OK)
    }
}

/// What an event update tells the master (Model Exchange).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventUpdate {
    /// The next time event, if any.
    pub next_event_time: Option<f64>,
    /// `valuesOfContinuousStatesChanged`: the integrator must restart
    /// ([`crate::fmi::model::EventResult::restart`]).
    pub restart: bool,
}

/// A checked FMU state, ready to be committed.
pub struct ParsedState {
    state: State,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    values: Vec<f64>,
    slave: Option<Box<dyn Slave>>,
}

/// Whether `x` may be written to `v` now; the reason is built out of line, only on failure.
#[inline]
fn check_settable(v: &Variable, phase: SetPhase, x: f64) -> Result<(), Fail> {
    let is_item = match v.ty {
        VarType::Enumeration(e) => e.item(x as i32).is_some(),
        _ => true,
    };
    let in_range = v.min.is_none_or(|min| x >= min) && v.max.is_none_or(|max| x <= max);
    if v.settable(phase) && x.is_finite() && is_item && in_range {
        Ok(())
    } else {
        Err(not_settable(v, phase, x))
    }
}

/// The first failing check of [`check_settable`], in the order the checks are documented.
#[cold]
#[inline(never)]
fn not_settable(v: &Variable, phase: SetPhase, x: f64) -> Fail {
    match why_not_settable(v, phase, x) {
        Err(fail) => fail,
        Ok(()) => Fail::Error(format!("vr {} ({}) = {x}: rejected", v.vr, v.name)),
    }
}

fn why_not_settable(v: &Variable, phase: SetPhase, x: f64) -> Result<(), Fail> {
    if !v.settable(phase) {
        return error(match v.causality {
            Causality::Output => format!("vr {} ({}) is an output and cannot be set", v.vr, v.name),
            _ => format!(
                "vr {} ({}) is a fixed parameter and cannot be set after initialisation",
                v.vr, v.name
            ),
        });
    }
    if !x.is_finite() {
        return error(format!(
            "vr {} ({}) = {x}: not a finite number",
            v.vr, v.name
        ));
    }
    if let VarType::Enumeration(e) = v.ty
        && e.item(x as i32).is_none()
    {
        let items: Vec<String> = e
            .items
            .iter()
            .map(|i| format!("{} = {}", i.name, i.value))
            .collect();
        return error(format!(
            "vr {} ({}) = {x}: not an item of {} ({})",
            v.vr,
            v.name,
            e.name,
            items.join(", ")
        ));
    }
    if let Some(min) = v.min
        && x < min
    {
        return error(format!(
            "vr {} ({}) = {x} is below its min = {min}",
            v.vr, v.name
        ));
    }
    if let Some(max) = v.max
        && x > max
    {
        return error(format!(
            "vr {} ({}) = {x} is above its max = {max}",
            v.vr, v.name
        ));
    }
    Ok(())
}

/// 64 bits of the GUID, stored in FMU states so a state of another interface is rejected.
fn guid_hash(desc: &ModelDescription) -> u64 {
    desc.guid().bytes().fold(0xCBF2_9CE4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01B3)
    })
}
