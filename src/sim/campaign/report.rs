//! What a campaign found, per algorithm: the share of scenarios inside the bounds, the worst μ,
//! the RMSE distribution per joint and the failing scenarios; as CSV and a markdown table.
//! Pure text: the same records give the same bytes.

use std::fmt::Write;
use std::sync::LazyLock;

use super::draw::FaultClass;
use super::{Config, Record};
use crate::control::Algorithm;
use crate::sim::Results;

/// Median, 95th percentile and maximum (nearest rank).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dist {
    pub median: f64,
    pub p95: f64,
    pub max: f64,
}

impl Dist {
    fn of(mut v: Vec<f64>) -> Self {
        if v.is_empty() {
            return Self {
                median: f64::NAN,
                p95: f64::NAN,
                max: f64::NAN,
            };
        }
        v.sort_by(f64::total_cmp);
        let rank = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            median: rank(0.5),
            p95: rank(0.95),
            max: v[v.len() - 1],
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    pub algorithm: Algorithm,
    pub runs: usize,
    pub inside: usize,
    /// Largest μ over both joints and all scenarios, and the scenario it came from.
    pub worst_mu: f64,
    pub worst_mu_index: u64,
    pub rmse: [Dist; 2],
    /// Scenario indices that left the bounds (or became non-finite), ascending.
    pub failures: Vec<u64>,
    /// Scenario indices whose run became non-finite.
    pub non_finite: Vec<u64>,
    /// Per fault class: runs and runs inside.
    pub by_class: Vec<(FaultClass, usize, usize)>,
    /// Largest |u_F| the controller output over all scenarios, N.
    pub peak_u_f: f64,
    /// Largest |u_F| the law commanded before the output limit, N.
    pub peak_u_f_raw: f64,
    /// Runs in which the output limit clamped at least one sample.
    pub output_limited_runs: usize,
}

impl Stats {
    pub fn fraction_inside(&self) -> f64 {
        self.inside as f64 / self.runs.max(1) as f64
    }
}

pub fn stats(records: &[Record], algorithm: Algorithm) -> Stats {
    let mine: Vec<&Record> = records
        .iter()
        .filter(|r| r.algorithm == algorithm)
        .collect();
    // Runs that failed (an error row) count as runs outside the bounds and add no numbers.
    let ran: Vec<(&Record, &Results)> = mine
        .iter()
        .filter_map(|r| r.results().map(|x| (*r, x)))
        .collect();
    let (mut worst_mu, mut worst_mu_index) = (f64::NEG_INFINITY, 0);
    for (r, _) in &ran {
        let mu = r.worst_mu().expect("a run with results");
        if mu > worst_mu {
            (worst_mu, worst_mu_index) = (mu, r.draw.index);
        }
    }
    let by_class = FaultClass::ALL
        .iter()
        .map(|&c| {
            let of: Vec<_> = mine.iter().filter(|r| r.draw.class == c).collect();
            (c, of.len(), of.iter().filter(|r| r.inside()).count())
        })
        .collect();
    Stats {
        algorithm,
        runs: mine.len(),
        inside: mine.iter().filter(|r| r.inside()).count(),
        worst_mu,
        worst_mu_index,
        rmse: [
            Dist::of(ran.iter().map(|(_, x)| x.rmse_theta).collect()),
            Dist::of(ran.iter().map(|(_, x)| x.rmse_phi).collect()),
        ],
        failures: mine
            .iter()
            .filter(|r| !r.inside())
            .map(|r| r.draw.index)
            .collect(),
        non_finite: ran
            .iter()
            .filter(|(_, x)| x.non_finite_at.is_some())
            .map(|(r, _)| r.draw.index)
            .collect(),
        by_class,
        peak_u_f: ran
            .iter()
            .map(|(_, x)| x.peak_u_f[0].max(x.peak_u_f[1]))
            .fold(0.0, f64::max),
        peak_u_f_raw: ran
            .iter()
            .map(|(_, x)| x.peak_u_f_raw[0].max(x.peak_u_f_raw[1]))
            .fold(0.0, f64::max),
        output_limited_runs: ran
            .iter()
            .filter(|(_, x)| x.samples_output_limited > 0)
            .count(),
    }
}

fn opt(x: Option<f64>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

/// One column of a CSV file the simulator writes: its header name, unit (empty for a count, a
/// flag or a dimensionless number) and meaning. docs/reference/campaign-csv.md is generated
/// from these declarations and the headers are written from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Column {
    pub name: &'static str,
    pub unit: &'static str,
    pub description: &'static str,
}

const fn col(name: &'static str, unit: &'static str, description: &'static str) -> Column {
    Column {
        name,
        unit,
        description,
    }
}

/// The columns of `campaign.csv`, in order: the draw of the scenario, then its results (empty
/// when the run failed, which `error` explains).
pub const CAMPAIGN_COLUMNS: [Column; 31] = [
    col("index", "", "Scenario number k, 0 … N−1"),
    col(
        "seed",
        "",
        "The scenario's own seed, derived from the campaign's --seed and k",
    ),
    col("class", "", "Fault class: persistent, recovering or stuck"),
    col(
        "algorithm",
        "",
        "Controller of this run: aftc, pid or afftc",
    ),
    col(
        "rho1",
        "",
        "Gain fault ρ₁ of actuator 1 (θ) after the onset",
    ),
    col(
        "rho2",
        "",
        "Gain fault ρ₂ of actuator 2 (φ) after the onset",
    ),
    col("bias1", "N", "Bias fault ς₁ of actuator 1 after the onset"),
    col("bias2", "N", "Bias fault ς₂ of actuator 2 after the onset"),
    col("onset", "s", "Fault onset time"),
    col(
        "end",
        "s",
        "End of a recovering fault; empty for the other classes",
    ),
    col(
        "stuck_joint",
        "",
        "The stuck actuator (1 θ, 2 φ) of a stuck scenario; empty otherwise",
    ),
    col(
        "disturbance_scale",
        "",
        "Factor on every amplitude of the paper's disturbance d",
    ),
    col(
        "mass_factor",
        "",
        "True masses and inertias = nominal × mass_factor",
    ),
    col(
        "inside",
        "",
        "true when e₁ stayed inside (k_b, k_c) at every sample and the run stayed finite",
    ),
    col("samples", "", "Samples of the run, t₀ … t_end"),
    col(
        "samples_outside",
        "",
        "Samples with e₁ on or outside (k_b, k_c)",
    ),
    col(
        "first_exit_time",
        "s",
        "First sample time with e₁ outside; empty if the bounds always held",
    ),
    col(
        "max_mu1",
        "",
        "Largest normalised error μ₁ over the run (≥ 1: a bound was reached)",
    ),
    col("max_mu2", "", "Largest normalised error μ₂ over the run"),
    col("rmse_theta", "rad", "√(mean e₁₁²) over all samples"),
    col("rmse_phi", "rad", "√(mean e₁₂²) over all samples"),
    col(
        "peak_u_f1",
        "N",
        "Peak |u_F1| the controller output (within its output limit when that is on)",
    ),
    col("peak_u_f2", "N", "Peak |u_F2| the controller output"),
    col(
        "peak_u_f_raw1",
        "N",
        "Peak |u_F1| of the law's command before the output limit",
    ),
    col(
        "peak_u_f_raw2",
        "N",
        "Peak |u_F2| of the law's command before the output limit",
    ),
    col(
        "samples_output_limited",
        "",
        "Samples whose output the output limit clamped on at least one joint",
    ),
    col(
        "samples_saturated",
        "",
        "Samples whose output exceeded the plant's actuator limit",
    ),
    col(
        "barrier_clamps",
        "",
        "Samples where a barrier had to be clamped",
    ),
    col(
        "observer_unstable",
        "",
        "AFTC samples whose observer gain Λ = Ψ′(e₂) was ≤ 0",
    ),
    col(
        "non_finite_at",
        "s",
        "First time a state, force or signal became NaN or infinite; empty if none did",
    ),
    col(
        "error",
        "",
        "Why the run failed (the result columns are then empty); empty for a run that ran",
    ),
];

/// The columns of summary.csv, one row per controller.
pub const SUMMARY_COLUMNS: [Column; 17] = [
    col("algorithm", "", "Controller: aftc, pid or afftc"),
    col("runs", "", "Scenarios run with this controller"),
    col("inside", "", "Runs with inside = true in campaign.csv"),
    col("fraction_inside", "", "inside / runs"),
    col(
        "worst_mu",
        "",
        "Largest μ over both joints and all scenarios",
    ),
    col("worst_mu_index", "", "The scenario of worst_mu"),
    col(
        "rmse_theta_median",
        "rad",
        "Median of rmse_theta over the runs that ran",
    ),
    col(
        "rmse_theta_p95",
        "rad",
        "95th percentile (nearest rank) of rmse_theta",
    ),
    col("rmse_theta_max", "rad", "Largest rmse_theta"),
    col("rmse_phi_median", "rad", "Median of rmse_phi"),
    col(
        "rmse_phi_p95",
        "rad",
        "95th percentile (nearest rank) of rmse_phi",
    ),
    col("rmse_phi_max", "rad", "Largest rmse_phi"),
    col(
        "peak_u_f",
        "N",
        "Largest |u_F| the controller output, both joints, all scenarios",
    ),
    col(
        "peak_u_f_raw",
        "N",
        "Largest |u_F| the law commanded before the output limit",
    ),
    col(
        "output_limited_runs",
        "",
        "Runs in which the output limit clamped at least one sample",
    ),
    col("non_finite", "", "Runs that became non-finite"),
    col(
        "failures",
        "",
        "Indices of the scenarios outside the bounds (or failed), ascending, space-separated",
    ),
];

/// The header line of a CSV with `columns`, newline included.
pub fn header(columns: &[Column]) -> String {
    let names: Vec<&str> = columns.iter().map(|c| c.name).collect();
    names.join(",") + "\n"
}

/// The header line of `campaign.csv`, from [`CAMPAIGN_COLUMNS`].
pub static CSV_HEADER: LazyLock<String> = LazyLock::new(|| header(&CAMPAIGN_COLUMNS));

/// One row per scenario × algorithm: the draw, then the results. Floats in shortest
/// round-trip form, so the CSV holds the exact numbers (and `parse` reads them back).
pub fn records_csv(records: &[Record]) -> String {
    let mut out = CSV_HEADER.clone();
    for r in records {
        out.push_str(&record_row(r));
    }
    out
}

/// An error message as one CSV field: no separators, quotes or line breaks.
pub fn csv_field(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            ',' => ';',
            '"' => '\'',
            c if c.is_control() => ' ',
            c => c,
        })
        .collect()
}

/// One line of `campaign.csv`, with its newline. A failed run leaves the result columns empty
/// and says why in `error`.
pub fn record_row(r: &Record) -> String {
    let d = &r.draw;
    let mut out = format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},",
        d.index,
        d.seed,
        d.class.name(),
        r.algorithm.name(),
        d.rho[0],
        d.rho[1],
        d.bias[0],
        d.bias[1],
        d.onset,
        opt(d.end),
        d.stuck_joint.map(|j| j.to_string()).unwrap_or_default(),
        d.disturbance_scale,
        d.mass_factor,
        r.inside(),
    );
    match &r.outcome {
        Ok(x) => {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},",
                x.samples,
                x.samples_outside_bounds,
                opt(x.first_exit_time),
                x.max_mu[0],
                x.max_mu[1],
                x.rmse_theta,
                x.rmse_phi,
                x.peak_u_f[0],
                x.peak_u_f[1],
                x.peak_u_f_raw[0],
                x.peak_u_f_raw[1],
                x.samples_output_limited,
                x.samples_saturated,
                x.barrier_clamps,
                x.observer_unstable,
                opt(x.non_finite_at),
            );
        }
        Err(e) => {
            let _ = writeln!(out, "{}{}", ",".repeat(16), csv_field(e));
        }
    }
    out
}

fn indices(v: &[u64]) -> String {
    v.iter().map(u64::to_string).collect::<Vec<_>>().join(" ")
}

/// One row per algorithm.
pub fn summary_csv(stats: &[Stats]) -> String {
    let mut out = header(&SUMMARY_COLUMNS);
    for s in stats {
        let [a, b] = &s.rmse;
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            s.algorithm.name(),
            s.runs,
            s.inside,
            s.fraction_inside(),
            s.worst_mu,
            s.worst_mu_index,
            a.median,
            a.p95,
            a.max,
            b.median,
            b.p95,
            b.max,
            s.peak_u_f,
            s.peak_u_f_raw,
            s.output_limited_runs,
            s.non_finite.len(),
            indices(&s.failures),
        );
    }
    out
}

/// Failures listed in full up to this many; beyond, the CSV has them all.
const LIST: usize = 30;

/// The printed table: per algorithm, then per fault class, then the failing indices.
pub fn summary_markdown(config: &Config, stats: &[Stats]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Campaign: {} scenarios, seed {}, {} s each.\n",
        config.n, config.seed, config.t_end
    );
    out.push_str(
        "| algorithm | inside the bounds | worst μ (scenario) | RMSE θ median / p95 / max (rad) \
         | RMSE φ median / p95 / max (rad) | peak output \\|u_F\\| (N) \
         | peak law command \\|u_F\\| (N) | runs at the output limit | non-finite |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for s in stats {
        let [a, b] = &s.rmse;
        let _ = writeln!(
            out,
            "| {} | {} of {} ({:.1} %) | {:.3} ({}) | {:.3e} / {:.3e} / {:.3e} | {:.3e} / {:.3e} / {:.3e} | {:.1} | {:.3e} | {} | {} |",
            s.algorithm.name().to_uppercase(),
            s.inside,
            s.runs,
            100.0 * s.fraction_inside(),
            s.worst_mu,
            s.worst_mu_index,
            a.median,
            a.p95,
            a.max,
            b.median,
            b.p95,
            b.max,
            s.peak_u_f,
            s.peak_u_f_raw,
            s.output_limited_runs,
            s.non_finite.len(),
        );
    }
    out.push_str("\nInside the bounds, by fault class:\n\n| algorithm |");
    for c in FaultClass::ALL {
        let _ = write!(out, " {} |", c.name());
    }
    out.push_str("\n|---|---|---|---|\n");
    for s in stats {
        let _ = write!(out, "| {} |", s.algorithm.name().to_uppercase());
        for (_, runs, inside) in &s.by_class {
            let _ = write!(out, " {inside} of {runs} |");
        }
        out.push('\n');
    }
    out.push_str("\nScenarios that left the bounds:\n\n");
    for s in stats {
        let shown = &s.failures[..s.failures.len().min(LIST)];
        let more = s.failures.len() - shown.len();
        let _ = writeln!(
            out,
            "- {} ({}): {}{}",
            s.algorithm.name().to_uppercase(),
            s.failures.len(),
            if shown.is_empty() {
                "none".into()
            } else {
                indices(shown)
            },
            if more > 0 {
                format!(" … and {more} more (summary.csv)")
            } else {
                String::new()
            },
        );
    }
    out
}
