//! Library and API versions.

use core::ffi::c_char;

/// Version of the C API this header describes; bumped on every incompatible change of a
/// function, struct or constant. Compare with `crf_api_version()` at start-up.
pub const CRF_API_VERSION: u32 = 3;

const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), "\0");

/// The library's version, `"major.minor.patch"`.
///
/// # Safety
/// Always safe to call, from any thread. The string is static; do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_version() -> *const c_char {
    VERSION.as_ptr().cast()
}

/// The `CRF_API_VERSION` the library was built with; differs from the header's constant if the
/// program was compiled against another version of `crf.h`.
///
/// # Safety
/// Always safe to call, from any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_api_version() -> u32 {
    CRF_API_VERSION
}
