//! `libcrf_controller.a`: the controller functions of `include/crf.h` (`crf_controller_*`,
//! `crf_last_error`, `crf_status_name`, `crf_version`, the enumeration tables) for
//! microcontrollers, from the crf core built without std and without a heap. Handles come from
//! a fixed pool; the library is used from one execution context (docs/embedded.md).

#![no_std]

// The exported C functions are crf's own; naming the module links them into the archive.
pub use crf::capi::*;

/// A panic is a bug in the library (the C API refuses bad input with a status before the core
/// sees it). There is no unwinding on the target, so it traps: the firmware's HardFault handler
/// decides what a safe state is (actuators off).
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        #[cfg(target_arch = "arm")]
        // SAFETY: `udf` only raises the UsageFault/HardFault exception.
        unsafe {
            core::arch::asm!("udf #0")
        };
    }
}
