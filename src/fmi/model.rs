//! What a model gives the FMI layer: a static description (variable table, enumerations,
//! default experiment) and a factory for the running slave. The layer itself knows nothing of
//! robots or controllers.

use super::logger::Category;
use super::terminals::Terminal;
use super::variables::{VarType, Variable};
use crate::enumeration::{Enumeration, Item};
use crate::snapshot::{Reader, SnapshotError, Writer};

/// A running model, built from the parameter values when initialisation ends.
pub trait Slave: Send {
    /// Writes the outputs for time `t` and the current inputs into `values` (indexed by vr).
    fn update_outputs(&mut self, t: f64, values: &mut [f64]);
    /// Whether a step of `h` is one the model can take in bounded time; a refusal is the
    /// master's argument error and changes nothing.
    fn check_step(&self, h: f64) -> Result<(), String> {
        let _ = h;
        Ok(())
    }
    /// Writes at least the outputs among `vrs` (what a getter asked for) and says whether it
    /// wrote all of them; if not, the next read asks again. For models whose outputs differ much
    /// in cost; the default writes everything.
    fn update_requested_outputs(&mut self, t: f64, values: &mut [f64], vrs: &[u32]) -> bool {
        let _ = vrs;
        self.update_outputs(t, values);
        true
    }
    /// Advances from `t` over `h` with the inputs in `values`. `outputs_current`: the last
    /// `update_outputs` was for this very `t` and these inputs, so work it shares with the step
    /// (the controller's sample) need not be done again.
    fn do_step(
        &mut self,
        t: f64,
        h: f64,
        values: &[f64],
        outputs_current: bool,
    ) -> Result<(), String>;
    /// Hands the notable event of the last step, if any, to `log` (the `logEvents` category)
    /// and forgets it. The event is kept as data and formatted only inside `log`, into the
    /// logger's stack buffer and only when the category is on: fmi2DoStep never allocates.
    fn take_event(&mut self, log: &mut dyn FnMut(std::fmt::Arguments<'_>)) {
        let _ = log;
    }
    /// Model Exchange: writes the continuous states, in the order of
    /// [`ModelExchange::states`], into `x`.
    fn continuous_states(&self, x: &mut [f64]) {
        let _ = x;
    }
    /// Model Exchange: takes the continuous states from the importer's solver.
    fn set_continuous_states(&mut self, x: &[f64]) {
        let _ = x;
    }
    /// Model Exchange: the states' derivatives at `t` with the inputs in `values`, into `dx`.
    /// Called at every solver stage: must not allocate.
    fn derivatives(&mut self, t: f64, values: &[f64], dx: &mut [f64]) {
        let _ = (t, values, dx);
    }
    /// Model Exchange: writes the outputs (and state derivatives) for `t`, the current states
    /// and the inputs in `values`. `event_mode`: discrete outputs may change now (Event Mode);
    /// in Continuous-Time Mode they hold their values from the last event.
    fn model_exchange_outputs(&mut self, t: f64, values: &mut [f64], event_mode: bool) {
        let _ = event_mode;
        self.update_outputs(t, values);
    }
    /// Model Exchange: an event at `t` (Event Mode, `fmi2NewDiscreteStates`,
    /// `fmi3UpdateDiscreteStates`): updates the discrete states with the inputs in `values`
    /// and says when the next time event is and whether the dynamics jumped.
    fn event_update(&mut self, t: f64, values: &[f64]) -> Result<EventResult, String> {
        let _ = (t, values);
        Ok(EventResult::default())
    }
    /// Model Exchange's discrete states beyond [`Slave::save`] (saved with an FMU state of a
    /// Model Exchange instance only, so Co-Simulation states keep their layout).
    fn save_event_state(&self, w: &mut Writer) {
        let _ = w;
    }
    fn load_event_state(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError> {
        let _ = r;
        Ok(())
    }
    /// Dynamic state (not the parameters, which the FMU state stores with all values).
    fn save(&self, w: &mut Writer);
    fn load(&mut self, r: &mut Reader<'_>) -> Result<(), SnapshotError>;
    fn clone_box(&self) -> Box<dyn Slave>;
}

/// What a Model Exchange event update found.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EventResult {
    /// The next time event, if any.
    pub next_event_time: Option<f64>,
    /// The right-hand side of the states jumped here (a fault switch). The states themselves
    /// are continuous, but the importer is told they changed, so that an integrator that keeps
    /// its history across events (a multistep method such as CVode's BDF) restarts rather
    /// than steps across the jump (FMI 2.0 §3.2.2, FMI 3.0 §3.2.1:
    /// valuesOfContinuousStatesChanged makes the importer re-read the states and restart).
    pub restart: bool,
}

/// Why a slave could not be built: the variable (by vr) and the reason.
#[derive(Debug, Clone, PartialEq)]
pub struct BuildError {
    pub vr: Option<u32>,
    pub message: String,
}

pub type Factory = fn(values: &[f64], start_time: f64) -> Result<Box<dyn Slave>, BuildError>;

/// A continuous state of Model Exchange: the variable that holds it, the variable that holds
/// its derivative (`der(x)`) and its nominal magnitude (the importer's error scaling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuousState {
    pub state: u32,
    pub derivative: u32,
    pub nominal: f64,
}

/// What a model declares for Model Exchange beside Co-Simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelExchange {
    /// In the order of the state vector x of `fmi2GetContinuousStates` and friends.
    pub states: &'static [ContinuousState],
}

pub struct ModelDescription {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    /// In value-reference order; the references skip `time_vr`.
    pub variables: &'static [Variable],
    /// The value reference of the independent variable `time`, which FMI 3.0 requires and FMI
    /// 2.0 leaves implicit. The table does not hold it; it is fixed, as released, so that
    /// variables appended to the table do not move it.
    pub time_vr: u32,
    pub enumerations: &'static [&'static Enumeration],
    /// The variables grouped for connection by terminal (`terminalsAndIcons.xml`); not part of
    /// the GUID, since they change no variable.
    pub terminals: &'static [Terminal],
    /// Model Exchange beside Co-Simulation, if the model provides it.
    pub model_exchange: Option<ModelExchange>,
    /// startTime, stopTime, stepSize.
    pub default_experiment: (f64, f64, f64),
    /// Distinguishes this model's saved states from another's.
    pub state_kind: u16,
    pub build: Factory,
}

/// Log categories every model declares (`LogCategories`), in the order of their values.
pub const LOG_CATEGORIES: &[Item] = Category::ENUMERATION.items;

impl ModelDescription {
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        let position = if vr > self.time_vr { vr - 1 } else { vr };
        self.variables.get(position as usize).filter(|v| v.vr == vr)
    }

    /// The value reference of the independent variable `time` (FMI 3.0).
    pub fn time_vr(&self) -> u32 {
        self.time_vr
    }

    /// One more than the largest value reference of the table: the length of a value store
    /// indexed by value reference.
    pub fn vr_end(&self) -> usize {
        self.variables.last().map_or(0, |v| v.vr as usize + 1)
    }

    /// The value references a getter of `standard` accepts, in words: "0 to 78".
    pub fn vr_range(&self, standard: super::Standard) -> String {
        let end = self.vr_end() as u32;
        match standard {
            super::Standard::Fmi3 => format!("0 to {}", (end - 1).max(self.time_vr)),
            super::Standard::Fmi2 if self.time_vr + 1 < end => {
                format!("0 to {} except {}", end - 1, self.time_vr)
            }
            super::Standard::Fmi2 => format!("0 to {}", end - 1),
        }
    }

    pub fn by_name(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The continuous states of Model Exchange (none without it).
    pub fn states(&self) -> &'static [ContinuousState] {
        self.model_exchange.map_or(&[], |me| me.states)
    }

    /// The state whose derivative `vr` holds, if it holds one.
    pub fn state_of_derivative(&self, vr: u32) -> Option<&'static ContinuousState> {
        self.states().iter().find(|s| s.derivative == vr)
    }

    /// The state `vr` holds, if it is one.
    pub fn state(&self, vr: u32) -> Option<&'static ContinuousState> {
        self.states().iter().find(|s| s.state == vr)
    }

    /// The outputs, in value-reference order (the `ModelStructure` of both standards).
    pub fn outputs(&self) -> impl Iterator<Item = &'static Variable> {
        let vars: &'static [Variable] = self.variables;
        vars.iter()
            .filter(|v| v.causality == super::variables::Causality::Output)
    }

    /// The start values, indexed by value reference (0 for outputs and for `time_vr`).
    pub fn start_values(&self) -> Vec<f64> {
        let mut values = vec![0.0; self.vr_end()];
        for v in self.variables {
            values[v.vr as usize] = v.start.unwrap_or(0.0);
        }
        values
    }

    /// The GUID: a 128-bit hash of everything the interface declares, so it changes whenever
    /// a variable, type, unit, range or description changes.
    pub fn guid(&self) -> String {
        let mut h = Hasher::new();
        h.str(self.model_name);
        h.str(self.model_identifier);
        h.str(self.description);
        for e in self.enumerations {
            h.str(e.name);
            for i in e.items {
                h.str(i.name);
                h.u64(i.value as u64);
                h.str(i.description);
            }
        }
        for v in self.variables {
            h.str(v.name);
            h.u64(v.vr as u64);
            h.str(v.ty.xml_name());
            if let VarType::Enumeration(e) = v.ty {
                h.str(e.name);
            }
            h.str(v.causality.xml_name());
            h.str(v.variability.xml_name());
            for x in [v.start, v.min, v.max] {
                h.u64(x.map_or(u64::MAX, f64::to_bits));
            }
            h.str(v.unit.unwrap_or("-"));
            h.str(v.description);
            h.str(v.path);
            for d in v.depends_on {
                h.u64(*d as u64);
            }
            h.u64(u64::MAX - 1);
        }
        if let Some(me) = self.model_exchange {
            h.str("ModelExchange");
            for s in me.states {
                h.u64(s.state as u64);
                h.u64(s.derivative as u64);
                h.u64(s.nominal.to_bits());
            }
        }
        let (a, b) = h.finish();
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            a >> 32,
            (a >> 16) & 0xFFFF,
            a & 0xFFFF,
            b >> 48,
            b & 0xFFFF_FFFF_FFFF
        )
    }
}

/// Two independent 64-bit FNV-1a streams (different offset bases) make a 128-bit digest.
struct Hasher(u64, u64);

impl Hasher {
    const PRIME: u64 = 0x0000_0100_0000_01B3;

    fn new() -> Self {
        Self(0xCBF2_9CE4_8422_2325, 0x6C62_272E_07BB_0142)
    }

    fn byte(&mut self, b: u8) {
        self.0 = (self.0 ^ b as u64).wrapping_mul(Self::PRIME);
        self.1 = (self.1 ^ (b ^ 0x5A) as u64).wrapping_mul(Self::PRIME);
    }

    fn str(&mut self, s: &str) {
        for b in s.bytes() {
            self.byte(b);
        }
        self.byte(0xFF); // separator, so "ab","c" differs from "a","bc"
    }

    fn u64(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.byte(b);
        }
    }

    fn finish(self) -> (u64, u64) {
        (self.0, self.1)
    }
}
