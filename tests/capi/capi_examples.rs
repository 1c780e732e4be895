//! examples/c/closed_loop.c and examples/cpp/closed_loop.cpp, compiled with warnings as errors
//! against include/crf.h and the libcrf.so of this build (target/<profile>/deps/), run the
//! paper scenario through the C API and must reproduce `crf::sim::run(&Scenario::default())`.
//! Also: the latency harness examples/c/sample_timing.c builds and runs, and the shared library
//! exports exactly the functions the header declares.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use crf::sim::{self, Results, Scenario};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("{cmd:?}: {e}"));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{cmd:?} failed:\n{stderr}");
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// target/<profile>/deps/, the folder of this test binary, where cargo wrote the libcrf.so of
/// the crate under test: `crate-type = ["cdylib", "rlib"]` makes the one rustc run that gives
/// this binary its rlib write the cdylib beside it, with the same profile and features. Not a
/// nested `cargo build --lib`: it resolves the dependencies' features without the
/// dev-dependencies, so it would rebuild syn, serde and crf inside the test run, and its
/// libcrf.rlib (a cdylib's files carry no hash) would replace the one cargo test built.
fn library_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let exe = std::env::current_exe().unwrap();
        let deps = exe.parent().unwrap().to_path_buf();
        let lib = deps.join("libcrf.so");
        assert!(
            lib.exists(),
            "cargo did not write {} beside the test binary",
            lib.display()
        );
        deps
    })
}

/// Compiles one example with warnings as errors and links it to libcrf.so with an rpath.
fn build_example(
    compiler_var: &str,
    default: &str,
    std: &str,
    source: &str,
    name: &str,
) -> PathBuf {
    let lib = library_dir();
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("capi_examples");
    std::fs::create_dir_all(&out_dir).unwrap();
    let exe = out_dir.join(name);
    let compiler = std::env::var(compiler_var).unwrap_or_else(|_| default.into());
    run(Command::new(compiler)
        .args([std, "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-I"])
        .arg(root().join("include"))
        .arg(root().join(source))
        .arg("-L")
        .arg(lib)
        .arg("-lcrf")
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-lm")
        .arg("-o")
        .arg(&exe));
    exe
}

/// The `key = value` lines an example prints.
fn run_example(exe: &Path) -> BTreeMap<String, String> {
    run(&mut Command::new(exe))
        .lines()
        .filter_map(|l| l.split_once(" = "))
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn reference() -> &'static Results {
    static RESULTS: OnceLock<Results> = OnceLock::new();
    RESULTS.get_or_init(|| sim::run(&Scenario::default(), |_| {}).unwrap().results)
}

fn assert_matches_native_runner(out: &BTreeMap<String, String>, which: &str) {
    let r = reference();
    let num = |k: &str| -> f64 {
        out.get(k)
            .unwrap_or_else(|| panic!("{which} printed no {k}: {out:?}"))
            .parse()
            .unwrap()
    };
    assert_eq!(out["algorithm"], "aftc");
    assert_eq!(num("samples") as u64, r.samples, "{which}: samples");
    assert_eq!(
        num("samples_outside_bounds") as u64,
        r.samples_outside_bounds,
        "{which}: samples outside the bounds"
    );
    for (key, want) in [
        ("rmse_theta", r.rmse_theta),
        ("rmse_phi", r.rmse_phi),
        ("max_mu_theta", r.max_mu[0]),
        ("max_mu_phi", r.max_mu[1]),
        ("peak_u_f_theta", r.peak_u_f[0]),
        ("peak_u_f_phi", r.peak_u_f[1]),
    ] {
        let got = num(key);
        assert!(
            (got - want).abs() <= 1e-9,
            "{which}: {key} = {got}, native runner {want}"
        );
    }
}

#[test]
fn c_example_reproduces_the_native_runner() {
    let exe = build_example(
        "CC",
        "gcc",
        "-std=c99",
        "examples/c/closed_loop.c",
        "closed_loop_c",
    );
    assert_matches_native_runner(&run_example(&exe), "C example");
}

#[test]
fn cpp_example_reproduces_the_native_runner() {
    let exe = build_example(
        "CXX",
        "g++",
        "-std=c++17",
        "examples/cpp/closed_loop.cpp",
        "closed_loop_cpp",
    );
    assert_matches_native_runner(&run_example(&exe), "C++ example");
}

/// The latency harness builds and reports finite, ordered percentiles for every call it times.
#[test]
fn timing_harness_reports_latencies() {
    let exe = build_example(
        "CC",
        "gcc",
        "-std=c99",
        "examples/c/sample_timing.c",
        "sample_timing",
    );
    let out = run(Command::new(exe).arg("2000"));
    let values: BTreeMap<&str, f64> = out
        .lines()
        .filter_map(|l| l.split_once(" = "))
        .map(|(k, v)| (k, v.parse().unwrap()))
        .collect();
    for call in ["sample_advance", "step", "plant_step"] {
        let get = |q: &str| values[format!("{call}_{q}_ns").as_str()];
        let (p50, p99, max) = (get("p50"), get("p99"), get("max"));
        assert!(0.0 < p50 && p50 <= p99 && p99 <= max, "{call}: {out}");
    }
}

/// Function names declared in include/crf.h.
fn header_functions() -> Vec<String> {
    let header = std::fs::read_to_string(root().join("include/crf.h")).unwrap();
    let mut names: Vec<String> = header
        .lines()
        .filter(|l| l.starts_with(|c: char| c.is_ascii_alphabetic()))
        .filter(|l| {
            !["typedef", "enum", "struct"]
                .iter()
                .any(|k| l.starts_with(k))
        })
        .filter_map(|l| l.split_once('('))
        .map(|(head, _)| head.rsplit([' ', '*']).next().unwrap().to_string())
        .collect();
    names.sort();
    names
}

#[test]
fn library_exports_exactly_the_header_functions() {
    let symbols = run(Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(library_dir().join("libcrf.so")));
    let mut exported: Vec<String> = symbols
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .filter(|s| s.starts_with("crf_"))
        .map(str::to_string)
        .collect();
    exported.sort();
    let declared = header_functions();
    assert!(declared.len() > 20, "header functions: {declared:?}");
    assert_eq!(exported, declared, "crf_ symbols of libcrf.so vs crf.h");
}
