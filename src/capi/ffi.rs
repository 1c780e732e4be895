//! The boundary guards every exported function uses: panic catching, pointer checks, finite
//! checks. Failures record their message in the calling thread when they are created.

use core::fmt;
#[cfg(feature = "std")]
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::message;
use super::status::CrfStatus;

/// A failed call; its message is already in the calling thread's last-error buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Error(pub CrfStatus);

pub(crate) type Result<T> = core::result::Result<T, Error>;

/// Records the message and returns the failure.
pub(crate) fn fail(status: CrfStatus, args: fmt::Arguments<'_>) -> Error {
    message::set_last(args);
    Error(status)
}

#[cfg(feature = "std")]
pub(crate) fn panic_message(payload: &(dyn core::any::Any + Send)) -> &str {
    crate::panic::message(payload).unwrap_or("(no message)")
}

/// Runs an exported function's body; a panic becomes `CRF_ERR_PANIC` with its message.
#[cfg(feature = "std")]
pub(crate) fn entry(body: impl FnOnce() -> Result<()>) -> CrfStatus {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => CrfStatus::CRF_OK,
        Ok(Err(e)) => e.0,
        Err(payload) => {
            let text = panic_message(&*payload);
            fail(
                CrfStatus::CRF_ERR_PANIC,
                format_args!("panic inside the crf library: {text}"),
            )
            .0
        }
    }
}

/// Runs an exported function's body. Without std there is no unwinding: a panic ends in the
/// firmware's panic handler (docs/embedded.md), never back here.
#[cfg(not(feature = "std"))]
pub(crate) fn entry(body: impl FnOnce() -> Result<()>) -> CrfStatus {
    match body() {
        Ok(()) => CrfStatus::CRF_OK,
        Err(e) => e.0,
    }
}

/// A pointer the function will read or write must be non-NULL and aligned for `T`.
pub(crate) fn check_ptr<T>(p: *const T, name: impl fmt::Display) -> Result<()> {
    if p.is_null() {
        return Err(fail(
            CrfStatus::CRF_ERR_NULL_POINTER,
            format_args!("{name} is NULL"),
        ));
    }
    if !p.is_aligned() {
        return Err(fail(
            CrfStatus::CRF_ERR_MISALIGNED_POINTER,
            format_args!(
                "{name} = {p:p} is not aligned to {} bytes",
                core::mem::align_of::<T>()
            ),
        ));
    }
    Ok(())
}

/// An optional output: NULL means "not wanted", anything else must be aligned.
pub(crate) fn check_optional<T>(p: *const T, name: &str) -> Result<()> {
    if p.is_null() {
        Ok(())
    } else {
        check_ptr(p, name)
    }
}

pub(crate) fn finite(v: f64, name: &str) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(fail(
            CrfStatus::CRF_ERR_NON_FINITE,
            format_args!("{name} = {v}: must be a finite number"),
        ))
    }
}

pub(crate) fn finite_all(v: &[f64], name: &str) -> Result<()> {
    for (i, x) in v.iter().enumerate() {
        if !x.is_finite() {
            return Err(fail(
                CrfStatus::CRF_ERR_NON_FINITE,
                format_args!("{name}[{i}] = {x}: must be a finite number"),
            ));
        }
    }
    Ok(())
}

/// A step length: finite and > 0.
pub(crate) fn step_length(h: f64, name: &str) -> Result<()> {
    finite(h, name)?;
    if h > 0.0 {
        Ok(())
    } else {
        Err(fail(
            CrfStatus::CRF_ERR_INVALID_ARGUMENT,
            format_args!("{name} = {h}: must be > 0"),
        ))
    }
}

/// Reads a finite pair of doubles from a C `const double[2]`.
///
/// # Safety
/// If `p` is non-NULL and aligned it must point to two readable doubles.
pub(crate) unsafe fn read_pair(p: *const f64, name: &str) -> Result<[f64; 2]> {
    check_ptr(p, name)?;
    let v = unsafe { p.cast::<[f64; 2]>().read() };
    finite_all(&v, name)?;
    Ok(v)
}

/// Reads a plain-data struct (every bit pattern valid) the caller passed in.
///
/// # Safety
/// If `p` is non-NULL and aligned it must point to a readable `T`.
pub(crate) unsafe fn read<T: Copy>(p: *const T, name: &str) -> Result<T> {
    check_ptr(p, name)?;
    Ok(unsafe { p.read() })
}

/// Writes a value to an output the caller checked with `check_ptr` or `check_optional`.
///
/// # Safety
/// `p` must be NULL or valid for writing a `T` and aligned.
pub(crate) unsafe fn write<T>(p: *mut T, v: T) {
    if !p.is_null() {
        unsafe { p.write(v) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_becomes_a_status_and_a_message() {
        let status = entry(|| panic!("boom {}", 42));
        assert_eq!(status, CrfStatus::CRF_ERR_PANIC);
        assert_eq!(message::last(), "panic inside the crf library: boom 42");
        assert_eq!(entry(|| Ok(())), CrfStatus::CRF_OK);
        let status = entry(|| Err(fail(CrfStatus::CRF_ERR_BAD_STATE, format_args!("x"))));
        assert_eq!(status, CrfStatus::CRF_ERR_BAD_STATE);
    }

    #[test]
    fn pointer_checks() {
        let v = [1.0f64, 2.0, 3.0];
        assert_eq!(check_ptr(v.as_ptr(), "v"), Ok(()));
        let null: *const f64 = core::ptr::null();
        assert_eq!(
            check_ptr(null, "q"),
            Err(Error(CrfStatus::CRF_ERR_NULL_POINTER))
        );
        assert_eq!(message::last(), "q is NULL");
        let odd = v.as_ptr().cast::<u8>().wrapping_add(1).cast::<f64>();
        assert_eq!(
            check_ptr(odd, "q"),
            Err(Error(CrfStatus::CRF_ERR_MISALIGNED_POINTER))
        );
        assert!(message::last().ends_with("is not aligned to 8 bytes"));
        assert_eq!(check_optional(null, "d"), Ok(()));
        assert_eq!(
            check_optional(odd, "d"),
            Err(Error(CrfStatus::CRF_ERR_MISALIGNED_POINTER))
        );
    }
}
