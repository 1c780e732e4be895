//! Parameter checking shared by every parameter struct: an error names the field and the value.

use core::fmt;

use crate::text;
pub use crate::text::Text;

/// A rejected parameter: which field, what value, and why. Built without a heap in the
/// `no_std` build (where [`Text`] has a fixed capacity).
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub field: Text,
    pub value: Text,
    pub reason: Text,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

impl core::error::Error for ParamError {}

pub type ParamResult = Result<(), ParamError>;

/// Joins a path prefix and a field name the way scenario files spell them (`plant.robot.length`);
/// `field` may be formatted in place (`format_args!("k1[{i}]")`).
pub fn path(prefix: &str, field: impl fmt::Display) -> Text {
    if prefix.is_empty() {
        text!("{field}")
    } else {
        text!("{prefix}.{field}")
    }
}

pub fn fail(field: Text, value: impl fmt::Display, reason: impl fmt::Display) -> ParamError {
    ParamError {
        field,
        value: text!("{value}"),
        reason: text!("{reason}"),
    }
}

pub fn finite(prefix: &str, field: &str, v: f64) -> ParamResult {
    if v.is_finite() {
        Ok(())
    } else {
        Err(fail(path(prefix, field), v, "must be a finite number"))
    }
}

pub fn positive(prefix: &str, field: &str, v: f64) -> ParamResult {
    finite(prefix, field, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(fail(path(prefix, field), v, "must be > 0"))
    }
}

pub fn non_negative(prefix: &str, field: &str, v: f64) -> ParamResult {
    finite(prefix, field, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(fail(path(prefix, field), v, "must be >= 0"))
    }
}

/// Element-wise check of a per-joint pair, naming the element as `field[i]`.
pub fn each(
    prefix: &str,
    field: &str,
    v: &[f64],
    check: fn(&str, &str, f64) -> ParamResult,
) -> ParamResult {
    for (i, x) in v.iter().enumerate() {
        check(prefix, &text!("{field}[{i}]"), *x)?;
    }
    Ok(())
}
