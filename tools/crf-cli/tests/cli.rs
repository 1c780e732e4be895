//! The command-line program: `crf simulate` writes the CSV and prints the summary; the clap
//! front end: --version, per-subcommand --help, errors naming the bad argument, completions,
//! and every flag of the hand parser it replaced still accepted.

use std::path::PathBuf;
use std::process::{Command, Output};

/// The drift check the library's tests use for their generated files (std only).
#[path = "../../../tests/support/regenerate.rs"]
mod regenerate;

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

fn run(args: &[&str]) -> Output {
    crf().args(args).output().unwrap()
}

fn stdout(o: &Output) -> String {
    String::from_utf8(o.stdout.clone()).unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8(o.stderr.clone()).unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("crf-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn version_is_the_cargo_version() {
    let v = env!("CARGO_PKG_VERSION");
    // clap names a subcommand's version after the subcommand.
    for (args, expected) in [
        (&["--version"][..], format!("crf {v}\n")),
        (&["-V"], format!("crf {v}\n")),
        (&["campaign", "--version"], format!("crf-campaign {v}\n")),
    ] {
        let o = run(args);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        assert_eq!(stdout(&o), expected, "{args:?}");
    }
}

#[test]
fn every_subcommand_has_its_own_help_listing_its_flags() {
    let cases: [(&str, &[&str]); 4] = [
        (
            "simulate",
            &[
                "--scenario",
                "--controller",
                "--t-end",
                "--out",
                "--summary",
            ],
        ),
        ("scenario", &[]),
        (
            "campaign",
            &[
                "--n",
                "--seed",
                "--out",
                "--jobs",
                "--duration",
                "--controllers",
                "--only",
            ],
        ),
        ("completions", &["bash", "zsh", "fish"]),
    ];
    for (sub, flags) in cases {
        let o = run(&[sub, "--help"]);
        assert!(o.status.success(), "{sub}: {}", stderr(&o));
        let help = stdout(&o);
        assert!(
            help.contains(&format!("Usage: crf {sub}")),
            "{sub}:\n{help}"
        );
        for flag in flags {
            assert!(help.contains(flag), "{sub} --help lacks {flag}:\n{help}");
        }
        // `crf help SUB` is the same page.
        assert_eq!(stdout(&run(&["help", sub])), help, "crf help {sub}");
    }
    let top = stdout(&run(&["--help"]));
    for sub in ["simulate", "scenario", "campaign", "completions"] {
        assert!(top.contains(sub), "crf --help lacks {sub}:\n{top}");
    }
    // The possible controllers are listed where they are accepted.
    assert!(stdout(&run(&["simulate", "--help"])).contains("aftc, pid, afftc"));
}

#[test]
fn a_bad_command_line_names_the_argument_and_exits_2() {
    let cases: [(&[&str], &[&str]); 7] = [
        (&["simulate", "--bogus"], &["'--bogus'"]),
        (
            &["simulate", "--controler", "pid"],
            &["'--controler'", "--controller"],
        ),
        (
            &["simulate", "--t-end", "soon"],
            &["'--t-end <SECONDS>'", "'soon'"],
        ),
        (&["simulate", "--out"], &["'--out <RUN.csv>'"]),
        (&["frobnicate"], &["'frobnicate'"]),
        (&["completions", "tcsh"], &["'tcsh'", "bash"]),
        (
            &[
                "campaign", "--n", "3", "--seed", "1", "--out", "x", "--jobs", "many",
            ],
            &["'--jobs <J>'", "'many'"],
        ),
    ];
    for (args, needles) in cases {
        let o = run(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        for needle in needles {
            assert!(e.contains(needle), "{args:?}: no {needle} in\n{e}");
        }
    }
    // No command at all: the help, on stderr, and a failure.
    let o = run(&[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("campaign") && stdout(&o).is_empty());
    // The range checks clap cannot express read the same and exit the same.
    let o = run(&[
        "campaign",
        "--n",
        "3",
        "--seed",
        "1",
        "--out",
        "x",
        "--duration",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--duration 0"), "{}", stderr(&o));
    // A run that fails (here the scenario validation) is status 1, not a usage error.
    let o = run(&["simulate", "--t-end", "-1"]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn completions_cover_the_subcommands_and_flags() {
    let o = run(&["completions", "bash"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = stdout(&o);
    assert!(
        script.contains("complete -F _crf"),
        "not a bash completion:\n{script}"
    );
    for word in [
        "simulate",
        "scenario",
        "campaign",
        "completions",
        "--controllers",
        "--t-end",
        "afftc",
    ] {
        assert!(script.contains(word), "bash completion lacks {word}");
    }
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let o = run(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        assert!(stdout(&o).contains("campaign"), "{shell}");
    }
}

/// What bash offers after `words` (the last one being completed), from the script
/// `crf completions bash` prints; None where there is no bash.
fn bash_completes(words: &[&str]) -> Option<Vec<String>> {
    let quoted: Vec<String> = words.iter().map(|w| format!("'{w}'")).collect();
    let n = words.len();
    // bash calls the function with the command name, the word being completed and the one
    // before it, with COMP_WORDS / COMP_CWORD set; the same here.
    let script = format!(
        "source <(\"$CRF\" completions bash) || exit 3\n\
         COMP_WORDS=({}); COMP_CWORD={}\n\
         _crf crf {} {}\n\
         printf '%s\\n' \"${{COMPREPLY[@]}}\"",
        quoted.join(" "),
        n - 1,
        quoted[n - 1],
        quoted[n - 2],
    );
    let o = Command::new("bash")
        .arg("-c")
        .arg(script)
        .env("CRF", env!("CARGO_BIN_EXE_crf"))
        .output()
        .ok()?;
    assert!(o.status.success(), "{}", stderr(&o));
    Some(stdout(&o).lines().map(String::from).collect())
}

#[test]
fn bash_completion_completes_commands_flags_and_controllers() {
    let Some(commands) = bash_completes(&["crf", "camp"]) else {
        eprintln!("no bash: skipped");
        return;
    };
    assert_eq!(commands, ["campaign"]);
    assert_eq!(
        bash_completes(&["crf", "campaign", "--contr"]).unwrap(),
        ["--controllers"]
    );
    assert_eq!(
        bash_completes(&["crf", "simulate", "--controller", ""]).unwrap(),
        ["aftc", "pid", "afftc"]
    );
}

#[test]
fn scenario_prints_the_default_scenario() {
    let o = run(&["scenario"]);
    assert!(o.status.success());
    assert_eq!(stdout(&o), crf::sim::Scenario::default().to_toml());
}

#[test]
fn every_simulate_flag_is_accepted() {
    let dir = tmp("flags");
    let scenario = dir.join("s.toml");
    let text = crf::sim::Scenario::default()
        .to_toml()
        .replace("t_end = 60.0", "t_end = 7.0");
    assert!(text.contains("t_end = 7.0"));
    std::fs::write(&scenario, text).unwrap();
    let (csv, summary) = (dir.join("run.csv"), dir.join("summary.toml"));
    // Overrides win over the file whatever their order; the last of a repeated flag wins;
    // controller names are case-insensitive, as with the hand parser.
    let o = crf()
        .args([
            "simulate",
            "--t-end",
            "9",
            "--controller",
            "PID",
            "--scenario",
        ])
        .arg(&scenario)
        .args(["--t-end", "0.05", "--out"])
        .arg(&csv)
        .arg("--summary")
        .arg(&summary)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let table: toml::Table = stdout(&o).parse().unwrap();
    assert_eq!(table["scenario"]["t_end"].as_float(), Some(0.05));
    assert_eq!(table["results"]["algorithm"].as_str(), Some("pid"));
    assert_eq!(table["results"]["samples"].as_integer(), Some(51));
    assert_eq!(std::fs::read_to_string(&summary).unwrap(), stdout(&o));
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 52);
    // Without the overrides the file's own t_end is used.
    let o = crf()
        .arg("simulate")
        .arg("--scenario")
        .arg(&scenario)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let table: toml::Table = stdout(&o).parse().unwrap();
    assert_eq!(table["scenario"]["t_end"].as_float(), Some(7.0));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_campaign_flag_is_accepted() {
    let dir = tmp("campaign");
    let o = crf()
        .args([
            "campaign",
            "--n",
            "2",
            "--seed",
            "5",
            "--jobs",
            "1",
            "--duration",
            "0.2",
        ])
        .args(["--controllers", "aftc,PID", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(dir.join("campaign.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "{csv}");
    assert!(csv.contains(",pid,") && !csv.contains(",afftc,"), "{csv}");
    assert_eq!(
        stdout(&o),
        std::fs::read_to_string(dir.join("summary.md")).unwrap()
    );
    // --only needs no --n.
    let o = crf()
        .args([
            "campaign",
            "--seed",
            "5",
            "--duration",
            "0.2",
            "--only",
            "1",
        ])
        .args(["--controllers", "afftc", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("scenario-1-afftc.toml").exists());
    assert!(!dir.join("scenario-1-aftc.toml").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// The binary's clap definition, compiled into this test as well.
#[path = "../src/cli.rs"]
#[allow(dead_code)]
mod crf_cli;

/// docs/reference/cli.md against the page generated from the binary's clap definition; with
/// CRF_REGENERATE=1 (`make generate`) the file is written first. Every command that the
/// built binary's `crf --help` lists has its section.
#[test]
fn checked_in_cli_reference_matches_the_clap_definition() {
    use clap::CommandFactory;
    let generated = reference::page(crf_cli::Cli::command());
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/reference/cli.md");
    regenerate::check_file(&path, &generated);
    let help = String::from_utf8(crf().arg("--help").output().unwrap().stdout).unwrap();
    let commands: Vec<&str> = help
        .lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert!(commands.len() >= 4, "{help}");
    for c in commands {
        assert!(
            generated.contains(&format!("\n## `crf {c}`\n")),
            "no section for {c}"
        );
    }
}

/// docs/reference/cli.md from the clap definition: per command (depth first, hidden ones left
/// out) its description, usage and a table of its arguments.
mod reference {
    use std::fmt::Write;

    use clap::Arg;

    /// Text for a Markdown table cell: one line, with `|` escaped.
    fn cell(s: &str) -> String {
        s.split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
            .replace('|', "\\|")
    }

    fn name(arg: &Arg) -> String {
        let id = arg.get_id().as_str().to_uppercase();
        if arg.is_positional() {
            let value = arg
                .get_value_names()
                .and_then(|v| v.first())
                .map_or(id, |v| v.to_string());
            return format!("`{value}`");
        }
        let mut names = Vec::new();
        if let Some(c) = arg.get_short() {
            names.push(format!("`-{c}`"));
        }
        if let Some(l) = arg.get_long() {
            names.push(format!("`--{l}`"));
        }
        names.join(", ")
    }

    fn value(arg: &Arg) -> String {
        if !arg.get_action().takes_values() {
            return String::new();
        }
        let possible: Vec<String> = arg
            .get_possible_values()
            .iter()
            .filter(|v| !v.is_hide_set())
            .map(|v| format!("`{}`", v.get_name()))
            .collect();
        if !possible.is_empty() {
            return possible.join(", ");
        }
        if arg.is_positional() {
            return String::new();
        }
        let names: Vec<String> = match arg.get_value_names() {
            Some(v) => v.iter().map(|n| n.to_string()).collect(),
            None => vec![arg.get_id().as_str().to_uppercase()],
        };
        format!("`{}`", names.join(" "))
    }

    /// The arguments of `cmd`; `--help` and `--version` only at the top (every command has them).
    fn arguments(out: &mut String, cmd: &clap::Command, top: bool) {
        let common = |a: &Arg| matches!(a.get_id().as_str(), "help" | "version");
        let args: Vec<&Arg> = cmd
            .get_arguments()
            .filter(|a| !a.is_hide_set() && (top || !common(a)))
            .collect();
        if args.is_empty() {
            return;
        }
        out.push_str("| argument | value | required | description |\n");
        out.push_str("| --- | --- | --- | --- |\n");
        for a in args {
            let help = a.get_long_help().or(a.get_help()).map(|h| h.to_string());
            let mut help = cell(&help.unwrap_or_default());
            let mut add = |text: String| {
                if !help.is_empty() && !help.ends_with('.') {
                    help.push('.');
                }
                if !help.is_empty() {
                    help.push(' ');
                }
                help.push_str(&text);
            };
            if let Some(d) = a.get_value_delimiter() {
                add(format!("Several values separated by `{d}`."));
            }
            if a.is_ignore_case_set() {
                add("Any case.".to_string());
            }
            let required = if a.is_required_set() { "yes" } else { "" };
            let _ = writeln!(out, "| {} | {} | {required} | {help} |", name(a), value(a),);
        }
    }

    fn command(out: &mut String, cmd: &mut clap::Command, path: &str) {
        let _ = write!(out, "\n## `{path}`\n\n");
        let about = cmd
            .get_long_about()
            .or(cmd.get_about())
            .map(|a| a.to_string());
        if let Some(about) = about {
            // Paragraphs as written; lines within one joined.
            for para in about.split("\n\n") {
                let _ = write!(out, "{}\n\n", cell(para));
            }
        }
        let usage = cmd.render_usage().to_string();
        let usage: Vec<&str> = usage
            .trim_start_matches("Usage: ")
            .lines()
            .map(str::trim)
            .collect();
        let _ = write!(out, "```text\n{}\n```\n\n", usage.join("\n"));
        arguments(out, cmd, !path.contains(' '));
        let subs: Vec<String> = cmd
            .get_subcommands()
            .filter(|s| !s.is_hide_set() && s.get_name() != "help")
            .map(|s| s.get_name().to_string())
            .collect();
        for name in subs {
            let sub = cmd.find_subcommand_mut(&name).expect("listed");
            command(out, sub, &format!("{path} {name}"));
        }
    }

    pub fn page(mut cmd: clap::Command) -> String {
        cmd.build();
        let mut out = String::from(
            "# Command-line reference\n\n\
             <!-- Generated from the clap definition of tools/crf-cli/src/cli.rs by \
             `make generate`; tools/crf-cli/tests/cli.rs fails when this file differs. -->\n\n\
             Every command and option of `crf`, as `crf --help` and `crf COMMAND --help` print \
             them; every command also takes `-h`/`--help` and `-V`/`--version`. How to use \
             them, the exit status and the shell completions: [the command line](../cli.md).\n",
        );
        let name = cmd.get_name().to_string();
        command(&mut out, &mut cmd, &name);
        out
    }
}
