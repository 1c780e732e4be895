//! A whole trajectory into the caller's buffer: every signal of `crf simulate --out` at every
//! sample, as doubles, so a binding gets arrays from one call instead of one call per sample.
//! Runs a whole scenario and allocates; keep it out of a real-time loop.

use std::ffi::c_char;

use super::campaign::{invalid, scenario_in, text_out};
use super::ffi::{self, entry, fail};
use super::status::CrfStatus;
use crate::sim::{self, csv};

/// Signals per sample that `crf_simulate` writes: the columns of `crf simulate --out`.
///
/// # Safety
/// Always safe to call, from any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_simulate_columns() -> usize {
    csv::N_COLUMNS
}

/// Writes the name of column `index` (`"time"`, `"theta"`, … as in the CSV header),
/// NUL-terminated; `*written` as for `crf_campaign_scenario`. An index past the last returns
/// `CRF_ERR_INVALID_ARGUMENT`.
///
/// # Safety
/// `buf` must be NULL or point to `capacity` writable bytes; `written` must be NULL or point to
/// a writable, aligned `size_t`. Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_simulate_column(
    index: usize,
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    entry(|| {
        let Some(name) = csv::COLUMNS.get(index) else {
            return Err(fail(
                CrfStatus::CRF_ERR_INVALID_ARGUMENT,
                format_args!(
                    "index = {index}: there are {} columns (0 to {})",
                    csv::N_COLUMNS,
                    csv::N_COLUMNS - 1
                ),
            ));
        };
        unsafe { text_out(name, buf, capacity, written) }
    })
}

/// Runs one scenario (TOML text, as `crf scenario` prints; `algorithm` as for
/// `crf_run_scenario`) and writes every sample's signals to `out`, row-major:
/// `crf_simulate_columns()` doubles per sample, in the CSV's column order, the very values
/// `crf simulate --out` prints. `*rows` receives the number of samples written.
///
/// The buffer must hold the whole run: if `capacity` (in doubles) is smaller, nothing runs,
/// `*rows` receives the samples the run has and the call returns `CRF_ERR_BUFFER_TOO_SMALL`
/// (`out` may be NULL when `capacity` is 0, to ask). A run that turns non-finite stops at that
/// sample, as `crf simulate` does, and writes fewer rows. A scenario that does not parse or
/// validate returns `CRF_ERR_INVALID_PARAMETER`.
///
/// # Safety
/// `scenario` must be NULL or a NUL-terminated string; `out` must be NULL or point to
/// `capacity` writable, aligned doubles; `rows` must point to a writable, aligned `size_t`.
/// Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_simulate(
    scenario: *const c_char,
    algorithm: i32,
    out: *mut f64,
    capacity: usize,
    rows: *mut usize,
) -> CrfStatus {
    entry(|| {
        let s = unsafe { scenario_in(scenario, algorithm) }?;
        ffi::check_ptr(rows, "rows")?;
        s.validate().map_err(|e| invalid(&e))?;
        let samples = s.steps().count();
        unsafe { rows.write(samples) };
        let needed = samples.saturating_mul(csv::N_COLUMNS);
        if capacity < needed {
            return Err(fail(
                CrfStatus::CRF_ERR_BUFFER_TOO_SMALL,
                format_args!(
                    "the run has {samples} samples of {} signals, {needed} doubles; the buffer holds {capacity}",
                    csv::N_COLUMNS
                ),
            ));
        }
        ffi::check_ptr(out, "out")?;
        // SAFETY: the caller gives `capacity` ≥ `needed` writable doubles at `out`.
        let buf = unsafe { std::slice::from_raw_parts_mut(out, needed) };
        let mut written = 0;
        sim::run(&s, |row| {
            buf[written * csv::N_COLUMNS..][..csv::N_COLUMNS].copy_from_slice(&csv::values(row));
            written += 1;
        })
        .map_err(|e| invalid(&e))?;
        unsafe { rows.write(written) };
        Ok(())
    })
}
