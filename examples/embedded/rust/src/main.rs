//! The paper scenario's closed loop on a Cortex-M7: crf's plant and AFTC controller at T = 1 ms
//! with a zero-order hold, in `crf::sim::run`'s order (sample at t_k, step the plant over the
//! period, advance the controller, t_{k+1} = t_k + T). Output over semihosting, every float as
//! its IEEE 754 bits in hex so the host compares bits, not decimal renderings:
//!
//! ```text
//! sample <k> <t> <e1[0]> <e1[1]>                      every PRINT_EVERY samples and the last
//! summary samples=<n> outside_bounds=<n> max_abs_e1=<b0>,<b1> stack_bytes=<n> stack_total=<n>
//! ```
//!
//! Exits through semihosting: status 0 after the summary, 1 on a rejected parameter set, a
//! non-finite signal, e₁(0) outside the funnel, or a panic.

#![no_std]
#![no_main]

use core::panic::PanicInfo;

use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hprintln};
use crf::control::{Algorithm, ControlUnit, ControllerParams};
use crf::robot::{Plant, PlantParams};

/// Full periods of T = 1 ms: samples t_0 … t_STEPS, the last one not followed by a step, as
/// `crf::sim::Scenario::steps` gives for t_end = STEPS · T. `CRF_FIRMWARE_STEPS` at build time
/// overrides.
const STEPS: u32 = env_u32(option_env!("CRF_FIRMWARE_STEPS"), 2000);
/// One `sample` line per this many samples (`CRF_FIRMWARE_PRINT_EVERY` overrides).
const PRINT_EVERY: u32 = env_u32(option_env!("CRF_FIRMWARE_PRINT_EVERY"), 10);
/// The paper's sampling period, as `crf::sim::Scenario::default()` has it.
const T: f64 = 1e-3;

/// A decimal build-time setting, or `default` when unset; a malformed one fails the build.
const fn env_u32(value: Option<&str>, default: u32) -> u32 {
    let Some(s) = value else { return default };
    let b = s.as_bytes();
    assert!(!b.is_empty(), "empty number in a CRF_FIRMWARE_* setting");
    let mut n: u32 = 0;
    let mut i = 0;
    while i < b.len() {
        assert!(b[i].is_ascii_digit(), "CRF_FIRMWARE_* settings are decimal");
        n = n * 10 + (b[i] - b'0') as u32;
        i += 1;
    }
    assert!(n > 0, "CRF_FIRMWARE_* settings are positive");
    n
}

#[entry]
fn main() -> ! {
    match run() {
        Ok(()) => exit(true),
        Err(()) => exit(false),
    }
}

/// The closed loop; `Err` after printing why.
fn run() -> Result<(), ()> {
    // The paper scenario's parameters are the defaults (crf::sim::Scenario::default() is
    // built from the same two), with the law named as the host run names it.
    let controller = ControllerParams {
        algorithm: Algorithm::Aftc,
        ..ControllerParams::default()
    };
    let mut plant = Plant::new(PlantParams::default()).map_err(|e| {
        hprintln!("error: plant: {}", e);
    })?;
    let mut control = ControlUnit::new(&controller).map_err(|e| {
        hprintln!("error: controller: {}", e);
    })?;
    let mut t = 0.0f64;
    let mut max_abs_e1 = [0.0f64; 2];
    let mut samples = 0u32;
    for k in 0..=STEPS {
        let (q, q_dot) = (plant.q(), plant.q_dot());
        let u = control.sample(t, &q, &q_dot);
        let s = control.signals();
        let e1 = [s.e1[0], s.e1[1]];
        if k % PRINT_EVERY == 0 || k == STEPS {
            hprintln!(
                "sample {} {:016x} {:016x} {:016x}",
                k,
                t.to_bits(),
                e1[0].to_bits(),
                e1[1].to_bits()
            );
        }
        // Scenario::validate's check, which the runner makes before the first sample: the
        // barrier is undefined unless e₁(0) is strictly inside the funnel.
        if k == 0 && !s.bound_ok {
            hprintln!("error: e1(0) lies outside the bounds (k_b(0), k_c(0))");
            return Err(());
        }
        // Where the runner's summary stops the run.
        if !(e1[0].is_finite() && e1[1].is_finite() && u[0].is_finite() && u[1].is_finite()) {
            hprintln!("error: non-finite signal at sample {}", k);
            return Err(());
        }
        samples += 1;
        for (m, e) in max_abs_e1.iter_mut().zip(e1) {
            *m = m.max(e.abs());
        }
        if k < STEPS {
            plant.step(t, T, u);
            control.advance(T).map_err(|_| {
                hprintln!("error: advance without a sample");
            })?;
            t += T;
        }
    }
    let (used, total) = stack_use();
    hprintln!(
        "summary samples={} outside_bounds={} max_abs_e1={:016x},{:016x} stack_bytes={} stack_total={}",
        samples,
        control.counters().outside_bounds,
        max_abs_e1[0].to_bits(),
        max_abs_e1[1].to_bits(),
        used,
        total
    );
    Ok(())
}

/// (high-water mark, size) of the stack in bytes. cortex-m-rt's `paint-stack` filled it with
/// `STACK_PAINT_VALUE` in the reset handler, before main; the deepest word no longer holding
/// the paint is as far as the stack ever reached (a word written with the paint value itself
/// would be missed, an undercount of at most the words below it that were not written).
fn stack_use() -> (usize, usize) {
    unsafe extern "C" {
        // The linker script's bounds of the stack: lowest address and initial SP.
        static _stack_end: u32;
        static _stack_start: u32;
    }
    let bottom = &raw const _stack_end as usize;
    let top = &raw const _stack_start as usize;
    let mut a = bottom;
    // SAFETY: [bottom, top) is RAM the linker script gives the stack; reading it is harmless.
    while a < top
        && unsafe { core::ptr::read_volatile(a as *const u32) } == cortex_m_rt::STACK_PAINT_VALUE
    {
        a += 4;
    }
    (top - a, top - bottom)
}

fn exit(success: bool) -> ! {
    debug::exit(if success {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // Without a debugger attached semihosting's exit returns; park the core.
    loop {
        cortex_m::asm::wfi();
    }
}

#[panic_handler]
fn panic(info: &PanicInfo) -> ! {
    hprintln!("panic: {}", info);
    exit(false)
}
