//! The text of a caught panic, for each layer that turns one into an error (the campaign's
//! error rows, the C API's `CRF_ERR_PANIC`, the FMI exports' Fatal message).

use std::any::Any;

/// The payload's message, when the panic was given one (`panic!("...")` or a formatted one).
pub(crate) fn message(payload: &(dyn Any + Send)) -> Option<&str> {
    payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
}
