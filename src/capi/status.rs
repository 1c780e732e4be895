//! Status codes of every fallible `crf_*` call.

use std::ffi::c_char;

/// Result of a `crf_*` call: `CRF_OK` (0) or a negative error code. The message of the failure is
/// in `crf_last_error()` (and in the handle's own last-error message when a valid handle was
/// passed).
#[allow(non_camel_case_types)]
#[repr(i32)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CrfStatus {
    /// Success.
    CRF_OK = 0,
    /// A required pointer argument (handle, input, output or buffer) was NULL.
    CRF_ERR_NULL_POINTER = -1,
    /// A pointer argument was not aligned for its type (8 bytes for `double`).
    CRF_ERR_MISALIGNED_POINTER = -2,
    /// The handle is not a live handle of the expected kind (freed, or a plant passed as a
    /// controller). Detection is best effort: using a freed handle is undefined behaviour.
    CRF_ERR_INVALID_HANDLE = -3,
    /// A parameter struct was rejected at create; the message names the field and its value.
    CRF_ERR_INVALID_PARAMETER = -4,
    /// A scalar argument is out of range (for example a step h <= 0).
    CRF_ERR_INVALID_ARGUMENT = -5,
    /// An input was NaN or infinite.
    CRF_ERR_NON_FINITE = -6,
    /// `crf_controller_advance` without a pending sample.
    CRF_ERR_NOT_SAMPLED = -7,
    /// The caller's buffer is smaller than the saved state; the size needed was reported.
    CRF_ERR_BUFFER_TOO_SMALL = -8,
    /// A state blob was rejected (damaged, truncated, foreign, other kind or algorithm).
    CRF_ERR_BAD_STATE = -9,
    /// The result became NaN or infinite (the closed loop diverged); reset or restore a state.
    CRF_ERR_DIVERGED = -10,
    /// A panic was caught inside the library; the handle is poisoned until reset or restore.
    CRF_ERR_PANIC = -11,
}

impl CrfStatus {
    /// Every status, `CRF_OK` first.
    pub fn all() -> [CrfStatus; 12] {
        [
            CrfStatus::CRF_OK,
            CrfStatus::CRF_ERR_NULL_POINTER,
            CrfStatus::CRF_ERR_MISALIGNED_POINTER,
            CrfStatus::CRF_ERR_INVALID_HANDLE,
            CrfStatus::CRF_ERR_INVALID_PARAMETER,
            CrfStatus::CRF_ERR_INVALID_ARGUMENT,
            CrfStatus::CRF_ERR_NON_FINITE,
            CrfStatus::CRF_ERR_NOT_SAMPLED,
            CrfStatus::CRF_ERR_BUFFER_TOO_SMALL,
            CrfStatus::CRF_ERR_BAD_STATE,
            CrfStatus::CRF_ERR_DIVERGED,
            CrfStatus::CRF_ERR_PANIC,
        ]
    }

    /// The constant's name as a NUL-terminated string.
    fn c_name(self) -> &'static [u8] {
        match self {
            Self::CRF_OK => b"CRF_OK\0",
            Self::CRF_ERR_NULL_POINTER => b"CRF_ERR_NULL_POINTER\0",
            Self::CRF_ERR_MISALIGNED_POINTER => b"CRF_ERR_MISALIGNED_POINTER\0",
            Self::CRF_ERR_INVALID_HANDLE => b"CRF_ERR_INVALID_HANDLE\0",
            Self::CRF_ERR_INVALID_PARAMETER => b"CRF_ERR_INVALID_PARAMETER\0",
            Self::CRF_ERR_INVALID_ARGUMENT => b"CRF_ERR_INVALID_ARGUMENT\0",
            Self::CRF_ERR_NON_FINITE => b"CRF_ERR_NON_FINITE\0",
            Self::CRF_ERR_NOT_SAMPLED => b"CRF_ERR_NOT_SAMPLED\0",
            Self::CRF_ERR_BUFFER_TOO_SMALL => b"CRF_ERR_BUFFER_TOO_SMALL\0",
            Self::CRF_ERR_BAD_STATE => b"CRF_ERR_BAD_STATE\0",
            Self::CRF_ERR_DIVERGED => b"CRF_ERR_DIVERGED\0",
            Self::CRF_ERR_PANIC => b"CRF_ERR_PANIC\0",
        }
    }

    /// The constant's name without the terminating NUL.
    pub fn name(self) -> &'static str {
        let bytes = self.c_name();
        std::str::from_utf8(&bytes[..bytes.len() - 1]).expect("ASCII names")
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Self::all().into_iter().find(|s| *s as i32 == code)
    }
}

/// The name of a status code (`"CRF_ERR_NULL_POINTER"`), or `"CRF_UNKNOWN_STATUS"` for a number
/// that is not one. Takes the code as a plain integer so any value is safe to pass.
///
/// # Safety
/// Always safe to call, from any thread. The returned string is static; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_status_name(code: i32) -> *const c_char {
    let name = CrfStatus::from_code(code).map_or(&b"CRF_UNKNOWN_STATUS\0"[..], CrfStatus::c_name);
    name.as_ptr().cast()
}
