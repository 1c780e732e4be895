//! `crf_simulate`, the whole trajectory in one call: every value is the one `crf simulate
//! --out` prints (parsed back from the CSV text, bit for bit), the buffer-size protocol works,
//! and bad arguments return a status with the reason.

use std::ffi::{CStr, CString};

use crf::capi::*;
use crf::control::Algorithm;
use crf::sim::{self, Scenario, csv};

fn last_error() -> String {
    unsafe { CStr::from_ptr(crf_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

fn scenario(t_end: f64, algorithm: Algorithm) -> (Scenario, CString) {
    let mut s = Scenario {
        t_end,
        ..Default::default()
    };
    s.controller.algorithm = algorithm;
    let text = CString::new(s.to_toml()).unwrap();
    (s, text)
}

/// What `crf simulate --out` writes, parsed back.
fn csv_values(s: &Scenario) -> Vec<f64> {
    let mut text = Vec::new();
    csv::write_header(&mut text).unwrap();
    sim::run(s, |row| csv::write_row(&mut text, row).unwrap()).unwrap();
    let text = String::from_utf8(text).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), csv::COLUMNS.join(","));
    lines
        .flat_map(|l| {
            l.split(',')
                .map(|x| x.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn the_trajectory_is_the_csv_bit_for_bit() {
    for algorithm in [Algorithm::Aftc, Algorithm::Pid, Algorithm::Afftc] {
        let (s, text) = scenario(1.5, algorithm);
        let columns = unsafe { crf_simulate_columns() };
        assert_eq!(columns, csv::COLUMNS.len());
        let mut rows = 0usize;
        // Asking: capacity 0 and no buffer.
        let status = unsafe { crf_simulate(text.as_ptr(), 0, std::ptr::null_mut(), 0, &mut rows) };
        assert_eq!(
            status,
            CrfStatus::CRF_ERR_BUFFER_TOO_SMALL,
            "{}",
            last_error()
        );
        assert_eq!(rows, 1501);
        let mut out = vec![f64::NAN; rows * columns];
        let status =
            unsafe { crf_simulate(text.as_ptr(), 0, out.as_mut_ptr(), out.len(), &mut rows) };
        assert_eq!(status, CrfStatus::CRF_OK, "{}", last_error());
        assert_eq!(rows, 1501);
        let native = csv_values(&s);
        assert_eq!(native.len(), out.len());
        let differ = native
            .iter()
            .zip(&out)
            .filter(|(a, b)| a.to_bits() != b.to_bits())
            .count();
        assert_eq!(
            differ, 0,
            "{algorithm:?}: {differ} values differ from the CSV"
        );
    }
}

#[test]
fn the_algorithm_argument_replaces_the_scenarios() {
    let (_, text) = scenario(0.2, Algorithm::Aftc);
    let (pid, _) = scenario(0.2, Algorithm::Pid);
    let n = 201 * csv::COLUMNS.len();
    let mut out = vec![0.0; n];
    let mut rows = 0;
    let a = Algorithm::Pid as i32;
    let status = unsafe { crf_simulate(text.as_ptr(), a, out.as_mut_ptr(), n, &mut rows) };
    assert_eq!(status, CrfStatus::CRF_OK, "{}", last_error());
    assert!(
        out.iter()
            .zip(csv_values(&pid))
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
}

#[test]
fn bad_arguments_are_refused_with_the_reason() {
    let (_, text) = scenario(0.1, Algorithm::Aftc);
    let mut rows = 0;
    let mut out = vec![0.0; 101 * csv::COLUMNS.len()];
    let len = out.len();
    unsafe {
        let s = crf_simulate(text.as_ptr(), 0, out.as_mut_ptr(), len - 1, &mut rows);
        assert_eq!(s, CrfStatus::CRF_ERR_BUFFER_TOO_SMALL);
        assert_eq!(rows, 101);
        assert!(last_error().contains("101 samples"), "{}", last_error());
        let s = crf_simulate(
            text.as_ptr(),
            0,
            out.as_mut_ptr(),
            len,
            std::ptr::null_mut(),
        );
        assert_eq!(s, CrfStatus::CRF_ERR_NULL_POINTER);
        assert_eq!(last_error(), "rows is NULL");
        let s = crf_simulate(text.as_ptr(), 9, out.as_mut_ptr(), len, &mut rows);
        assert_eq!(s, CrfStatus::CRF_ERR_INVALID_ARGUMENT);
        let bad = CString::new("t_end = nan\n").unwrap();
        let s = crf_simulate(bad.as_ptr(), 0, out.as_mut_ptr(), len, &mut rows);
        assert_eq!(s, CrfStatus::CRF_ERR_INVALID_PARAMETER, "{}", last_error());
        assert!(last_error().contains("t_end"), "{}", last_error());
        let mut name = [0 as std::ffi::c_char; 16];
        let mut written = 0;
        let s = crf_simulate_column(1, name.as_mut_ptr(), 16, &mut written);
        assert_eq!(s, CrfStatus::CRF_OK);
        assert_eq!(CStr::from_ptr(name.as_ptr()).to_str().unwrap(), "theta");
        let past = csv::COLUMNS.len();
        let s = crf_simulate_column(past, name.as_mut_ptr(), 16, &mut written);
        assert_eq!(s, CrfStatus::CRF_ERR_INVALID_ARGUMENT);
        assert!(last_error().contains("columns"), "{}", last_error());
    }
}
