//! Campaign entry points: the calls one task of a distributed campaign makes (draw scenario k of
//! a seed, run it, return its `campaign.csv` row), and the report built from the finished file,
//! so that the library is all a worker needs. These allocate and run whole scenarios; keep them
//! out of a real-time loop.
//!
//! Text comes back NUL-terminated in the caller's buffer. `*written` (when not NULL) receives
//! the bytes the text needs including its NUL, also when the buffer is too small
//! (`CRF_ERR_BUFFER_TOO_SMALL`), so a second call with that capacity succeeds.

use std::ffi::{CStr, c_char};
use std::path::Path;

use super::ffi::{self, Result, entry, fail};
use super::status::CrfStatus;
use crate::control::Algorithm;
use crate::sim::campaign::{self, Config, Draw, output, report};
use crate::sim::{self, Scenario};

pub(super) unsafe fn text_out(
    text: &str,
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> Result<()> {
    ffi::check_ptr(buf, "buf")?;
    ffi::check_optional(written, "written")?;
    let needed = text.len() + 1;
    unsafe { ffi::write(written, needed) };
    if needed > capacity {
        return Err(fail(
            CrfStatus::CRF_ERR_BUFFER_TOO_SMALL,
            format_args!("the text needs {needed} bytes, the buffer holds {capacity}"),
        ));
    }
    unsafe {
        std::ptr::copy_nonoverlapping(text.as_ptr(), buf.cast::<u8>(), text.len());
        buf.add(text.len()).write(0);
    }
    Ok(())
}

pub(super) unsafe fn text_in<'a>(p: *const c_char, name: &str) -> Result<&'a str> {
    ffi::check_ptr(p, name)?;
    unsafe { CStr::from_ptr(p) }.to_str().map_err(|e| {
        fail(
            CrfStatus::CRF_ERR_INVALID_ARGUMENT,
            format_args!("{name} is not UTF-8: {e}"),
        )
    })
}

fn algorithm(a: i32) -> Result<Algorithm> {
    Algorithm::from_value(a).ok_or_else(|| {
        fail(
            CrfStatus::CRF_ERR_INVALID_ARGUMENT,
            format_args!("algorithm = {a}: must be CRF_ALGORITHM_AFTC, _PID or _AFFTC (1, 2, 3)"),
        )
    })
}

fn config(seed: u64, t_end: f64, a: Algorithm) -> Result<Config> {
    ffi::finite(t_end, "t_end")?;
    Ok(Config {
        n: 0,
        seed,
        t_end,
        algorithms: vec![a],
    })
}

/// Writes scenario `index` of the campaign with `seed`, for runs of `t_end` seconds and
/// controller `algorithm` (a `CrfAlgorithm`), as TOML: the file `crf campaign --only` writes,
/// for `crf simulate --scenario` or `crf_run_scenario`. The draw is that of `crf campaign`
/// (scenario k's own xoshiro256** stream seeded from seed and k).
///
/// # Safety
/// `buf` must be NULL or point to `capacity` writable bytes; `written` must be NULL or point to
/// a writable, aligned `size_t`. Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_campaign_scenario(
    seed: u64,
    index: u64,
    t_end: f64,
    algorithm: i32,
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    entry(|| {
        let a = self::algorithm(algorithm)?;
        ffi::finite(t_end, "t_end")?;
        let toml = Draw::new(seed, index, t_end)
            .scenario(seed, t_end, a)
            .to_toml();
        unsafe { text_out(&toml, buf, capacity, written) }
    })
}

/// Runs one scenario (TOML text, as `crf scenario` prints) to its end and writes its summary
/// (TOML, as `crf simulate` prints). `algorithm` 0 keeps the scenario's controller, a
/// `CrfAlgorithm` replaces it. A scenario that does not parse or validate returns
/// `CRF_ERR_INVALID_PARAMETER` with the field and value in the message.
///
/// # Safety
/// `scenario` must be NULL or a NUL-terminated string; `buf`, `written` as for
/// `crf_campaign_scenario`. Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_run_scenario(
    scenario: *const c_char,
    algorithm: i32,
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    entry(|| {
        let s = unsafe { scenario_in(scenario, algorithm) }?;
        ffi::check_ptr(buf, "buf")?;
        let summary = sim::run(&s, |_| {}).map_err(|e| invalid(&e))?;
        unsafe { text_out(&summary.to_toml(), buf, capacity, written) }
    })
}

pub(super) fn invalid(e: &dyn std::fmt::Display) -> super::ffi::Error {
    fail(CrfStatus::CRF_ERR_INVALID_PARAMETER, format_args!("{e}"))
}

/// The scenario of a TOML text with `algorithm` 0 (its own controller) or a `CrfAlgorithm`.
///
/// # Safety
/// `scenario` must be NULL or a NUL-terminated string.
pub(super) unsafe fn scenario_in(scenario: *const c_char, algorithm: i32) -> Result<Scenario> {
    let text = unsafe { text_in(scenario, "scenario") }?;
    let a = if algorithm == 0 {
        None
    } else {
        Some(self::algorithm(algorithm)?)
    };
    let mut s = Scenario::from_toml(text).map_err(|e| invalid(&e))?;
    if let Some(a) = a {
        s.controller.algorithm = a;
    }
    Ok(s)
}

/// Runs scenario `index` of the campaign with `seed` (runs of `t_end` seconds) with controller
/// `algorithm` and writes its line of `campaign.csv`, newline included, byte for byte the line
/// `crf campaign` writes. A scenario that fails inside the library (an error, or a caught panic)
/// still returns `CRF_OK`: its row has empty result columns and the reason in `error`.
///
/// # Safety
/// `buf`, `written` as for `crf_campaign_scenario`. Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_campaign_row(
    seed: u64,
    index: u64,
    t_end: f64,
    algorithm: i32,
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    entry(|| {
        let a = self::algorithm(algorithm)?;
        let config = config(seed, t_end, a)?;
        ffi::check_ptr(buf, "buf")?;
        let row = report::record_row(&campaign::record(&config, index, a));
        unsafe { text_out(&row, buf, capacity, written) }
    })
}

/// Writes the header line of `campaign.csv`, newline included.
///
/// # Safety
/// `buf`, `written` as for `crf_campaign_scenario`. Any thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_campaign_header(
    buf: *mut c_char,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    entry(|| unsafe { text_out(&report::CSV_HEADER, buf, capacity, written) })
}

/// Builds `summary.csv`, `summary.md` and `failures/` beside the finished `campaign.csv` at
/// `csv_path` (the campaign with `seed` and runs of `t_end` seconds): `crf campaign report`.
/// A file that cannot be read, belongs to another seed or duration, or lacks rows returns
/// `CRF_ERR_INVALID_ARGUMENT` with the path and the line in the message.
///
/// # Safety
/// `csv_path` must be NULL or a NUL-terminated string. Any thread; not two reports into one
/// directory at once.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_campaign_report(
    csv_path: *const c_char,
    seed: u64,
    t_end: f64,
) -> CrfStatus {
    entry(|| {
        let path = unsafe { text_in(csv_path, "csv_path") }?;
        ffi::finite(t_end, "t_end")?;
        output::report_file(Path::new(path), seed, t_end)
            .map(|_| ())
            .map_err(|e| fail(CrfStatus::CRF_ERR_INVALID_ARGUMENT, format_args!("{e}")))
    })
}
