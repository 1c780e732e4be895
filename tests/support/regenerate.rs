//! The drift check of every checked-in generated file (model descriptions, headers, the pages
//! of docs/reference/, the fuzz corpus): `make generate` sets CRF_REGENERATE=1, which writes
//! the file; otherwise a file that differs from what the code generates fails the test with
//! where it first differs. Only std, so tools/crf-cli's tests mount it too.

use std::path::Path;

/// Whether this run rewrites the generated files (CRF_REGENERATE=1, `make generate`).
pub fn regenerating() -> bool {
    std::env::var_os("CRF_REGENERATE").is_some_and(|v| v == "1")
}

/// `path` against `generated`: written first when [`regenerating`], then compared.
pub fn check_file(path: &Path, generated: &(impl AsRef<[u8]> + ?Sized)) {
    let generated = generated.as_ref();
    // An unchanged file keeps its modification time: build.rs reruns (and crf recompiles)
    // when include/crf.h is touched.
    if regenerating() && std::fs::read(path).ok().as_deref() != Some(generated) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, generated).unwrap();
    }
    let checked_in = std::fs::read(path).unwrap_or_default();
    if checked_in != generated {
        panic!(
            "{} is out of date with the code ({}); regenerate with `make generate`",
            path.display(),
            first_difference(&checked_in, generated)
        );
    }
}

/// Where two files first differ: a line of each for text, a byte offset otherwise.
fn first_difference(checked_in: &[u8], generated: &[u8]) -> String {
    let (Ok(a), Ok(b)) = (
        std::str::from_utf8(checked_in),
        std::str::from_utf8(generated),
    ) else {
        let at = checked_in
            .iter()
            .zip(generated)
            .position(|(a, b)| a != b)
            .unwrap_or(checked_in.len().min(generated.len()));
        return format!(
            "first difference at byte {at}; {} bytes checked in, {} generated",
            checked_in.len(),
            generated.len()
        );
    };
    if a.is_empty() {
        return "missing or empty".into();
    }
    let (mut a, mut b) = (a.lines(), b.lines());
    let mut line = 1;
    loop {
        match (a.next(), b.next()) {
            (Some(x), Some(y)) if x == y => line += 1,
            // Same lines: the two differ in line endings or the final newline.
            (None, None) => return "same lines, different line endings".into(),
            (x, y) => {
                // A long line (a Markdown paragraph) is shown from a little before where the two
                // part, so the difference is in view.
                let (xs, ys) = (x.unwrap_or_default(), y.unwrap_or_default());
                let common = xs
                    .chars()
                    .zip(ys.chars())
                    .take_while(|(a, b)| a == b)
                    .count();
                let from = common.saturating_sub(40);
                let show = |l: Option<&str>| {
                    let Some(l) = l else {
                        return "end of file".to_string();
                    };
                    let n = l.chars().count();
                    let cut: String = l.chars().skip(from).take(100).collect();
                    let before = if from > 0 { "…" } else { "" };
                    let after = if from + 100 < n { "…" } else { "" };
                    format!("{before}{cut:?}{after}")
                };
                return format!(
                    "first difference at line {line}: checked in {}, generated {}",
                    show(x),
                    show(y)
                );
            }
        }
    }
}
