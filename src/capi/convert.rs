//! C representations of booleans and enumerations inside parameter structs: plain `int32_t`, so
//! that any value a C caller writes is a valid Rust value and is checked, not trusted.

use core::fmt;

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
    Err(fail(
        path(prefix, field),
        v,
        format_args!("must be one of {}", Accepted(e)),
    ))
}

/// An enumeration's items as `0 (CRF_X), 1 (CRF_Y)`, written without allocating.
struct Accepted<'a>(&'a Enumeration);

impl fmt::Display for Accepted<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, i) in self.0.items.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{} ({})", i.value, i.c_name)?;
        }
        Ok(())
    }
}
