//! The Markdown of docs/reference/scenario.md (every key of a scenario file, from
//! [`super::scenario::KEYS`] with the defaults of `Scenario::default()`) and
//! docs/reference/campaign-csv.md (every column of the CSV files the simulator writes, from the
//! column declarations their writers use). Pure formatting of those declarations.

use std::fmt::Write;

use super::campaign::report::{CAMPAIGN_COLUMNS, Column, SUMMARY_COLUMNS};
use super::csv;
use super::scenario::{KEYS, Key, KeyType, Scenario, default_of};
use crate::fmi::reference::cell;
use crate::fmi::variables::{Causality, Variable};
use crate::fmi::xml::num;
use crate::models::MODELS;

fn row(out: &mut String, cells: &[String]) {
    out.push('|');
    for c in cells {
        let _ = write!(out, " {c} |");
    }
    out.push('\n');
}

fn head(out: &mut String, names: &[&str]) {
    row(
        out,
        &names.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
    );
    row(
        out,
        &names.iter().map(|_| "---".to_string()).collect::<Vec<_>>(),
    );
}

/// The TOML table a key is written in and the key inside it: `plant.q0[0]` is `q0[0]` of
/// `[plant]`, `plant.disturbance.theta[1].omega` is `theta[1].omega` of `[plant.disturbance]`
/// (the second `[[plant.disturbance.theta]]`), `t_end` is at the top of the file.
fn table_of(path: &str) -> (String, String) {
    let segments: Vec<&str> = path.split('.').collect();
    let table_len = segments[..segments.len() - 1]
        .iter()
        .position(|s| s.contains('['))
        .unwrap_or(segments.len() - 1);
    (
        segments[..table_len].join("."),
        segments[table_len..].join("."),
    )
}

fn range_text(k: &Key) -> String {
    match k.ty {
        KeyType::Choice(_) => {
            k.ty.choices()
                .iter()
                .map(|c| format!("`\"{c}\"`"))
                .collect::<Vec<_>>()
                .join(", ")
        }
        _ => {
            let n = |x: f64| match k.ty {
                KeyType::Integer => format!("{}", x as i64),
                _ => num(x),
            };
            match (k.min, k.max) {
                (Some(a), Some(b)) => format!("{} … {}", n(a), n(b)),
                (Some(a), None) => format!("≥ {}", n(a)),
                (None, Some(b)) => format!("≤ {}", n(b)),
                (None, None) => String::new(),
            }
        }
    }
}

fn choice_lines(out: &mut String) {
    let mut seen = Vec::new();
    for k in KEYS.iter() {
        if let KeyType::Choice(e) = k.ty {
            if seen.contains(&e.name) {
                continue;
            }
            seen.push(e.name);
            let _ = writeln!(out, "- `{}`: {}.", k.path, cell(e.description));
            for i in e.items {
                let _ = writeln!(
                    out,
                    "  - `\"{}\"`: {}",
                    i.name.to_ascii_lowercase(),
                    cell(i.description)
                );
            }
        }
    }
}

/// docs/reference/scenario.md.
pub fn scenario_page() -> String {
    let mut s = String::from(
        "# Scenario file reference\n\n\
         <!-- Generated from the key declaration of src/sim/scenario.rs (the run's keys and the \
         parameter tables of src/models/robot.rs and src/models/controller.rs) by `make generate`; \
         tests/core/scenario.rs fails when this file differs. -->\n\n\
         A scenario file is TOML: the run's keys at the top, the plant under `[plant]` and the \
         controller under `[controller]`, in the tables below. `crf scenario` prints the whole \
         default scenario (the paper's); `crf simulate --scenario FILE`, the C API's \
         `crf_run_scenario` and the Python package read it. Every key is optional: a key left \
         out keeps its default, also inside a table the file does name. A key that is not \
         listed here is refused by name, and a value out of range is reported by key (for \
         example `plant.robot.disks = 0: ...`).\n\n\
         A key `name[i]` is element `i` of the array `name`, which the file gives whole \
         (`q0 = [0.0, 0.5]`). A key `theta[i].omega` in `[plant.disturbance]` is `omega` of \
         the `i`-th `[[plant.disturbance.theta]]` table. The defaults are written as TOML. The \
         range is the one the FMU declares for the same parameter; the plant's keys are the \
         parameters of ContinuumRobot.fmu and the controller's those of AftcController.fmu \
         ([variable reference](variables.md)).\n",
    );
    // The tables in the order `crf scenario` prints them, each with its keys in declaration
    // order.
    let mut tables: Vec<(String, Vec<(String, &Key)>)> = vec![(String::new(), Vec::new())];
    for line in Scenario::default().to_toml().lines() {
        let name = line.trim_start_matches('[').trim_end_matches(']');
        if line.starts_with('[') && !tables.iter().any(|(t, _)| t == name) {
            tables.push((name.to_string(), Vec::new()));
        }
    }
    for k in KEYS.iter() {
        let (t, key) = table_of(&k.path);
        match tables.iter_mut().find(|(name, _)| *name == t) {
            Some((_, keys)) => keys.push((key, k)),
            None => panic!("{}: its table [{t}] is not in the default scenario", k.path),
        }
    }
    for (t, keys) in tables.iter().filter(|(_, keys)| !keys.is_empty()) {
        let title = if t.is_empty() {
            "Top level".to_string()
        } else {
            format!("`[{t}]`")
        };
        let _ = write!(s, "\n## {title}\n\n");
        head(
            &mut s,
            &["key", "type", "default", "unit", "range", "description"],
        );
        for (key, k) in keys {
            let default = default_of(&k.path)
                .unwrap_or_else(|| panic!("{}: no default in Scenario::default()", k.path));
            row(
                &mut s,
                &[
                    format!("`{key}`"),
                    k.ty.name().to_string(),
                    format!("`{default}`"),
                    k.unit.map(cell).unwrap_or_default(),
                    range_text(k),
                    cell(k.description),
                ],
            );
        }
    }
    s.push_str("\n## Allowed values\n\n");
    choice_lines(&mut s);
    s
}

fn column_table(out: &mut String, columns: &[Column]) {
    head(out, &["column", "unit", "description"]);
    for c in columns {
        row(
            out,
            &[format!("`{}`", c.name), cell(c.unit), cell(c.description)],
        );
    }
}

/// The output variable of either FMU named `name`.
fn fmu_output(name: &str) -> Option<&'static Variable> {
    MODELS
        .iter()
        .flat_map(|m| m.variables.iter())
        .find(|v| v.causality == Causality::Output && v.name == name)
}

/// The columns of the trajectory CSV of `crf simulate --out`: each an FMU output with that
/// variable's unit and description, or one of `csv::NOT_FMU_OUTPUTS`.
pub fn trajectory_columns() -> Vec<Column> {
    csv::COLUMNS
        .iter()
        .map(|&name| match fmu_output(name) {
            Some(v) => Column {
                name,
                unit: v.unit.unwrap_or(""),
                description: v.description,
            },
            None => *csv::NOT_FMU_OUTPUTS
                .iter()
                .find(|c| c.name == name)
                .unwrap_or_else(|| panic!("trajectory column {name} is undeclared")),
        })
        .collect()
}

/// docs/reference/campaign-csv.md.
pub fn campaign_csv_page() -> String {
    let mut s = String::from(
        "# CSV file reference\n\n\
         <!-- Generated from the column declarations of src/sim/campaign/report.rs and \
         src/sim/csv.rs (with the units and descriptions of the FMU variable tables) by `make \
         generate`; tools/crf-cli/tests/campaign.rs fails when this file differs. -->\n\n\
         The CSV files the simulator writes: `campaign.csv` and `summary.csv` of `crf campaign` \
         (also of `python -m crf.campaign` and the C API's `crf_campaign_row`), and the \
         trajectory of `crf simulate --out`. Each has one header line with the column names \
         below, in this order, then one line per record; numbers are in the shortest form that \
         reads back as the same double, and an empty field is a value that does not apply.\n\
         \n## `campaign.csv`\n\n\
         One row per scenario and controller, in scenario order, the controllers in the order \
         of `--controllers`. `crf campaign report` reads it back and checks every row against \
         its draw.\n\n",
    );
    column_table(&mut s, &CAMPAIGN_COLUMNS);
    s.push_str(
        "\n## `summary.csv`\n\n\
         One row per controller, built from `campaign.csv` alone.\n\n",
    );
    column_table(&mut s, &SUMMARY_COLUMNS);
    s.push_str(
        "\n## Trajectory (`crf simulate --out RUN.csv`)\n\n\
         One row per sample t₀ … t_end. The names are those of the FMU outputs that carry the \
         same signal ([variable reference](variables.md)); index 1 is θ, 2 is φ. Booleans are \
         written as 0 and 1.\n\n",
    );
    column_table(&mut s, &trajectory_columns());
    s
}
