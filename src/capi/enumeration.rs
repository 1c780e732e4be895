//! The enumerations of the C API as data, so that a binding reads the names and numbers from the
//! library it loads instead of copying them (the Python package does).

use core::ffi::c_char;

use super::ffi::{self, fail};
use super::status::CrfStatus;
use crate::control::Algorithm;
use crate::control::afftc::BarrierForm;
use crate::control::aftc::PsiForm;
use crate::enumeration::Enumeration;
use crate::robot::integrator::Integrator;

/// Every enumeration of `include/crf.h`, in the order of the header and of the
/// `crf_enumeration_*` indices.
pub static ENUMERATIONS: [&Enumeration; 5] = [
    &CrfStatus::ENUMERATION,
    &Algorithm::ENUMERATION,
    &PsiForm::ENUMERATION,
    &BarrierForm::ENUMERATION,
    &Integrator::ENUMERATION,
];

/// The C type name (`"CrfStatus"`) of enumeration number `enumeration`, numbered from 0 in the
/// order of the enums in this header, or NULL for a number past the last one: count them by
/// asking for 0, 1, ... until NULL.
///
/// # Safety
/// Always safe to call, from any thread. The string is static; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_enumeration_name(enumeration: u32) -> *const c_char {
    ENUMERATIONS
        .get(enumeration as usize)
        .map_or(core::ptr::null(), |e| e.c_type_c().as_ptr())
}

/// Item number `item` (0, 1, ...) of enumeration number `enumeration` (as
/// `crf_enumeration_name`): `*c_name` gets its C constant (`"CRF_ALGORITHM_PID"`), `*name` its
/// name in the FMUs' model descriptions (`"PID"`; lower-cased, in scenario files) and `*value`
/// its number. An index past the last returns `CRF_ERR_INVALID_ARGUMENT`, so a loop over `item`
/// ends at the first error. Allocation-free.
///
/// # Safety
/// `c_name`, `name` and `value` must each be NULL (rejected with `CRF_ERR_NULL_POINTER`) or
/// point to writable, aligned memory of their type; nothing is written on error. The strings are
/// static; do not free them. Thread-safe: touches no shared state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_enumeration_item(
    enumeration: u32,
    item: u32,
    c_name: *mut *const c_char,
    name: *mut *const c_char,
    value: *mut i32,
) -> CrfStatus {
    ffi::entry(|| {
        ffi::check_ptr(c_name, "c_name")?;
        ffi::check_ptr(name, "name")?;
        ffi::check_ptr(value, "value")?;
        let e = ENUMERATIONS.get(enumeration as usize).ok_or_else(|| {
            fail(
                CrfStatus::CRF_ERR_INVALID_ARGUMENT,
                format_args!(
                    "enumeration = {enumeration}: there are {} (0 to {})",
                    ENUMERATIONS.len(),
                    ENUMERATIONS.len() - 1
                ),
            )
        })?;
        let i = e.items.get(item as usize).ok_or_else(|| {
            fail(
                CrfStatus::CRF_ERR_INVALID_ARGUMENT,
                format_args!(
                    "item = {item}: {} has {} items (0 to {})",
                    e.c_type,
                    e.items.len(),
                    e.items.len() - 1
                ),
            )
        })?;
        unsafe {
            ffi::write(c_name, i.c_name_c().as_ptr());
            ffi::write(name, i.name_c().as_ptr());
            ffi::write(value, i.value);
        }
        Ok(())
    })
}
