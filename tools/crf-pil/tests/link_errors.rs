//! The PIL link's failure detection, end to end under qemu-system-arm: a corrupted or skipped
//! frame and a START frame of the wrong size are reported by the firmware, a corrupted or lost
//! reply is caught by the host, and in each case crf-pil says so and exits with status 1. A clean run of the same length passes, so
//! the failures come from the forced damage and nothing else.
//!
//! The firmware is $CRF_PIL_FIRMWARE, or the Cortex-M7 build of `scripts/pil.sh firmware
//! cortex-m7` (the library, the firmware; installs the toolchain when missing and root).

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn firmware() -> &'static PathBuf {
    static ELF: OnceLock<PathBuf> = OnceLock::new();
    ELF.get_or_init(|| {
        if let Some(p) = std::env::var_os("CRF_PIL_FIRMWARE") {
            return PathBuf::from(p);
        }
        let out = Command::new(root().join("scripts/pil.sh"))
            .args(["firmware", "cortex-m7"])
            .current_dir(root())
            .output()
            .expect("run scripts/pil.sh");
        assert!(
            out.status.success(),
            "scripts/pil.sh firmware cortex-m7 failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        root().join(String::from_utf8(out.stdout).unwrap().trim())
    })
}

/// A 20 ms AFTC run (21 samples) with `extra` options; replies wait at most `timeout` s.
fn crf_pil_waiting(timeout: &str, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_crf-pil"))
        .arg("--firmware")
        .arg(firmware())
        .args([
            "--law",
            "aftc",
            "--t-end",
            "0.02",
            "--reply-timeout",
            timeout,
        ])
        .args(extra)
        .output()
        .expect("run crf-pil")
}

fn crf_pil(extra: &[&str]) -> Output {
    crf_pil_waiting("10", extra)
}

/// Fails unless crf-pil exited with 1, printed no case line and its stderr names `want`.
fn assert_reported(out: &Output, want: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(1),
        "stdout: {stdout}\nstderr: {stderr}"
    );
    assert!(
        stdout.is_empty(),
        "a damaged run printed a result: {stdout}"
    );
    assert!(stderr.contains(want), "stderr lacks {want:?}: {stderr}");
}

#[test]
fn a_clean_run_passes() {
    let out = crf_pil(&[]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "stdout: {stdout}\nstderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.starts_with("PIL aftc paper: max |Δe1| = ")
            && stdout.ends_with(" rad over 21 samples\n"),
        "{stdout}"
    );
}

#[test]
fn a_corrupted_frame_is_reported_by_the_firmware() {
    assert_reported(
        &crf_pil(&["--corrupt", "10"]),
        "firmware reports CRC mismatch (corrupted frame) (code 3): expected seq 10, received seq 10",
    );
}

#[test]
fn a_skipped_frame_is_reported_by_the_firmware() {
    assert_reported(
        &crf_pil(&["--skip", "10"]),
        "firmware reports sequence gap (missing frame) (code 4): expected seq 10, received seq 11",
    );
}

#[test]
fn a_corrupted_reply_is_caught_by_the_host() {
    assert_reported(
        &crf_pil(&["--corrupt-reply", "10"]),
        "reply to sample 10: reply CRC-32 mismatch",
    );
}

#[test]
fn a_lost_reply_is_caught_by_the_host() {
    assert_reported(
        &crf_pil_waiting("2", &["--drop-reply", "10"]),
        "no reply to sample 10 within 2.0 s: reply missing",
    );
}

#[test]
fn parameters_of_the_wrong_size_are_refused_by_the_firmware() {
    assert_reported(
        &crf_pil(&["--start-extra", "8"]),
        "firmware reports parameter struct size mismatch (code 6)",
    );
}
