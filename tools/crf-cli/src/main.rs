//! Command-line front end of the native core (`crf --help`; docs/cli.md):
//!   crf simulate [--scenario FILE] [--controller aftc|pid|afftc] [--t-end S] [--out RUN.csv]
//!                [--summary SUMMARY.toml]
//!   crf scenario            print the default (paper) scenario as TOML
//!   crf campaign --n N --seed S --out DIR [--jobs J] [--duration S] [--controllers LIST]
//!                [--only K]     robustness campaign over random fault scenarios
//!   crf campaign report DIR/campaign.csv --seed S [--duration S]
//!                           summaries of a campaign.csv (written by any runner)
//!   crf completions <SHELL> print a shell completion script
//!
//! Exit status: 0 on success, 2 for a bad command line (clap's convention, also used for the
//! range checks below so every argument error looks alike), 1 when the run itself fails.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};

use crf::control::Algorithm;
use crf::sim::campaign::{self, Config, Draw, output, progress};
use crf::sim::{self, Scenario, csv};

mod cli;
use cli::*;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate(args),
        Command::Campaign(CampaignCommand {
            report: Some(CampaignSub::Report(args)),
            ..
        }) => campaign_report(args),
        Command::Campaign(c) => campaign(c.args),
        Command::Scenario => {
            print!("{}", Scenario::default().to_toml());
            Ok(())
        }
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "crf", &mut std::io::stdout());
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("crf: {e}");
            ExitCode::FAILURE
        }
    }
}

/// A value clap parsed but the program rejects: reported like clap's own errors (the usage of
/// the subcommand, exit status 2), with a message that names the flag and the value.
fn invalid(subcommand: &str, message: String) -> ! {
    let mut cmd = Cli::command();
    cmd.build();
    let sub = cmd
        .find_subcommand_mut(subcommand)
        .expect("a subcommand of crf");
    sub.error(ErrorKind::ValueValidation, message).exit()
}

fn simulate(args: SimulateArgs) -> Result<(), String> {
    let mut scenario = match &args.scenario {
        Some(path) => {
            let p = path.display();
            let text = std::fs::read_to_string(path).map_err(|e| format!("{p}: {e}"))?;
            Scenario::from_toml(&text).map_err(|e| format!("{p}: {e}"))?
        }
        None => Scenario::default(),
    };
    if let Some(a) = args.controller {
        scenario.controller.algorithm = a;
    }
    if let Some(t) = args.t_end {
        scenario.t_end = t;
    }

    let summary = match &args.out {
        Some(path) => {
            let p = path.display();
            let file = File::create(path).map_err(|e| format!("{p}: {e}"))?;
            let mut w = BufWriter::new(file);
            csv::write_header(&mut w).map_err(|e| e.to_string())?;
            let mut io_error = None;
            let summary = sim::run(&scenario, |row| {
                if io_error.is_none() {
                    io_error = csv::write_row(&mut w, row).err();
                }
            });
            if let Some(e) = io_error {
                return Err(format!("{p}: {e}"));
            }
            w.flush().map_err(|e| format!("{p}: {e}"))?;
            summary
        }
        None => sim::run(&scenario, |_| {}),
    }
    .map_err(|e| format!("scenario: {e}"))?;

    let text = summary.to_toml();
    if let Some(path) = args.summary {
        std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    print!("{text}");
    Ok(())
}

fn duration(t_end: Option<f64>, subcommand: &str) -> f64 {
    let t_end = t_end.unwrap_or(Scenario::default().t_end);
    if !(t_end.is_finite() && t_end > 0.0) {
        invalid(
            subcommand,
            format!("--duration {t_end}: must be a positive number of seconds"),
        );
    }
    t_end
}

fn campaign_report(args: ReportArgs) -> Result<(), String> {
    let t_end = duration(args.duration, "campaign");
    let table = output::report_file(&args.csv, args.seed, t_end)?;
    print!("{table}");
    Ok(())
}

/// Redraws the progress line on stderr twice a second while the campaign runs, when stderr is
/// a terminal; nothing otherwise, so logs and tests see only the result.
struct Progress {
    done: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    ticker: Option<std::thread::JoinHandle<()>>,
}

impl Progress {
    fn start(total: u64) -> Self {
        let done = Arc::new(AtomicU64::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let ticker = std::io::stderr().is_terminal().then(|| {
            let (done, stop) = (done.clone(), stop.clone());
            let start = Instant::now();
            std::thread::spawn(move || {
                loop {
                    // Acquire: once stop is seen, so is every count stored before it.
                    let finished = stop.load(Ordering::Acquire);
                    let line = progress::line(done.load(Ordering::Relaxed), total, start.elapsed());
                    eprint!("\r{line}");
                    if finished {
                        eprintln!();
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(500));
                }
            })
        });
        Self { done, stop, ticker }
    }

    fn finish(mut self) {
        self.stop.store(true, Ordering::Release);
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
    }
}

fn campaign(args: CampaignArgs) -> Result<(), String> {
    let seed = args
        .seed
        .expect("clap requires --seed without a subcommand");
    let out = args.out.expect("clap requires --out without a subcommand");
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let algorithms = args.controllers.unwrap_or_else(|| Algorithm::ALL.to_vec());
    if jobs == 0 {
        invalid("campaign", "--jobs 0: need at least one thread".into());
    }
    let t_end = duration(args.duration, "campaign");
    let write = |path: &std::path::Path, text: &str| {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    if let Some(k) = args.only {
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

    let n = args.n.expect("clap requires --n unless --only");
    let config = Config {
        n,
        seed,
        t_end,
        algorithms,
    };
    let start = Instant::now();
    let progress = Progress::start(n * config.algorithms.len() as u64);
    let done = progress.done.clone();
    let records = campaign::run_campaign_with(&config, jobs, &|k| {
        // Threads finish out of order: keep the largest count.
        done.fetch_max(k, Ordering::Relaxed);
    });
    progress.finish();
    let records = records?;
    let wall = start.elapsed().as_secs_f64();
    let table = output::write_campaign(&out, &config, &records)?;
    print!("{table}");
    // Wall time on stderr only: the files depend on the seed alone.
    eprintln!(
        "crf campaign: {} runs on {jobs} threads in {wall:.1} s; results in {}",
        records.len(),
        out.display()
    );
    Ok(())
}
