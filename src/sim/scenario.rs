//! Scenario files (TOML): every plant, fault, disturbance, bound and controller parameter.
//! Unknown fields are rejected; missing ones take the paper scenario's values.

use serde::{Deserialize, Serialize};

use crate::control::ControllerParams;
use crate::params::{self, ParamError, fail};
use crate::robot::PlantParams;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub name: String,
    /// Run length, s (docs/equations.md §10: 60 s chosen; the paper does not print it).
    pub t_end: f64,
    /// Controller sampling period T, s (paper: 1 ms).
    pub sample_period: f64,
    pub plant: PlantParams,
    pub controller: ControllerParams,
}

impl Default for Scenario {
    fn default() -> Self {
        Self {
            name: "paper".into(),
            t_end: 60.0,
            sample_period: 1e-3,
            plant: PlantParams::default(),
            controller: ControllerParams::default(),
        }
    }
}

#[derive(Debug)]
pub enum ScenarioError {
    /// The file is not valid TOML for a scenario (unknown field, wrong type, …).
    Parse(String),
    Invalid(ParamError),
}

impl std::fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Parse(m) => write!(f, "scenario file: {m}"),
            Self::Invalid(e) => write!(f, "scenario: {e}"),
        }
    }
}

impl std::error::Error for ScenarioError {}

impl From<ParamError> for ScenarioError {
    fn from(e: ParamError) -> Self {
        Self::Invalid(e)
    }
}

/// Deep merge: tables recursively, everything else replaced.
fn merge(base: &mut toml::Table, over: toml::Table) {
    for (key, value) in over {
        match (base.get_mut(&key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            (_, v) => {
                base.insert(key, v);
            }
        }
    }
}

impl Scenario {
    /// Parses a scenario file. Whatever it leaves out keeps the paper scenario's value, also
    /// inside a table it does name (so `[controller.bounds.k_b]` with only `amplitude` keeps
    /// the paper's offsets).
    pub fn from_toml(text: &str) -> Result<Self, ScenarioError> {
        let parse = |e: toml::de::Error| ScenarioError::Parse(e.to_string());
        let user: toml::Table = text.parse().map_err(parse)?;
        let mut merged = toml::Table::try_from(Scenario::default()).expect("serialises");
        merge(&mut merged, user);
        let s: Scenario = toml::Value::Table(merged).try_into().map_err(parse)?;
        s.validate()?;
        Ok(s)
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        params::positive("", "t_end", self.t_end)?;
        params::positive("", "sample_period", self.sample_period)?;
        self.plant.validate("plant")?;
        self.controller.validate("controller")?;
        // The barrier needs e₁(0) strictly inside the funnel, or (15) is undefined from the start.
        let c = &self.controller;
        let r = c.reference.at(0.0);
        let e1 = nalgebra::Vector2::from(self.plant.q0) - r.q;
        if !c.bounds.contains(0.0, &e1) {
            let f = c.bounds.at(0.0);
            return Err(fail(
                "plant.q0".into(),
                format!("{:?}", self.plant.q0),
                format!(
                    "e1(0) = [{}, {}] lies outside the bounds (k_b(0), k_c(0)) = ([{}, {}], [{}, {}])",
                    e1[0], e1[1], f.b.k[0], f.b.k[1], f.c.k[0], f.c.k[1]
                ),
            ));
        }
        Ok(())
    }

    /// Communication points 0 = t₀ < t₁ < … with the step that follows each: exactly T, a last
    /// partial step if T does not divide t_end (a remainder below 10⁻⁶ T is rounding), none after
    /// the last point. Time accumulates as
    /// t + h, the way an FMU advances its clock, so the native run and an FMU run see the same
    /// times.
    pub fn steps(&self) -> impl Iterator<Item = (f64, Option<f64>)> + '_ {
        let period = self.sample_period;
        let full = ((self.t_end / period) * (1.0 + 1e-12)).floor() as u64;
        let end = self.t_end;
        let mut t = 0.0;
        let mut k = 0u64;
        let mut done = false;
        std::iter::from_fn(move || {
            if done {
                return None;
            }
            let h = if k < full {
                Some(period)
            } else if end - t > 1e-6 * period {
                Some(end - t)
            } else {
                None
            };
            let point = (t, h);
            match h {
                Some(h) => t += h,
                None => done = true,
            }
            k += 1;
            Some(point)
        })
    }

    pub fn sample_times(&self) -> impl Iterator<Item = f64> + '_ {
        self.steps().map(|(t, _)| t)
    }
}
