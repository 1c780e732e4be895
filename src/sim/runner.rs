//! Native closed loop: plant and controller at the sampling period T with a zero-order hold,
//! in the same order an FMI master uses (sample at t_k, step the plant, advance the controller).

use nalgebra::Vector2;

use super::scenario::Scenario;
use super::summary::{Summary, SummaryBuilder};
use crate::control::{ControlUnit, Signals};
use crate::params::ParamError;
use crate::robot::{Plant, PlantOutputs};

/// Everything known at one sample t_k.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    pub t: f64,
    pub q: Vector2<f64>,
    pub q_dot: Vector2<f64>,
    pub control: Signals,
    /// Plant diagnostics at t_k, with the force held over the step that ended at t_k.
    pub plant: PlantOutputs,
}

/// Runs the scenario, handing each sample to `sink`; allocation-free per sample.
pub fn run(scenario: &Scenario, mut sink: impl FnMut(&Row)) -> Result<Summary, ParamError> {
    scenario.validate()?;
    let mut plant = Plant::new(scenario.plant)?;
    let mut control = ControlUnit::new(&scenario.controller)?;
    let mut summary = SummaryBuilder::new(scenario);
    for (t, h) in scenario.steps() {
        let (q, q_dot) = (plant.q(), plant.q_dot());
        let u = control.sample(t, &q, &q_dot);
        let row = Row {
            t,
            q,
            q_dot,
            control: *control.signals(),
            plant: plant.outputs(),
        };
        sink(&row);
        if !summary.add(&row, plant.saturate(u) != u) {
            break; // non-finite: stop, the summary says where
        }
        if let Some(h) = h {
            plant.step(t, h, u);
            control.advance(h).expect("sampled just above");
        }
    }
    Ok(summary.finish(control.counters()))
}
