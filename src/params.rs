//! Parameter checking shared by every parameter struct: an error names the field and the value.

use std::fmt;

/// A rejected parameter: which field, what value, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    pub field: String,
    pub value: String,
    pub reason: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.reason)
    }
}

impl std::error::Error for ParamError {}

pub type ParamResult = Result<(), ParamError>;

/// Joins a path prefix and a field name the way scenario files spell them (`plant.robot.length`).
pub fn path(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    }
}

pub fn fail(field: String, value: impl fmt::Display, reason: impl Into<String>) -> ParamError {
    ParamError {
        field,
        value: value.to_string(),
        reason: reason.into(),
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
        check(prefix, &format!("{field}[{i}]"), *x)?;
    }
    Ok(())
}
