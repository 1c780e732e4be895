//! Status codes of every fallible `crf_*` call.

use core::ffi::c_char;

crate::enumeration::declare! {
    #[allow(non_camel_case_types)]
    pub enum CrfStatus: "Status",
        "Result of a `crf_*` call: `CRF_OK` (0) or a negative error code. The message of the \
         failure is in `crf_last_error()` (and in the handle's own last-error message when a \
         valid handle was passed)";
    C "CrfStatus", "CRF_";
    {
        CRF_OK = 0, "OK", "OK", "Success";
        CRF_ERR_NULL_POINTER = -1, "ERR_NULL_POINTER", "ERR_NULL_POINTER",
            "A required pointer argument (handle, input, output or buffer) was NULL";
        CRF_ERR_MISALIGNED_POINTER = -2, "ERR_MISALIGNED_POINTER", "ERR_MISALIGNED_POINTER",
            "A pointer argument was not aligned for its type (8 bytes for `double`)";
        CRF_ERR_INVALID_HANDLE = -3, "ERR_INVALID_HANDLE", "ERR_INVALID_HANDLE",
            "The handle is not a live handle of the expected kind (freed, or a plant passed as \
             a controller). Detection is best effort: using a freed handle is undefined \
             behaviour";
        CRF_ERR_INVALID_PARAMETER = -4, "ERR_INVALID_PARAMETER", "ERR_INVALID_PARAMETER",
            "A parameter struct was rejected at create; the message names the field and its \
             value";
        CRF_ERR_INVALID_ARGUMENT = -5, "ERR_INVALID_ARGUMENT", "ERR_INVALID_ARGUMENT",
            "A scalar argument is out of range (for example a step h <= 0)";
        CRF_ERR_NON_FINITE = -6, "ERR_NON_FINITE", "ERR_NON_FINITE",
            "An input was NaN or infinite";
        CRF_ERR_NOT_SAMPLED = -7, "ERR_NOT_SAMPLED", "ERR_NOT_SAMPLED",
            "`crf_controller_advance` without a pending sample";
        CRF_ERR_BUFFER_TOO_SMALL = -8, "ERR_BUFFER_TOO_SMALL", "ERR_BUFFER_TOO_SMALL",
            "The caller's buffer is smaller than the saved state; the size needed was reported";
        CRF_ERR_BAD_STATE = -9, "ERR_BAD_STATE", "ERR_BAD_STATE",
            "A state blob was rejected (damaged, truncated, foreign, other kind or algorithm)";
        CRF_ERR_DIVERGED = -10, "ERR_DIVERGED", "ERR_DIVERGED",
            "The result became NaN or infinite (the closed loop diverged); reset or restore a \
             state";
        CRF_ERR_PANIC = -11, "ERR_PANIC", "ERR_PANIC",
            "A panic was caught inside the library; the handle is poisoned until reset or \
             restore";
        CRF_ERR_NO_HANDLE = -12, "ERR_NO_HANDLE", "ERR_NO_HANDLE",
            "Every handle of the library's fixed pool is in use (the heap-free build for \
             microcontrollers); free one first";
    }
}

impl CrfStatus {
    /// The C constant's name (`"CRF_ERR_NULL_POINTER"`).
    pub fn c_name(self) -> &'static str {
        self.item().c_name
    }
}

/// The name of a status code (`"CRF_ERR_NULL_POINTER"`), or `"CRF_UNKNOWN_STATUS"` for a number
/// that is not one. Takes the code as a plain integer so any value is safe to pass.
///
/// # Safety
/// Always safe to call, from any thread. The returned string is static; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_status_name(code: i32) -> *const c_char {
    CrfStatus::from_value(code)
        .map_or(c"CRF_UNKNOWN_STATUS", |s| s.item().c_name_c())
        .as_ptr()
}
