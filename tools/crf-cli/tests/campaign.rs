//! The robustness campaign: what AFTC does when the bound is lost (finite forces, `bound_ok`
//! false while outside, true again after re-entry), the draw ranges, and reproducibility from
//! the seed for any thread count, through the library and through `crf campaign`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crf::control::Algorithm;
use crf::control::aftc::AftcParams;
use crf::sim::campaign::{self, Config, Draw, FaultClass, draw, output, parse, report};
use crf::sim::{self, Scenario};

/// The drift check the library's tests use for their generated files (std only).
#[path = "../../../tests/support/regenerate.rs"]
mod regenerate;

/// The paper scenario with the φ actuator stuck (ρ₂ = 0) for 1.5 s from 10 s: only ς₂ = 0.8 N
/// reaches φ against the 5 sin t disturbance, so e₁ leaves the funnel, and comes back once the
/// actuator works again.
fn stuck_phi() -> Scenario {
    let mut s = Scenario {
        t_end: 20.0,
        ..Scenario::default()
    };
    let f = &mut s.plant.faults;
    f.stuck = true;
    f.stuck_joint = 2;
    f.stuck_start = 10.0;
    f.stuck_duration = 1.5;
    s
}

/// (t, bound_ok, inside by our own test of e₁ against k_b, k_c) at every sample.
fn trace(s: &Scenario) -> (Vec<(f64, bool, bool)>, sim::Summary) {
    let mut out = Vec::new();
    let summary = sim::run(s, |row| {
        let c = &row.control;
        assert!(
            c.u_f.iter().all(|u| u.is_finite()),
            "u_F = {:?} at t = {}",
            c.u_f,
            row.t
        );
        let e1 = row.q - c.q_d;
        let inside = (0..2).all(|i| c.k_b[i] < e1[i] && e1[i] < c.k_c[i]);
        out.push((row.t, c.bound_ok, inside));
    })
    .unwrap();
    (out, summary)
}

#[test]
fn aftc_losing_the_bound_stays_finite_flags_it_and_recovers() {
    let (rows, summary) = trace(&stuck_phi());
    assert_eq!(summary.results.non_finite_at, None);
    assert_eq!(rows.len(), 20001, "the run went to the end");
    for &(t, ok, inside) in &rows {
        assert_eq!(
            ok, inside,
            "bound_ok = {ok} but e1 inside = {inside} at t = {t}"
        );
    }
    let exit = rows
        .iter()
        .find(|r| !r.1)
        .expect("e1 must leave the funnel")
        .0;
    assert!(
        (10.0..11.5).contains(&exit),
        "exit at {exit} s, inside the stuck window"
    );
    let last_out = rows.iter().rev().find(|r| !r.1).unwrap().0;
    assert!(last_out < 15.0, "still outside at {last_out} s");
    assert!(
        rows.iter().filter(|r| r.0 > last_out).all(|r| r.1),
        "back inside from {last_out} s to the end"
    );
    assert!(summary.results.samples_outside_bounds > 0);
    assert!(summary.results.max_mu[1] >= 1.0);
}

#[test]
fn without_the_anti_windup_the_same_exit_winds_the_command_up() {
    // The failure the anti-windup removes: the observer absorbs u_F − sat(u_F) and (28) feeds
    // it back, so the command grows far beyond anything the barrier term alone commands.
    let mut s = stuck_phi();
    s.controller.aftc = AftcParams {
        anti_windup: false,
        ..AftcParams::default()
    };
    let off = sim::run(&s, |_| {}).unwrap().results;
    let on = sim::run(&stuck_phi(), |_| {}).unwrap().results;
    // The law's command: the output limit (on by default) caps what the controller emits.
    let peak = |r: &sim::Results| r.peak_u_f_raw[0].max(r.peak_u_f_raw[1]);
    assert!(
        off.non_finite_at.is_some()
            || (peak(&off) > 100.0 * peak(&on)
                && off.samples_outside_bounds > 3 * on.samples_outside_bounds),
        "anti-windup off: peak {} N, outside {}; on: peak {} N, outside {}",
        peak(&off),
        off.samples_outside_bounds,
        peak(&on),
        on.samples_outside_bounds
    );
}

#[test]
fn the_observer_gain_guard_is_c1_and_exact_in_range() {
    for p in [
        AftcParams::default(),
        AftcParams {
            psi: crf::control::aftc::PsiForm::P3,
            ..AftcParams::default()
        },
    ] {
        let b = p.psi_linear;
        let (lo, hi) = (0.25 * b, 25.0_f64.max(b));
        let mut prev: Option<(f64, f64, f64)> = None;
        let mut e = -8.0;
        while e <= 8.0 {
            let x = nalgebra::Vector2::new(e, e);
            let (g, gs) = p.psi_guarded(&x);
            let (r, rs) = p.psi(&x);
            assert!(gs[0] >= lo && gs[0] <= hi, "slope {} at e2 = {e}", gs[0]);
            if rs[0] >= lo && rs[0] <= hi {
                assert_eq!((g[0], gs[0]), (r[0], rs[0]), "changed in range at {e}");
            }
            if let Some((e0, g0, s0)) = prev {
                // Ψ is the integral of the guarded slope: trapezoid over the small step.
                let step = (g[0] - g0) - 0.5 * (gs[0] + s0) * (e - e0);
                assert!(step.abs() < 1e-6, "{:?}: Ψ jumps by {step} at {e}", p.psi);
            }
            prev = Some((e, g[0], gs[0]));
            e += 1e-3;
        }
    }
}

#[test]
fn draws_stay_in_their_ranges_and_cover_every_class() {
    let in_range = |x: f64, r: (f64, f64)| r.0 <= x && x < r.1;
    let mut classes = [0; 3];
    for k in 0..3000 {
        let d = Draw::new(5, k, 60.0);
        assert!(d.rho.iter().all(|&x| in_range(x, draw::RHO)), "{d:?}");
        assert!(d.bias.iter().all(|&x| in_range(x, draw::BIAS)), "{d:?}");
        assert!(in_range(d.onset, draw::ONSET));
        assert!(in_range(d.disturbance_scale, draw::DISTURBANCE_SCALE));
        assert!(in_range(d.mass_factor, draw::MASS_FACTOR));
        assert_eq!(d.end.is_some(), d.class == FaultClass::Recovering);
        assert_eq!(d.stuck_joint.is_some(), d.class == FaultClass::Stuck);
        if let Some(end) = d.end {
            assert!(end > d.onset);
        }
        classes[FaultClass::ALL.iter().position(|c| *c == d.class).unwrap()] += 1;
        // Every draw is a valid scenario for every algorithm.
        for a in Algorithm::ALL {
            d.scenario(5, 60.0, a).validate().unwrap();
        }
    }
    // Half persistent, a quarter each: a 3000-draw count within 5 % of that.
    let share = classes.map(|c| c as f64 / 3000.0);
    assert!(
        (share[0] - 0.5).abs() < 0.05 && (share[1] - 0.25).abs() < 0.05,
        "{share:?}"
    );
    assert_eq!(Draw::new(5, 17, 60.0), Draw::new(5, 17, 60.0));
    assert_ne!(Draw::new(5, 17, 60.0), Draw::new(6, 17, 60.0));
}

#[test]
fn the_campaign_is_the_same_for_any_thread_count_and_changes_with_the_seed() {
    let config = |seed| Config {
        n: 6,
        seed,
        t_end: 3.0,
        algorithms: Algorithm::ALL.to_vec(),
    };
    let csv =
        |seed, jobs| report::records_csv(&campaign::run_campaign(&config(seed), jobs).unwrap());
    let one = csv(11, 1);
    assert_eq!(one.lines().count(), 1 + 6 * 3);
    assert_eq!(one, csv(11, 2), "1 vs 2 threads");
    assert_eq!(one, csv(11, 3), "again, 3 threads");
    assert_ne!(one, csv(12, 2), "another seed, another campaign");
    // A record is the scenario run alone.
    let records = campaign::run_campaign(&config(11), 2).unwrap();
    let r = &records[3 * 4 + 1];
    assert_eq!((r.draw.index, r.algorithm), (4, Algorithm::Pid));
    let alone = sim::run(
        &Draw::new(11, 4, 3.0).scenario(11, 3.0, Algorithm::Pid),
        |_| {},
    )
    .unwrap()
    .results;
    assert_eq!(r.outcome, Ok(alone));
}

#[test]
fn summary_statistics_match_the_records() {
    let config = Config {
        n: 9,
        seed: 2,
        t_end: 3.0,
        algorithms: vec![Algorithm::Aftc, Algorithm::Pid],
    };
    let records = campaign::run_campaign(&config, 2).unwrap();
    for a in [Algorithm::Aftc, Algorithm::Pid] {
        let s = report::stats(&records, a);
        let mine: Vec<_> = records
            .iter()
            .filter(|r| r.algorithm == a)
            .map(|r| (r, r.results().unwrap()))
            .collect();
        assert_eq!(s.runs, 9);
        assert_eq!(
            s.inside,
            mine.iter()
                .filter(|(_, x)| x.samples_outside_bounds == 0)
                .count()
        );
        let worst = mine.iter().map(|(_, x)| x.max_mu[0].max(x.max_mu[1]));
        assert_eq!(s.worst_mu, worst.fold(f64::MIN, f64::max));
        let mut rmse: Vec<f64> = mine.iter().map(|(_, x)| x.rmse_phi).collect();
        rmse.sort_by(f64::total_cmp);
        // Nearest rank on 9 values: the median is the 5th, p95 and max the 9th.
        assert_eq!(
            (s.rmse[1].median, s.rmse[1].p95, s.rmse[1].max),
            (rmse[4], rmse[8], rmse[8])
        );
        let failures: Vec<u64> = mine
            .iter()
            .filter(|(r, _)| !r.inside())
            .map(|(r, _)| r.draw.index)
            .collect();
        assert_eq!(s.failures, failures);
    }
}

fn crf() -> Command {
    Command::new(env!("CARGO_BIN_EXE_crf"))
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("crf-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn campaign_cli(out: &Path, jobs: &str) {
    let o = crf()
        .args([
            "campaign",
            "--n",
            "15",
            "--seed",
            "2026",
            "--duration",
            "4",
            "--jobs",
            jobs,
        ])
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8(o.stdout).unwrap();
    assert_eq!(
        table,
        std::fs::read_to_string(out.join("summary.md")).unwrap()
    );
    assert!(table.contains("| AFTC |") && table.contains("| PID |") && table.contains("| AFFTC |"));
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// One CSV field of a campaign row by column name.
fn field<'a>(header: &str, row: &'a str, name: &str) -> &'a str {
    let i = header.split(',').position(|h| h == name).unwrap();
    row.split(',').nth(i).unwrap()
}

#[test]
fn cli_campaign_is_reproducible_and_its_scenario_files_rerun_it() {
    let (a, b) = (tmp("a"), tmp("b"));
    campaign_cli(&a, "2");
    campaign_cli(&b, "1");
    for f in ["campaign.csv", "summary.csv", "summary.md"] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}: 2 threads vs 1");
    }
    let csv = read(a.join("campaign.csv"));
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 15 * 3);

    // Every AFTC failure has its scenario file, and it reproduces the row exactly.
    for row in rows
        .iter()
        .filter(|r| field(header, r, "algorithm") == "aftc")
    {
        let k = field(header, row, "index");
        let file = a.join("failures").join(format!("aftc-{k}.toml"));
        assert_eq!(
            field(header, row, "inside") == "false",
            file.exists(),
            "scenario {k}"
        );
    }
    // --only K writes K's scenario for each controller; crf simulate reruns it bit for bit.
    let k = 7;
    let o = crf()
        .args([
            "campaign",
            "--seed",
            "2026",
            "--duration",
            "4",
            "--only",
            &k.to_string(),
        ])
        .arg("--out")
        .arg(&a)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for alg in ["aftc", "pid", "afftc"] {
        let file = a.join(format!("scenario-{k}-{alg}.toml"));
        let o = crf()
            .arg("simulate")
            .arg("--scenario")
            .arg(&file)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let summary: toml::Table = String::from_utf8(o.stdout).unwrap().parse().unwrap();
        let results = summary["results"].as_table().unwrap();
        let row = rows
            .iter()
            .find(|r| {
                field(header, r, "index") == k.to_string() && field(header, r, "algorithm") == alg
            })
            .unwrap();
        for name in ["rmse_theta", "rmse_phi"] {
            let csv_value: f64 = field(header, row, name).parse().unwrap();
            assert_eq!(results[name].as_float().unwrap(), csv_value, "{alg} {name}");
        }
        let outside = results["samples_outside_bounds"].as_integer().unwrap();
        assert_eq!(outside.to_string(), field(header, row, "samples_outside"));
    }
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn cli_campaign_rejects_bad_arguments() {
    let err = |args: &[&str]| {
        let o = crf().arg("campaign").args(args).output().unwrap();
        assert!(!o.status.success());
        String::from_utf8(o.stderr).unwrap()
    };
    let out = tmp("bad");
    let o = out.to_str().unwrap();
    assert!(err(&["--n", "3", "--out", o]).contains("--seed"));
    // clap's wording: "invalid value 'x' for '--n <N>'": the flag and the value.
    let e = err(&["--n", "x", "--seed", "1", "--out", o]);
    assert!(e.contains("'--n <N>'") && e.contains("'x'"), "{e}");
    assert!(err(&["--n", "3", "--seed", "1", "--out", o, "--jobs", "0"]).contains("--jobs 0"));
    assert!(
        err(&[
            "--n",
            "3",
            "--seed",
            "1",
            "--out",
            o,
            "--controllers",
            "lqr"
        ])
        .contains("lqr")
    );
    assert!(
        err(&["--n", "3", "--seed", "1", "--out", o, "--duration", "-1"]).contains("--duration")
    );
}

#[test]
fn campaign_csv_reads_back_into_the_same_records() {
    let config = Config {
        n: 4,
        seed: 3,
        t_end: 2.0,
        algorithms: vec![Algorithm::Pid, Algorithm::Aftc],
    };
    let records = campaign::run_campaign(&config, 2).unwrap();
    let csv = report::records_csv(&records);
    let back = parse::records(&csv, 3, 2.0).unwrap();
    assert_eq!(back, records);
    assert_eq!(parse::config(&back, 3, 2.0).unwrap(), config);
    // Another seed or duration, a lost row, a damaged value: refused, with the line.
    let e = parse::records(&csv, 4, 2.0).unwrap_err();
    assert!(e.starts_with("line 2: not scenario 0 of seed 4"), "{e}");
    assert!(parse::records(&csv, 3, 3.0).is_err());
    let mut lines: Vec<&str> = csv.lines().collect();
    lines.remove(4);
    let short = lines.join("\n");
    let e = parse::config(&parse::records(&short, 3, 2.0).unwrap(), 3, 2.0).unwrap_err();
    assert!(
        e.starts_with("line 5: scenario 2 pid where scenario 1 aftc"),
        "{e}"
    );
    let e = parse::records(&csv.replacen(",pid,", ",pid,x", 1), 3, 2.0).unwrap_err();
    assert!(e.starts_with("line 2: rho1 = \"x"), "{e}");
}

#[test]
fn a_scenario_that_fails_is_a_row_not_the_end_of_the_campaign() {
    // t_end = -1 passes the draw but not the scenario's validation: every run fails inside.
    let config = Config {
        n: 3,
        seed: 9,
        t_end: -1.0,
        algorithms: vec![Algorithm::Aftc],
    };
    let records = campaign::run_campaign(&config, 2).unwrap();
    assert_eq!(records.len(), 3);
    for r in &records {
        let e = r.outcome.as_ref().unwrap_err();
        assert!(e.contains("t_end") && e.contains("-1"), "{e}");
        assert!(!r.inside());
    }
    let csv = report::records_csv(&records);
    let row = csv.lines().nth(1).unwrap();
    let header = report::CSV_HEADER.trim_end();
    assert_eq!(field(header, row, "inside"), "false");
    assert_eq!(field(header, row, "rmse_theta"), "");
    assert!(field(header, row, "error").contains("t_end"), "{row}");
    assert_eq!(parse::records(&csv, 9, -1.0).unwrap(), records);
    let s = report::stats(&records, Algorithm::Aftc);
    assert_eq!(
        (s.runs, s.inside, s.failures.clone()),
        (3, 0, vec![0, 1, 2])
    );
}

#[test]
fn cli_report_rebuilds_the_summaries_from_campaign_csv_byte_for_byte() {
    let (a, b) = (tmp("report-a"), tmp("report-b"));
    campaign_cli(&a, "2");
    std::fs::create_dir_all(&b).unwrap();
    std::fs::copy(a.join("campaign.csv"), b.join("campaign.csv")).unwrap();
    let report = |seed: &str| {
        crf()
            .args(["campaign", "report"])
            .arg(b.join("campaign.csv"))
            .args(["--seed", seed, "--duration", "4"])
            .output()
            .unwrap()
    };
    let o = report("2026");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        String::from_utf8(o.stdout).unwrap(),
        read(a.join("summary.md"))
    );
    for f in ["summary.csv", "summary.md"] {
        assert_eq!(read(a.join(f)), read(b.join(f)), "{f}");
    }
    let names = |d: &Path| {
        let mut v: Vec<_> = std::fs::read_dir(d.join("failures"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        v.sort();
        v
    };
    assert!(!names(&a).is_empty());
    assert_eq!(names(&a), names(&b));
    for f in names(&a) {
        assert_eq!(
            read(a.join("failures").join(&f)),
            read(b.join("failures").join(&f))
        );
    }
    let o = report("2027");
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8(o.stderr).unwrap();
    assert!(
        e.contains("campaign.csv: line 2: not scenario 0 of seed 2027"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn files_are_written_whole_or_not_at_all() {
    let dir = tmp("atomic");
    std::fs::create_dir_all(&dir).unwrap();
    output::write_atomic(&dir.join("x.csv"), "one\n").unwrap();
    output::write_atomic(&dir.join("x.csv"), "two\n").unwrap();
    assert_eq!(read(dir.join("x.csv")), "two\n");
    // No temporary file is left beside it.
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    assert!(output::write_atomic(&dir.join("missing/x.csv"), "x").is_err());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The files a campaign writes have the declared columns: their header lines are the names of
/// `CAMPAIGN_COLUMNS` and `SUMMARY_COLUMNS`, and every row has as many fields.
#[test]
fn written_csv_headers_are_the_declared_columns() {
    let config = Config {
        n: 2,
        seed: 5,
        t_end: 0.5,
        algorithms: vec![Algorithm::Aftc, Algorithm::Pid],
    };
    let records = campaign::run_campaign(&config, 1).unwrap();
    let dir = tmp("declared-columns");
    std::fs::create_dir_all(&dir).unwrap();
    output::write_campaign(&dir, &config, &records).unwrap();
    for (file, columns) in [
        ("campaign.csv", &report::CAMPAIGN_COLUMNS[..]),
        ("summary.csv", &report::SUMMARY_COLUMNS[..]),
    ] {
        let text = read(dir.join(file));
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let names: Vec<&str> = columns.iter().map(|c| c.name).collect();
        assert_eq!(header, names, "{file}");
        for line in lines {
            assert_eq!(line.split(',').count(), names.len(), "{file}: {line}");
        }
    }
}

/// docs/reference/campaign-csv.md against the Markdown generated from the column declarations;
/// with CRF_REGENERATE=1 (`make generate`) the file is written first.
#[test]
fn checked_in_csv_reference_matches_the_column_declarations() {
    regenerate::check_file(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/reference/campaign-csv.md"),
        &crf::sim::pages::campaign_csv_page(),
    );
}
