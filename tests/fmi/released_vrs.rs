//! Value references are part of the FMUs' public interface (docs/versioning.md §1): a master
//! connects, sets and reads variables by them. tests/released/<version>.tsv lists every value
//! reference a release shipped, and these tests fail when the variable tables give one of them
//! another meaning: renamed, moved, retyped, another causality or variability, or removed.
//! Variables appended after the released ones are not in any list and pass.
//!
//! A list is written once, at release time, and never by `make generate`: with the release's
//! version in Cargo.toml,
//! `CRF_RECORD_RELEASE=1 cargo test -p crf --test fmi -- released_vrs::` writes
//! tests/released/<version>.tsv from the tables, and refuses when that file exists.

use std::path::{Path, PathBuf};

use crf::fmi::model::ModelDescription;
use crf::fmi::variables::{VarType, Variable};
use crf::models::MODELS;

const COLUMNS: &str = "model\tvr\tname\ttype\tcausality\tvariability";

fn released_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/released")
}

/// One variable as a list row: what a master relies on when it uses the value reference.
fn row(m: &ModelDescription, v: &Variable) -> String {
    let ty = match v.ty {
        VarType::Enumeration(e) => format!("Enumeration({})", e.name),
        ty => ty.xml_name().to_string(),
    };
    format!(
        "{}\t{}\t{}\t{ty}\t{}\t{}",
        m.model_identifier,
        v.vr,
        v.name,
        v.causality.xml_name(),
        v.variability.xml_name()
    )
}

fn list_of_current_tables(version: &str) -> String {
    let mut out = format!(
        "# The value references crf {version} released, one row per variable of each FMU.\n\
         # tests/fmi/released_vrs.rs fails when a table gives one of them another meaning.\n\
         # Written at release time by `CRF_RECORD_RELEASE=1 cargo test -p crf --test fmi -- released_vrs::`\n\
         # (never by `make generate`); do not edit.\n\
         # {COLUMNS}\n"
    );
    for m in MODELS {
        for v in m.variables {
            out.push_str(&row(m, v));
            out.push('\n');
        }
    }
    out
}

/// Every released list: its file name and its rows (comments dropped).
fn released_lists() -> Vec<(String, Vec<String>)> {
    let mut lists: Vec<(String, Vec<String>)> = std::fs::read_dir(released_dir())
        .expect("tests/released/ exists")
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "tsv"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let rows = text
                .lines()
                .filter(|l| !l.is_empty() && !l.starts_with('#'))
                .map(str::to_string)
                .collect();
            (p.file_name().unwrap().to_string_lossy().into_owned(), rows)
        })
        .collect();
    lists.sort();
    lists
}

/// The change of meaning of one released row, if the tables changed it.
fn broken(row_text: &str) -> Option<String> {
    let mut fields = row_text.split('\t');
    let (Some(model), Some(vr)) = (fields.next(), fields.next()) else {
        return Some(format!("unreadable row {row_text:?}"));
    };
    let Some(m) = MODELS.iter().find(|m| m.model_identifier == model) else {
        return Some(format!("model {model} is gone"));
    };
    let Some(v) = vr.parse::<u32>().ok().and_then(|vr| m.variable(vr)) else {
        return Some(format!(
            "{model} has no value reference {vr}: {row_text:?} was removed"
        ));
    };
    let now = row(m, v);
    (now != row_text).then(|| format!("released {row_text:?}, the table gives {now:?}"))
}

#[test]
fn released_value_references_keep_their_meaning() {
    if std::env::var_os("CRF_RECORD_RELEASE").is_some() {
        let version = env!("CARGO_PKG_VERSION");
        let path = released_dir().join(format!("{version}.tsv"));
        assert!(
            !path.exists(),
            "{} exists: a released list is written once and never rewritten",
            path.display()
        );
        std::fs::write(&path, list_of_current_tables(version)).unwrap();
    }
    let lists = released_lists();
    assert!(!lists.is_empty(), "no released list in tests/released/");
    let mut problems = Vec::new();
    for (file, rows) in &lists {
        for r in rows {
            if let Some(p) = broken(r) {
                problems.push(format!("{file}: {p}"));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "released value references changed meaning (a released variable keeps its value \
         reference; append new ones):\n{}",
        problems.join("\n")
    );
}

/// The value references of `m`'s rows in a list, in the list's order.
fn vrs_of(rows: &[String], m: &ModelDescription) -> Vec<u32> {
    rows.iter()
        .filter_map(|r| r.split_once('\t'))
        .filter(|(model, _)| *model == m.model_identifier)
        .map(|(_, rest)| {
            rest.split('\t')
                .next()
                .unwrap_or("")
                .parse()
                .unwrap_or(u32::MAX)
        })
        .collect()
}

/// A list holds every value reference of each model from 0 up, in order, but for the one
/// FMI 3.0's `time` holds, so that dropping a row from it to silence the test above shows.
#[test]
fn released_lists_are_complete() {
    for (file, rows) in released_lists() {
        for m in MODELS {
            let vrs = vrs_of(&rows, m);
            assert!(!vrs.is_empty(), "{file}: no row of {}", m.model_identifier);
            let expected: Vec<u32> = (0..)
                .filter(|vr| *vr != m.time_vr())
                .take(vrs.len())
                .collect();
            assert_eq!(vrs, expected, "{file}: {} rows", m.model_identifier);
        }
    }
}

/// The row format the lists are written in reads back: a list of the current tables breaks
/// nothing, and a variable given another name at the same value reference is caught.
#[test]
fn a_renamed_variable_breaks_its_released_row() {
    let list = list_of_current_tables("test");
    let rows: Vec<&str> = list.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(
        rows.len(),
        MODELS.iter().map(|m| m.variables.len()).sum::<usize>()
    );
    assert!(rows.iter().all(|r| broken(r).is_none()));
    let renamed = rows[0].replacen(MODELS[0].variables[0].name, "renamed", 1);
    assert!(broken(&renamed).is_some(), "{renamed}");
}

/// FMI 3.0's `time` is not a row of the table, yet a master may hold its value reference like
/// any other, so it keeps its released number too: the one number a released list skips, or
/// the first after its last row. Appended variables must go around it (`TIME_VR`).
#[test]
fn fmi3_time_keeps_its_released_value_reference() {
    for (file, rows) in released_lists() {
        for m in MODELS {
            let vrs = vrs_of(&rows, m);
            let released = (0..).find(|vr| !vrs.contains(vr)).unwrap();
            assert_eq!(
                m.time_vr(),
                released,
                "{file}: {} declares time with value reference {} in FMI 3.0, released as {released}",
                m.model_identifier,
                m.time_vr()
            );
        }
    }
}
