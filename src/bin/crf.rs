//! Command-line front end of the native core:
//!   crf simulate [--scenario FILE] [--controller aftc|pid|afftc] [--t-end S] [--out RUN.csv]
//!                [--summary SUMMARY.toml]
//!   crf scenario            print the default (paper) scenario as TOML
//!   crf campaign --n N --seed S --out DIR [--jobs J] [--duration S] [--controllers LIST]
//!                [--only K]     robustness campaign over random fault scenarios

use std::fs::File;
use std::io::{BufWriter, Write};
use std::process::ExitCode;

use crf::control::Algorithm;
use crf::sim::campaign::{self, Config, Draw, report};
use crf::sim::{self, Scenario, csv};

const USAGE: &str = "usage:
  crf simulate [--scenario FILE.toml] [--controller aftc|pid|afftc] [--t-end SECONDS]
               [--out RUN.csv] [--summary SUMMARY.toml]
      Runs the closed loop natively and prints the summary (TOML) on stdout.
  crf scenario
      Prints the default scenario (the paper's) as TOML, a template for --scenario.
  crf campaign --n N --seed SEED --out DIR [--jobs J] [--duration SECONDS]
               [--controllers aftc,pid,afftc] [--only INDEX]
      Runs N random fault / disturbance / mass scenarios with every controller on J threads
      (default: all cores), prints the summary table and writes DIR/campaign.csv (one row per
      scenario and controller), DIR/summary.csv, DIR/summary.md and, for every scenario AFTC
      fails, DIR/failures/aftc-INDEX.toml (re-run it with crf simulate --scenario). --only K
      runs scenario K alone and writes DIR/scenario-K-CONTROLLER.toml for each controller.";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("simulate") => simulate(&args[1..]),
        Some("campaign") => campaign(&args[1..]),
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

fn number<T: std::str::FromStr>(flag: &str, v: &str) -> Result<T, String> {
    v.parse::<T>()
        .map_err(|_| format!("{flag} {v}: not a valid number"))
}

fn campaign(args: &[String]) -> Result<(), String> {
    let (mut n, mut seed, mut out, mut only) = (None, None, None, None);
    let mut jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut t_end = Scenario::default().t_end;
    let mut algorithms = Algorithm::ALL.to_vec();
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        if matches!(flag.as_str(), "--help" | "-h") {
            println!("{USAGE}");
            return Ok(());
        }
        let value = it
            .next()
            .ok_or_else(|| format!("{flag} needs a value"))?
            .as_str();
        match flag.as_str() {
            "--n" => n = Some(number::<u64>(flag, value)?),
            "--seed" => seed = Some(number::<u64>(flag, value)?),
            "--out" => out = Some(std::path::PathBuf::from(value)),
            "--jobs" => jobs = number::<usize>(flag, value)?,
            "--duration" => t_end = number::<f64>(flag, value)?,
            "--only" => only = Some(number::<u64>(flag, value)?),
            "--controllers" => {
                algorithms = value
                    .split(',')
                    .map(|name| {
                        Algorithm::from_name(name).ok_or_else(|| {
                            format!("--controllers {name}: expected aftc, pid or afftc")
                        })
                    })
                    .collect::<Result<_, _>>()?;
            }
            other => return Err(format!("unknown option {other}\n{USAGE}")),
        }
    }
    let seed = seed.ok_or("campaign needs --seed (the run is reproducible from it)")?;
    let out = out.ok_or("campaign needs --out DIR")?;
    if jobs == 0 {
        return Err("--jobs 0: need at least one thread".into());
    }
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(format!(
            "--duration {t_end}: must be a positive number of seconds"
        ));
    }
    let write = |path: &std::path::Path, text: &str| {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    if let Some(k) = only {
        let draw = Draw::new(seed, k, t_end);
        for &a in &algorithms {
            let s = draw.scenario(seed, t_end, a);
            let path = out.join(format!("scenario-{k}-{}.toml", a.name()));
            write(&path, &s.to_toml())?;
            let r = sim::run(&s, |_| {})
                .map_err(|e| format!("scenario: {e}"))?
                .results;
            println!(
                "scenario {k} ({}) {}: inside {}, max mu [{}, {}], RMSE [{}, {}] rad -> {}",
                draw.class.name(),
                a.name(),
                r.samples_outside_bounds == 0 && r.non_finite_at.is_none(),
                r.max_mu[0],
                r.max_mu[1],
                r.rmse_theta,
                r.rmse_phi,
                path.display()
            );
        }
        return Ok(());
    }

    let n = n.ok_or("campaign needs --n (number of scenarios)")?;
    let config = Config {
        n,
        seed,
        t_end,
        algorithms,
    };
    let start = std::time::Instant::now();
    let records = campaign::run_campaign(&config, jobs)?;
    let wall = start.elapsed().as_secs_f64();
    let stats: Vec<_> = config
        .algorithms
        .iter()
        .map(|&a| report::stats(&records, a))
        .collect();
    write(&out.join("campaign.csv"), &report::records_csv(&records))?;
    write(&out.join("summary.csv"), &report::summary_csv(&stats))?;
    let table = report::summary_markdown(&config, &stats);
    write(&out.join("summary.md"), &table)?;
    let failures = out.join("failures");
    let aftc: Vec<_> = stats
        .iter()
        .filter(|s| s.algorithm == Algorithm::Aftc)
        .flat_map(|s| s.failures.iter().copied())
        .collect();
    if !aftc.is_empty() {
        std::fs::create_dir_all(&failures).map_err(|e| format!("{}: {e}", failures.display()))?;
    }
    for k in aftc {
        let s = Draw::new(seed, k, t_end).scenario(seed, t_end, Algorithm::Aftc);
        write(&failures.join(format!("aftc-{k}.toml")), &s.to_toml())?;
    }
    print!("{table}");
    // Wall time on stderr only: the files depend on the seed alone.
    eprintln!(
        "crf campaign: {} runs on {jobs} threads in {wall:.1} s; results in {}",
        records.len(),
        out.display()
    );
    Ok(())
}
