//! Command-line front end of the native core:
//!   crf simulate [--scenario FILE] [--controller aftc|pid|afftc] [--t-end S] [--out RUN.csv]
//!                [--summary SUMMARY.toml]
//!   crf scenario            print the default (paper) scenario as TOML

use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

use crf::control::Algorithm;
use crf::sim::{self, Scenario, csv};

const USAGE: &str = "usage:
  crf simulate [--scenario FILE.toml] [--controller aftc|pid|afftc] [--t-end SECONDS]
               [--out RUN.csv] [--summary SUMMARY.toml]
      Runs the closed loop natively and prints the summary (TOML) on stdout.
  crf scenario
      Prints the default scenario (the paper's) as TOML, a template for --scenario.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("simulate") => simulate(&args[1..]),
        Some("scenario") => {
            print!("{}", Scenario::default().to_toml());
            Ok(())
        }
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => Err(format!("expected a command\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("crf: {e}");
            ExitCode::FAILURE
        }
    }
}

fn simulate(args: &[String]) -> Result<(), String> {
    let mut scenario = Scenario::default();
    let mut out = None;
    let mut summary_path = None;
    let mut it = args.iter();
    // Overrides apply after the file, whatever the order on the command line.
    let mut controller = None;
    let mut t_end = None;
    while let Some(flag) = it.next() {
        let mut value = || {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{flag} needs a value"))
        };
        match flag.as_str() {
            "--scenario" => {
                let path = value()?;
                let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
                scenario = Scenario::from_toml(&text).map_err(|e| format!("{path}: {e}"))?;
            }
            "--controller" => {
                let name = value()?;
                controller =
                    Some(Algorithm::from_name(&name).ok_or_else(|| {
                        format!("--controller {name}: expected aftc, pid or afftc")
                    })?);
            }
            "--t-end" => {
                let v = value()?;
                t_end = Some(
                    v.parse::<f64>()
                        .map_err(|_| format!("--t-end {v}: not a number"))?,
                );
            }
            "--out" => out = Some(value()?),
            "--summary" => summary_path = Some(value()?),
            other => return Err(format!("unknown option {other}\n{USAGE}")),
        }
    }
    if let Some(a) = controller {
        scenario.controller.algorithm = a;
    }
    if let Some(t) = t_end {
        scenario.t_end = t;
    }

    let summary = match &out {
        Some(path) => {
            let file = File::create(path).map_err(|e| format!("{path}: {e}"))?;
            let mut w = BufWriter::new(file);
            csv::write_header(&mut w).map_err(|e| e.to_string())?;
            let mut io_error = None;
            let summary = sim::run(&scenario, |row| {
                if io_error.is_none() {
                    io_error = csv::write_row(&mut w, row).err();
                }
            });
            if let Some(e) = io_error {
                return Err(format!("{path}: {e}"));
            }
            w.flush().map_err(|e| format!("{path}: {e}"))?;
            summary
        }
        None => sim::run(&scenario, |_| {}),
    }
    .map_err(|e| format!("scenario: {e}"))?;

    let text = summary.to_toml();
    if let Some(path) = summary_path {
        std::fs::write(&path, &text).map_err(|e| format!("{path}: {e}"))?;
    }
    print!("{text}");
    Ok(())
}
