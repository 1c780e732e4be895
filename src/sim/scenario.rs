//! Scenario files (TOML): every plant, fault, disturbance, bound and controller parameter.
//! The keys a file may hold are declared in [`KEYS`] (the run's own keys, then the parameter
//! tables of the two FMUs under `plant` and `controller`); a key not declared there is
//! rejected, and missing ones take the paper scenario's values. docs/reference/scenario.md is
//! generated from the same declaration (`crate::sim::pages`).

use std::sync::LazyLock;

use serde::{Deserialize, Serialize};

use crate::control::ControllerParams;
use crate::enumeration::Enumeration;
use crate::fmi::variables::{Causality, VarType, Variable};
use crate::models::{bind, controller, robot};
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

/// The type of a scenario key's value, as TOML spells it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyType {
    String,
    Float,
    Integer,
    Boolean,
    /// A string, one of the lower-cased item names of the enumeration.
    Choice(&'static Enumeration),
}

impl KeyType {
    fn of(ty: VarType) -> Self {
        match ty {
            VarType::Real => Self::Float,
            VarType::Integer => Self::Integer,
            VarType::Boolean => Self::Boolean,
            VarType::Enumeration(e) => Self::Choice(e),
        }
    }

    /// The TOML type name: `float`, `integer`, `boolean`, `string`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::String | Self::Choice(_) => "string",
            Self::Float => "float",
            Self::Integer => "integer",
            Self::Boolean => "boolean",
        }
    }

    /// The values a `Choice` allows, as a file writes them (`rk6`).
    pub fn choices(&self) -> Vec<String> {
        match self {
            Self::Choice(e) => e
                .items
                .iter()
                .map(|i| i.name.to_ascii_lowercase())
                .collect(),
            _ => Vec::new(),
        }
    }
}

/// One key of a scenario file: a leaf of the TOML document.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The dotted path as the file spells it and errors name it, `plant.faults.rho_mean[0]`
    /// (element 0 of the array `rho_mean` in table `[plant.faults]`).
    pub path: String,
    pub ty: KeyType,
    pub unit: Option<&'static str>,
    /// The range the FMU declares for the same parameter (the file is checked by the core's
    /// validation, which reports a value outside its range by key).
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

/// The run's own keys, at the top of the file: (key, type, unit, description).
const RUN_KEYS: [(&str, KeyType, Option<&str>, &str); 3] = [
    (
        "name",
        KeyType::String,
        None,
        "Name of the scenario; the summary repeats it",
    ),
    (
        "t_end",
        KeyType::Float,
        Some("s"),
        "Run length: the closed loop runs from 0 to t_end",
    ),
    (
        "sample_period",
        KeyType::Float,
        Some("s"),
        "Controller sampling period T; the plant input is held over each period",
    ),
];

/// The parameter tables behind the sections of a scenario file: `[plant...]` holds the
/// parameters of ContinuumRobot.fmu, `[controller...]` those of AftcController.fmu, at the
/// paths of the core's parameter structs.
pub const SECTIONS: [(&str, &[Variable]); 2] = [
    ("plant", robot::VARIABLES),
    ("controller", controller::VARIABLES),
];

/// Every key a scenario file may hold, in declaration order: the run's keys, then the plant's,
/// then the controller's. `Scenario::from_toml` rejects any other.
pub static KEYS: LazyLock<Vec<Key>> = LazyLock::new(|| {
    let run = RUN_KEYS.iter().map(|&(path, ty, unit, description)| Key {
        path: path.to_string(),
        ty,
        unit,
        min: None,
        max: None,
        description,
    });
    let sections = SECTIONS.iter().flat_map(|&(section, vars)| {
        vars.iter()
            .filter(|v| v.causality == Causality::Parameter && !v.is_setting())
            .map(move |v| Key {
                path: params::path(section, v.path),
                ty: KeyType::of(v.ty),
                unit: v.unit.filter(|u| !u.is_empty()),
                min: v.min,
                max: v.max,
                description: v.description,
            })
    });
    run.chain(sections).collect()
});

/// The default of the key at `path` (the paper scenario's, from `Scenario::default()`), or
/// None when no key has that path.
pub fn default_of(path: &str) -> Option<toml::Value> {
    let mut root = toml::Value::try_from(Scenario::default()).expect("serialises");
    bind::slot(&mut root, path).cloned()
}

/// Every leaf of a TOML table, as `a.b[0].c` paths.
pub fn leaves(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                leaves(&params::path(prefix, k), x, out);
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                leaves(&format!("{prefix}[{i}]"), x, out);
            }
        }
        _ => out.push(prefix.to_string()),
    }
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
        let mut given = Vec::new();
        leaves("", &toml::Value::Table(user.clone()), &mut given);
        if let Some(unknown) = given.iter().find(|p| !KEYS.iter().any(|k| &k.path == *p)) {
            return Err(ScenarioError::Parse(format!(
                "unknown field `{unknown}`: not a key of a scenario file \
                 (docs/reference/scenario.md lists them)"
            )));
        }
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
