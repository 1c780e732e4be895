//! The files of a campaign: `campaign.csv`, then `summary.csv`, `summary.md` and `failures/`
//! built from it. Each file is written to a temporary name and renamed, so a reader (or a
//! resumed run) never sees half a file.

use std::path::Path;

use super::{Config, Draw, Record, parse, report};
use crate::control::Algorithm;

/// Writes `text` to `path` through a temporary file in the same directory and a rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let name = path
        .file_name()
        .ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let tmp = path.with_file_name(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `summary.csv`, `summary.md` and, for every scenario AFTC fails,
/// `failures/aftc-INDEX.toml` into `dir`; returns the markdown table.
pub fn write_summaries(dir: &Path, config: &Config, records: &[Record]) -> Result<String, String> {
    let stats: Vec<_> = config
        .algorithms
        .iter()
        .map(|&a| report::stats(records, a))
        .collect();
    write_atomic(&dir.join("summary.csv"), &report::summary_csv(&stats))?;
    let table = report::summary_markdown(config, &stats);
    write_atomic(&dir.join("summary.md"), &table)?;
    let aftc: Vec<u64> = stats
        .iter()
        .filter(|s| s.algorithm == Algorithm::Aftc)
        .flat_map(|s| s.failures.iter().copied())
        .collect();
    let failures = dir.join("failures");
    if !aftc.is_empty() {
        std::fs::create_dir_all(&failures).map_err(|e| format!("{}: {e}", failures.display()))?;
    }
    for k in aftc {
        let (seed, t_end) = (config.seed, config.t_end);
        let s = Draw::new(seed, k, t_end).scenario(seed, t_end, Algorithm::Aftc);
        write_atomic(&failures.join(format!("aftc-{k}.toml")), &s.to_toml())?;
    }
    Ok(table)
}

/// Writes every file of a finished campaign into `dir`; returns the markdown table.
pub fn write_campaign(dir: &Path, config: &Config, records: &[Record]) -> Result<String, String> {
    write_atomic(&dir.join("campaign.csv"), &report::records_csv(records))?;
    write_summaries(dir, config, records)
}

/// `crf campaign report`: reads `campaign.csv` (of the campaign with `seed` and runs of `t_end`
/// seconds) and writes the summaries beside it; returns the markdown table.
pub fn report_file(csv: &Path, seed: u64, t_end: f64) -> Result<String, String> {
    let p = csv.display();
    let text = std::fs::read_to_string(csv).map_err(|e| format!("{p}: {e}"))?;
    let records = parse::records(&text, seed, t_end).map_err(|e| format!("{p}: {e}"))?;
    let config = parse::config(&records, seed, t_end).map_err(|e| format!("{p}: {e}"))?;
    let dir = csv.parent().filter(|d| !d.as_os_str().is_empty());
    write_summaries(dir.unwrap_or(Path::new(".")), &config, &records)
}
