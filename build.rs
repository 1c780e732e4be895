//! Writes `<target dir>/header.h`: include/crf.h as a C99 compiler that is not C++ sees it,
//! without its preprocessor lines, which is the form cffi's `cdef` parses. maturin builds the
//! Python package's binding (`crf._native.ffi`, pyproject.toml) from that file; without it
//! maturin runs cbindgen over the whole crate, whose FMI exports cffi cannot parse. The
//! Python declarations are so generated from the header at every wheel build and cannot
//! drift from it (tests/python/test_wheel.py checks the installed wheel against the header).
//!
//! Only include/crf.h is read and only `header.h` is written, so the script reruns when the
//! header changes and at no other time.

use std::env;
use std::fs;
use std::path::{Path, PathBuf};

fn main() {
    let root = PathBuf::from(env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let header = root.join("include/crf.h");
    println!("cargo::rerun-if-changed=include/crf.h");
    let text = fs::read_to_string(&header).unwrap_or_else(|e| panic!("{}: {e}", header.display()));
    let cdef = cdef(&text).unwrap_or_else(|e| panic!("include/crf.h: {e}"));
    let out = PathBuf::from(env::var_os("OUT_DIR").expect("cargo sets it"));
    // maturin reads `header.h` in the target directory, whatever it is (--target-dir,
    // CARGO_TARGET_DIR): OUT_DIR is <target>/[<triple>/]<profile>/build/<package>-<hash>/out.
    if let Some(target) = target_dir(&out) {
        let path = target.join("header.h");
        // Unchanged content is not rewritten, so parallel builds sharing the target directory
        // (host and cross targets) do not race on an identical file.
        if fs::read_to_string(&path).ok().as_deref() != Some(cdef.as_str()) {
            let tmp = out.join("header.h.tmp");
            fs::write(&tmp, &cdef).expect("OUT_DIR is writable");
            fs::rename(&tmp, &path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}

fn target_dir(out: &Path) -> Option<&Path> {
    let dir = out.ancestors().nth(4)?;
    let triple = env::var("TARGET").ok()?;
    if dir.file_name().and_then(|n| n.to_str()) == Some(triple.as_str()) {
        dir.parent()
    } else {
        Some(dir)
    }
}

/// The header's declarations, each preprocessor condition decided as for C99 (neither C++ nor
/// C23), `#include`s and the include guard dropped, `#define NAME <integer>` kept (cffi takes
/// integer constants). A directive or condition not listed is an error, so a new construct of
/// cbindgen's stops the build here rather than giving cffi a wrong declaration.
fn cdef(text: &str) -> Result<String, String> {
    // One entry per open #if: whether its lines are kept.
    let mut stack: Vec<bool> = Vec::new();
    let mut out = String::new();
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        let directive = line.trim_start();
        let active = stack.iter().all(|&k| k);
        if let Some(rest) = directive.strip_prefix('#') {
            let rest = rest.split("//").next().unwrap_or("").trim();
            let (word, arg) = rest.split_once(' ').unwrap_or((rest, ""));
            let arg = arg.trim();
            match word {
                "ifndef" | "ifdef" | "if" => {
                    let value = condition(word, arg).ok_or_else(|| {
                        format!("line {n}: no C99 value known for `#{word} {arg}`")
                    })?;
                    stack.push(value);
                }
                "else" => {
                    let top = stack
                        .last_mut()
                        .ok_or(format!("line {n}: #else without #if"))?;
                    *top = !*top;
                }
                "endif" => {
                    stack.pop().ok_or(format!("line {n}: #endif without #if"))?;
                }
                "include" => {}
                "define" if active => {
                    let mut parts = arg.split_whitespace();
                    match (parts.next(), parts.next(), parts.next()) {
                        (Some("CRF_H"), None, None) => {}
                        (Some(name), Some(value), None) if value.parse::<i64>().is_ok() => {
                            out.push_str(&format!("#define {name} {value}\n"));
                        }
                        _ => return Err(format!("line {n}: cffi takes no `#define {arg}`")),
                    }
                }
                "define" => {}
                _ => return Err(format!("line {n}: unexpected directive `#{rest}`")),
            }
        } else if active {
            out.push_str(line);
            out.push('\n');
        }
    }
    if stack.is_empty() {
        Ok(out)
    } else {
        Err(format!("{} #if without #endif", stack.len()))
    }
}

/// The value of a condition the header uses, for a C99 compiler that is not C++.
fn condition(word: &str, arg: &str) -> Option<bool> {
    match (word, arg) {
        ("ifndef", "CRF_H") => Some(true),
        ("ifdef", "__cplusplus") => Some(false),
        ("ifndef", "__cplusplus") => Some(true),
        ("if", "__STDC_VERSION__ >= 202311L") => Some(false),
        ("if", "defined(__cplusplus) || __STDC_VERSION__ >= 202311L") => Some(false),
        _ => None,
    }
}
