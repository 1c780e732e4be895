//! Reads `campaign.csv` back into records, so the summaries are built from the file alone
//! whichever way its rows were run (threads here, or Dask tasks on other machines). Every row
//! is checked against the draw it claims to be, so a file of another seed or duration is
//! refused instead of summarised.

use std::str::FromStr;

use super::draw::{Draw, FaultClass};
use super::report::{CAMPAIGN_COLUMNS, CSV_HEADER};
use super::{Config, Record};
use crate::control::Algorithm;
use crate::sim::Results;

const COLUMNS: usize = CAMPAIGN_COLUMNS.len();

/// The fields of one row, read left to right.
struct Fields<'a> {
    it: std::str::Split<'a, char>,
    line: usize,
    column: usize,
}

impl<'a> Fields<'a> {
    fn raw(&mut self) -> &'a str {
        self.column += 1;
        self.it.next().unwrap_or("")
    }

    fn name(&self) -> &'static str {
        CAMPAIGN_COLUMNS
            .get(self.column - 1)
            .map_or("?", |c| c.name)
    }

    fn get<T: FromStr>(&mut self) -> Result<T, String> {
        let s = self.raw();
        s.parse().map_err(|_| {
            format!(
                "line {}: {} = {s:?} is not a valid value",
                self.line,
                self.name()
            )
        })
    }

    fn opt<T: FromStr>(&mut self) -> Result<Option<T>, String> {
        if self.it.clone().next() == Some("") {
            self.raw();
            Ok(None)
        } else {
            self.get().map(Some)
        }
    }

    fn pair<T: FromStr>(&mut self) -> Result<[T; 2], String> {
        Ok([self.get()?, self.get()?])
    }
}

/// The records of `text` (a whole `campaign.csv`) in file order, checked against scenario
/// `index` of `seed` for runs of `t_end` seconds.
pub fn records(text: &str, seed: u64, t_end: f64) -> Result<Vec<Record>, String> {
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER.trim_end()) {
        return Err("line 1: not the header of a campaign.csv".into());
    }
    lines
        .enumerate()
        .map(|(i, line)| row(line, i + 2, seed, t_end))
        .collect()
}

fn row(line: &str, number: usize, seed: u64, t_end: f64) -> Result<Record, String> {
    let columns = line.split(',').count();
    if columns != COLUMNS {
        return Err(format!(
            "line {number}: {columns} columns, a campaign row has {COLUMNS}"
        ));
    }
    let mut f = Fields {
        it: line.split(','),
        line: number,
        column: 0,
    };
    let index: u64 = f.get()?;
    let draw_seed: u64 = f.get()?;
    let class = f.raw();
    let class = FaultClass::ALL
        .into_iter()
        .find(|c| c.name() == class)
        .ok_or_else(|| format!("line {number}: class = {class:?} is not a fault class"))?;
    let name = f.raw();
    let algorithm = Algorithm::from_name(name)
        .ok_or_else(|| format!("line {number}: algorithm = {name:?} is not a controller"))?;
    let draw = Draw {
        index,
        seed: draw_seed,
        class,
        rho: f.pair()?,
        bias: f.pair()?,
        onset: f.get()?,
        end: f.opt()?,
        stuck_joint: f.opt()?,
        disturbance_scale: f.get()?,
        mass_factor: f.get()?,
    };
    let expected = Draw::new(seed, index, t_end);
    if draw != expected {
        return Err(format!(
            "line {number}: not scenario {index} of seed {seed} with {t_end} s runs \
             (another --seed or --duration?)"
        ));
    }
    let inside: bool = f.get()?;
    let samples: Option<u64> = f.opt()?;
    let record = match samples {
        None => {
            for _ in 0..15 {
                f.raw();
            }
            Record {
                draw,
                algorithm,
                outcome: Err(f.raw().to_string()),
            }
        }
        Some(samples) => {
            let results = Results {
                algorithm: algorithm.name().to_string(),
                samples,
                samples_outside_bounds: f.get()?,
                first_exit_time: f.opt()?,
                max_mu: f.pair()?,
                rmse_theta: f.get()?,
                rmse_phi: f.get()?,
                peak_u_f: f.pair()?,
                peak_u_f_raw: f.pair()?,
                samples_output_limited: f.get()?,
                samples_saturated: f.get()?,
                barrier_clamps: f.get()?,
                observer_unstable: f.get()?,
                non_finite_at: f.opt()?,
            };
            Record {
                draw,
                algorithm,
                outcome: Ok(results),
            }
        }
    };
    if record.inside() != inside {
        return Err(format!(
            "line {number}: inside = {inside} disagrees with the row's results"
        ));
    }
    Ok(record)
}

/// The campaign the records are: N = the number of scenarios, the controllers in the order of
/// the first scenario's rows. Refuses a file that is not every scenario 0 … N−1 with every
/// controller, in order (a campaign with chunks still missing).
pub fn config(records: &[Record], seed: u64, t_end: f64) -> Result<Config, String> {
    let first = records.first().map_or(0, |r| r.draw.index);
    let algorithms: Vec<Algorithm> = records
        .iter()
        .take_while(|r| r.draw.index == first)
        .map(|r| r.algorithm)
        .collect();
    if records.is_empty() || first != 0 {
        return Err("the campaign has no scenario 0".into());
    }
    let per = algorithms.len();
    for (i, r) in records.iter().enumerate() {
        let (k, a) = ((i / per) as u64, algorithms[i % per]);
        if (r.draw.index, r.algorithm) != (k, a) {
            return Err(format!(
                "line {}: scenario {} {} where scenario {k} {} belongs (missing or misordered rows)",
                i + 2,
                r.draw.index,
                r.algorithm.name(),
                a.name()
            ));
        }
    }
    if !records.len().is_multiple_of(per) {
        return Err(format!(
            "the last scenario has {} of its {per} controllers",
            records.len() % per
        ));
    }
    Ok(Config {
        n: (records.len() / per) as u64,
        seed,
        t_end,
        algorithms,
    })
}
