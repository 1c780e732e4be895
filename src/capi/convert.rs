//! C representations of booleans and enumerations inside parameter structs: plain `int32_t`, so
//! that any value a C caller writes is a valid Rust value and is checked, not trusted.

use crate::enumeration::Enumeration;
use crate::params::{ParamError, fail, path};

/// `0` or `1` to a bool; anything else is an invalid parameter named `prefix.field`.
pub(crate) fn flag(prefix: &str, field: &str, v: i32) -> Result<bool, ParamError> {
    match v {
        0 => Ok(false),
        1 => Ok(true),
        _ => Err(fail(path(prefix, field), v, "must be 0 or 1")),
    }
}

pub(crate) fn from_flag(v: bool) -> i32 {
    i32::from(v)
}

/// An enumeration value by its number, or an invalid parameter listing the accepted ones by
/// their C names.
pub(crate) fn choice<T>(
    prefix: &str,
    field: &str,
    v: i32,
    from_value: fn(i32) -> Option<T>,
    e: &Enumeration,
) -> Result<T, ParamError> {
    if let Some(t) = from_value(v) {
        return Ok(t);
    }
    let accepted: Vec<String> = e
        .items
        .iter()
        .map(|i| format!("{} ({})", i.value, i.c_name))
        .collect();
    Err(fail(
        path(prefix, field),
        v,
        format!("must be one of {}", accepted.join(", ")),
    ))
}
