//! Parameters travel from the value store into the core's parameter structs through their
//! serde form: each parameter variable names a path (`faults.rho_mean[0]`) in the struct, so no
//! getter or setter is written by hand, and a core validation error (which names the same
//! path) maps back to the variable.

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::fmi::model::BuildError;
use crate::fmi::variables::{Causality, VarType, Variable};
use crate::params::ParamError;

/// One step of a path: a key and, for arrays, an element.
fn segments(path: &str) -> impl Iterator<Item = (&str, Option<usize>)> {
    path.split('.').map(|seg| match seg.split_once('[') {
        Some((key, rest)) => (key, rest.trim_end_matches(']').parse().ok()),
        None => (seg, None),
    })
}

/// The value at `path` inside a serialised parameter struct.
pub fn slot<'a>(root: &'a mut toml::Value, path: &str) -> Option<&'a mut toml::Value> {
    let mut v = root;
    for (key, index) in segments(path) {
        v = v.as_table_mut()?.get_mut(key)?;
        if let Some(i) = index {
            v = v.as_array_mut()?.get_mut(i)?;
        }
    }
    Some(v)
}

/// The serde form of a variable's value.
fn value_of(v: &Variable, x: f64) -> toml::Value {
    match v.ty {
        VarType::Real => toml::Value::Float(x),
        VarType::Integer => toml::Value::Integer(x as i64),
        VarType::Boolean => toml::Value::Boolean(x != 0.0),
        VarType::Enumeration(e) => {
            toml::Value::String(e.item(x as i32).unwrap_or("").to_ascii_lowercase())
        }
    }
}

/// The variable's start value as the number the value store holds, from the serde form.
pub fn number_of(v: &Variable, value: &toml::Value) -> Option<f64> {
    match (v.ty, value) {
        (VarType::Real, toml::Value::Float(x)) => Some(*x),
        (VarType::Integer, toml::Value::Integer(i)) => Some(*i as f64),
        (VarType::Boolean, toml::Value::Boolean(b)) => Some(f64::from(u8::from(*b))),
        (VarType::Enumeration(e), toml::Value::String(s)) => e
            .items
            .iter()
            .find(|i| i.name.eq_ignore_ascii_case(s))
            .map(|i| i.value as f64),
        _ => None,
    }
}

/// Builds `T` from its defaults overwritten by every parameter variable's current value.
pub fn params<T: Serialize + DeserializeOwned + Default>(
    vars: &[Variable],
    values: &[f64],
) -> Result<T, BuildError> {
    let mut root = toml::Value::try_from(T::default()).expect("parameter structs serialise");
    let core = vars
        .iter()
        .filter(|v| v.causality == Causality::Parameter && !v.is_setting());
    for v in core {
        let Some(slot) = slot(&mut root, v.path) else {
            return Err(BuildError {
                vr: Some(v.vr),
                message: format!("parameter path {} does not exist", v.path),
            });
        };
        *slot = value_of(v, values[v.vr as usize]);
    }
    root.try_into().map_err(|e: toml::de::Error| BuildError {
        vr: None,
        message: e.to_string(),
    })
}

/// A core validation error, pointed at the variable whose path it names (after `prefix.`).
pub fn param_error(vars: &[Variable], prefix: &str, e: ParamError) -> BuildError {
    let path = e
        .field
        .strip_prefix(prefix)
        .and_then(|p| p.strip_prefix('.'))
        .unwrap_or(&e.field);
    let var = vars.iter().find(|v| v.path == path);
    BuildError {
        vr: var.map(|v| v.vr),
        message: match var {
            Some(v) => format!("{} = {}: {}", v.name, e.value, e.reason),
            None => e.to_string(),
        },
    }
}
