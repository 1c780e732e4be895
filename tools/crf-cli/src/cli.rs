//! The clap definition of `crf`'s command line. tools/crf-cli/tests/cli.rs includes this file and generates
//! docs/reference/cli.md from it, so it depends on nothing but the library and clap.

use std::path::PathBuf;

use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::{Parser, Subcommand};
use clap_complete::Shell;

use crf::control::Algorithm;

/// Fault-tolerant prescribed-performance control of a continuum robot (Xu 2024): the native
/// closed loop behind the ContinuumRobot and AftcController FMUs.
#[derive(Parser)]
#[command(name = "crf", version, propagate_version = true)]
// Last occurrence wins for a repeated flag, as with the hand parser this replaced, so a script
// can append an override to a fixed command line.
#[command(args_override_self = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Runs the closed loop natively and prints the summary (TOML) on stdout.
    Simulate(SimulateArgs),
    /// Prints the default scenario (the paper's) as TOML, a template for --scenario.
    Scenario,
    /// Runs N random fault / disturbance / mass scenarios with every controller.
    ///
    /// Runs on J threads (default: all cores), prints the summary table and writes
    /// DIR/campaign.csv (one row per scenario and controller), DIR/summary.csv, DIR/summary.md
    /// and, for every scenario AFTC fails, DIR/failures/aftc-INDEX.toml (re-run it with
    /// `crf simulate --scenario`). --only K runs scenario K alone and writes
    /// DIR/scenario-K-CONTROLLER.toml for each controller. The files depend on --seed,
    /// --n, --duration and --controllers only, not on --jobs.
    // Verbatim: without clap's wrap_help feature (a terminal-size dependency) the long text
    // would print as one line; kept as written it fits 100 columns.
    #[command(verbatim_doc_comment)]
    Campaign(CampaignCommand),
    /// Prints a completion script for SHELL on stdout (see docs/cli.md to install it).
    Completions {
        /// The shell the script is for.
        #[arg(value_enum)]
        shell: Shell,
    },
}

/// `aftc`, `pid` or `afftc` (any case), as `Algorithm::from_name` accepts them; listing them as
/// possible values puts them in --help, in the error message and in the completions.
pub(crate) fn algorithm() -> impl TypedValueParser<Value = Algorithm> {
    PossibleValuesParser::new(Algorithm::ALL.map(Algorithm::name))
        .map(|name| Algorithm::from_name(&name).expect("one of the possible values"))
}

#[derive(clap::Args)]
pub(crate) struct SimulateArgs {
    /// Scenario file (TOML, as `crf scenario` prints); default: the paper scenario.
    #[arg(long, value_name = "FILE.toml")]
    pub(crate) scenario: Option<PathBuf>,
    /// Controller, overriding the scenario's (whatever the order on the command line).
    #[arg(long, value_parser = algorithm(), ignore_case = true)]
    pub(crate) controller: Option<Algorithm>,
    /// End time in seconds, overriding the scenario's. Checked by the scenario validation,
    /// so a negative value reaches it and is reported by field name.
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub(crate) t_end: Option<f64>,
    /// Writes every sample of the run to this CSV file.
    #[arg(long, value_name = "RUN.csv")]
    pub(crate) out: Option<PathBuf>,
    /// Also writes the printed summary to this file.
    #[arg(long, value_name = "SUMMARY.toml")]
    pub(crate) summary: Option<PathBuf>,
}

// `crf campaign report` beside the campaign's own flags: the flags are required only without
// the subcommand, so the fields clap cannot always fill are options.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub(crate) struct CampaignCommand {
    #[command(subcommand)]
    pub(crate) report: Option<CampaignSub>,
    #[command(flatten)]
    pub(crate) args: CampaignArgs,
}

#[derive(Subcommand)]
pub(crate) enum CampaignSub {
    /// Builds summary.csv, summary.md and failures/ beside a finished campaign.csv.
    ///
    /// The summaries of `crf campaign`, from the file alone: for a campaign.csv assembled from
    /// chunks run elsewhere (python -m crf.campaign, docs/campaign.md). --seed and --duration
    /// must be the campaign's; every row is checked against its draw.
    Report(ReportArgs),
}

#[derive(clap::Args)]
pub(crate) struct ReportArgs {
    /// The finished campaign.csv; the summaries go into its directory.
    #[arg(value_name = "DIR/campaign.csv")]
    pub(crate) csv: PathBuf,
    /// Seed of the campaign.
    #[arg(long)]
    pub(crate) seed: u64,
    /// Length of each scenario in seconds [default: the paper scenario's t_end].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
}

#[derive(clap::Args)]
pub(crate) struct CampaignArgs {
    /// Number of random scenarios (not needed with --only).
    #[arg(long, required_unless_present = "only")]
    pub(crate) n: Option<u64>,
    /// Seed of the scenario draws: the whole run is reproducible from it.
    #[arg(long, required = true)]
    pub(crate) seed: Option<u64>,
    /// Output directory (created if missing).
    #[arg(long, value_name = "DIR", required = true)]
    pub(crate) out: Option<PathBuf>,
    /// Worker threads [default: all cores].
    #[arg(long, value_name = "J")]
    pub(crate) jobs: Option<usize>,
    /// Length of each scenario in seconds [default: the paper scenario's t_end].
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub(crate) duration: Option<f64>,
    /// Controllers to compare, comma-separated [default: all three].
    #[arg(long, value_name = "LIST", value_delimiter = ',', value_parser = algorithm(),
          ignore_case = true)]
    pub(crate) controllers: Option<Vec<Algorithm>>,
    /// Runs scenario INDEX alone and writes its scenario file for each controller.
    #[arg(long, value_name = "INDEX")]
    pub(crate) only: Option<u64>,
}
