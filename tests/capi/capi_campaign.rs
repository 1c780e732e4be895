//! The campaign entry points of the C API (what one Dask task calls): the row of scenario k is
//! byte for byte the row `crf campaign` writes, the scenario text re-runs to the same results,
//! and bad arguments return a status with the reason in `crf_last_error`.

use std::ffi::{CStr, CString, c_char};

use crf::capi::*;
use crf::control::Algorithm;
use crf::sim::campaign::{self, Config, report};

fn last_error() -> String {
    unsafe { CStr::from_ptr(crf_last_error()) }
        .to_str()
        .unwrap()
        .to_string()
}

/// Calls `f(buf, capacity, written)` with a buffer of `capacity` bytes; the text or the status.
fn text(
    capacity: usize,
    f: impl Fn(*mut c_char, usize, *mut usize) -> CrfStatus,
) -> Result<String, (CrfStatus, usize)> {
    let mut buf = vec![0x55 as c_char; capacity.max(1)];
    let mut written = 0usize;
    let s = f(buf.as_mut_ptr(), capacity, &mut written);
    if s != CrfStatus::CRF_OK {
        return Err((s, written));
    }
    assert_eq!(buf[written - 1], 0, "NUL-terminated at written - 1");
    let t = unsafe { CStr::from_ptr(buf.as_ptr()) };
    Ok(t.to_str().unwrap().to_string())
}

const AFTC: i32 = Algorithm::Aftc as i32;
const PID: i32 = Algorithm::Pid as i32;

#[test]
fn a_row_from_the_c_api_is_the_campaign_row() {
    let config = Config {
        n: 3,
        seed: 77,
        t_end: 2.0,
        algorithms: vec![Algorithm::Aftc, Algorithm::Pid],
    };
    let native = report::records_csv(&campaign::run_campaign(&config, 2).unwrap());
    let mut from_c = text(4096, |b, c, w| unsafe { crf_campaign_header(b, c, w) }).unwrap();
    for k in 0..3 {
        for a in [AFTC, PID] {
            from_c += &text(4096, |b, c, w| unsafe {
                crf_campaign_row(77, k, 2.0, a, b, c, w)
            })
            .unwrap();
        }
    }
    assert_eq!(from_c, native);
}

#[test]
fn the_scenario_text_reruns_to_the_rows_results() {
    let toml = text(1 << 16, |b, c, w| unsafe {
        crf_campaign_scenario(5, 2, 3.0, PID, b, c, w)
    })
    .unwrap();
    assert!(toml.contains("campaign seed 5 scenario 2"), "{toml}");
    let row = text(4096, |b, c, w| unsafe {
        crf_campaign_row(5, 2, 3.0, PID, b, c, w)
    })
    .unwrap();
    let scenario = CString::new(toml).unwrap();
    // 0 keeps the scenario's controller (PID); AFTC replaces it and changes the numbers.
    let summary = |a| {
        text(1 << 16, |b, c, w| unsafe {
            crf_run_scenario(scenario.as_ptr(), a, b, c, w)
        })
        .unwrap()
        .parse::<toml::Table>()
        .unwrap()
    };
    let header = report::CSV_HEADER.trim_end();
    let field = |name: &str| {
        let i = header.split(',').position(|h| h == name).unwrap();
        row.trim_end()
            .split(',')
            .nth(i)
            .unwrap()
            .parse::<f64>()
            .unwrap()
    };
    let pid = summary(0);
    let r = pid["results"].as_table().unwrap();
    assert_eq!(r["rmse_theta"].as_float().unwrap(), field("rmse_theta"));
    assert_eq!(r["rmse_phi"].as_float().unwrap(), field("rmse_phi"));
    let aftc = summary(AFTC);
    assert_ne!(
        aftc["results"]["rmse_theta"].as_float().unwrap(),
        field("rmse_theta")
    );
}

#[test]
fn a_failing_scenario_is_an_ok_call_with_the_reason_in_its_row() {
    let row = text(4096, |b, c, w| unsafe {
        crf_campaign_row(5, 0, -1.0, AFTC, b, c, w)
    })
    .unwrap();
    assert!(
        row.contains(",false,") && row.trim_end().ends_with("must be > 0"),
        "{row}"
    );
}

#[test]
fn bad_arguments_return_a_status_and_say_why() {
    // Too small: the status, the bytes needed (text + NUL), and nothing else changes.
    let header_len = report::CSV_HEADER.len();
    assert_eq!(
        text(10, |b, c, w| unsafe { crf_campaign_header(b, c, w) }),
        Err((CrfStatus::CRF_ERR_BUFFER_TOO_SMALL, header_len + 1))
    );
    assert!(last_error().contains(&format!("needs {} bytes", header_len + 1)));
    assert_eq!(
        text(header_len + 1, |b, c, w| unsafe {
            crf_campaign_header(b, c, w)
        })
        .unwrap(),
        *report::CSV_HEADER
    );
    let s = unsafe { crf_campaign_header(std::ptr::null_mut(), 10, std::ptr::null_mut()) };
    assert_eq!(
        (s, last_error().as_str()),
        (CrfStatus::CRF_ERR_NULL_POINTER, "buf is NULL")
    );
    assert_eq!(
        text(4096, |b, c, w| unsafe {
            crf_campaign_row(1, 0, 2.0, 7, b, c, w)
        }),
        Err((CrfStatus::CRF_ERR_INVALID_ARGUMENT, 0))
    );
    assert!(
        last_error().starts_with("algorithm = 7"),
        "{}",
        last_error()
    );
    assert_eq!(
        text(4096, |b, c, w| unsafe {
            crf_campaign_row(1, 0, f64::NAN, AFTC, b, c, w)
        }),
        Err((CrfStatus::CRF_ERR_NON_FINITE, 0))
    );
    assert!(last_error().starts_with("t_end = NaN"), "{}", last_error());
    let bad = CString::new("t_end = \"soon\"").unwrap();
    assert_eq!(
        text(4096, |b, c, w| unsafe {
            crf_run_scenario(bad.as_ptr(), 0, b, c, w)
        }),
        Err((CrfStatus::CRF_ERR_INVALID_PARAMETER, 0))
    );
    assert!(last_error().contains("t_end"), "{}", last_error());
    let s = unsafe {
        crf_run_scenario(
            std::ptr::null(),
            0,
            [0; 8].as_mut_ptr(),
            8,
            std::ptr::null_mut(),
        )
    };
    assert_eq!(
        (s, last_error().as_str()),
        (CrfStatus::CRF_ERR_NULL_POINTER, "scenario is NULL")
    );
    let missing = CString::new("/nonexistent/campaign.csv").unwrap();
    let s = unsafe { crf_campaign_report(missing.as_ptr(), 1, 60.0) };
    assert_eq!(s, CrfStatus::CRF_ERR_INVALID_ARGUMENT);
    assert!(
        last_error().starts_with("/nonexistent/campaign.csv: "),
        "{}",
        last_error()
    );
}
