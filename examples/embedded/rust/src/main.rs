#![no_std]
#![no_main]

use core::panic::PanicInfo;

// Linked for its critical-section implementation, which semihosting output takes.
use cortex_m as _;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};

#[entry]
fn main() -> ! {
    let mut x = 0.5f64;
    for k in 0..2001u32 {
        x = x + 1e-3 * (1.0 - x * x);
        if k % 100 == 0 {
            hprintln!("s {} {:016x}", k, x.to_bits());
        }
    }
    hprintln!("stack {}", stack_used());
    debug::exit(debug::EXIT_SUCCESS);
    loop {}
}

fn stack_used() -> usize {
    unsafe extern "C" {
        static _stack_end: u32;
        static _stack_start: u32;
    }
    let bottom = &raw const _stack_end as usize;
    let top = &raw const _stack_start as usize;
    let mut a = bottom;
    while a < top && unsafe { core::ptr::read_volatile(a as *const u32) } == cortex_m_rt::STACK_PAINT_VALUE {
        a += 4;
    }
    top - a
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    debug::exit(debug::EXIT_FAILURE);
    loop {}
}
