//! The command-line program: `crf simulate` writes the CSV and prints the summary.

use std::process::Command;

fn crf() -> Command {
    Command::new(env!("CARGO_BIN_EXE_crf"))
}

#[test]
fn simulate_writes_csv_and_summary() {
    let dir = std::env::temp_dir().join(format!("crf-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("run.csv");
    let summary = dir.join("summary.toml");
    let out = crf()
        .args(["simulate", "--controller", "aftc", "--t-end", "2", "--out"])
        .arg(&csv)
        .arg("--summary")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, crf::sim::csv::COLUMNS);
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 2001);
    assert!(
        (rows[1000][0] - 1.0).abs() < 1e-12,
        "t_1000 = {}",
        rows[1000][0]
    );
    // The printed summary's RMSE is the RMSE of the CSV's e1 columns.
    let e1 = header.iter().position(|c| *c == "e1_1").unwrap();
    let rmse = (rows.iter().map(|r| r[e1] * r[e1]).sum::<f64>() / rows.len() as f64).sqrt();
    let stdout = String::from_utf8(out.stdout).unwrap();
    let table: toml::Table = stdout.parse().unwrap();
    let printed = table["results"]["rmse_theta"].as_float().unwrap();
    assert!(
        (printed - rmse).abs() < 1e-15 * rmse.max(1e-300) + 1e-18,
        "{printed} vs {rmse}"
    );
    assert_eq!(std::fs::read_to_string(&summary).unwrap(), stdout);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_an_error_with_the_reason() {
    let out = crf()
        .args(["simulate", "--controller", "lqr"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("lqr"));
    let out = crf().args(["simulate", "--t-end", "-1"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("t_end = -1"));
}
