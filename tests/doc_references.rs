//! Every reference into the documentation resolves, and nothing points outside the repository.
//!
//! The one citation syntax, in code, model descriptions, FMU documentation and docs alike, is
//! `docs/PAGE.md`, optionally followed by `#slug` (a GitHub heading anchor) or by section numbers
//! `§N` (`docs/equations.md §8`, `§8.1`, `§3-§8, §11, §12`), where N is the number a heading of
//! that page starts with (`## 8. Nonlinear disturbance observer`, `### 8.1 Reading R2`). This test
//! walks the repository's tracked text files and fails on:
//! - a citation of a page that does not exist under docs/, or of a section number or anchor that
//!   no heading of that page carries;
//! - a relative Markdown link in README.md or docs/*.md to a missing file, or to a missing
//!   heading of a Markdown file;
//! - any path into the sibling folder the paper reconstruction used to live in (".." + "/shared"),
//!   and the citation forms from before docs/ existed (the bare spec and model.md sections).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The headings of one Markdown page: GitHub anchors and leading section numbers.
#[derive(Default, Debug)]
struct Headings {
    slugs: BTreeSet<String>,
    numbers: BTreeSet<String>,
}

/// GitHub's anchor for a heading: lower case, letters, digits, `-` and `_` kept, spaces to `-`,
/// everything else dropped; a repeated anchor gets `-1`, `-2`, ….
fn slug(text: &str) -> String {
    let mut s = String::new();
    for c in text.trim().chars() {
        if c.is_alphanumeric() || c == '-' || c == '_' {
            s.extend(c.to_lowercase());
        } else if c == ' ' {
            s.push('-');
        }
    }
    s
}

/// Lines of a Markdown text outside fenced code blocks, with their 1-based line numbers.
fn prose_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut fenced = false;
    text.lines().enumerate().filter_map(move |(n, l)| {
        if l.trim_start().starts_with("```") {
            fenced = !fenced;
            return None;
        }
        (!fenced).then_some((n + 1, l))
    })
}

fn headings(text: &str) -> Headings {
    let mut h = Headings::default();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for (_, line) in prose_lines(text) {
        let level = line.chars().take_while(|c| *c == '#').count();
        if level == 0 || level > 6 || !line[level..].starts_with(' ') {
            continue;
        }
        let title = line[level..].trim();
        let base = slug(title);
        let n = seen.entry(base.clone()).or_insert(0);
        h.slugs.insert(if *n == 0 {
            base.clone()
        } else {
            format!("{base}-{n}")
        });
        *n += 1;
        let number: String = title
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        let rest = &title[number.len()..];
        let number = number.trim_end_matches('.');
        if !number.is_empty() && rest.starts_with(' ') {
            h.numbers.insert(number.to_string());
        }
    }
    h
}

/// Section numbers cited right after a page name: ` §8`, ` §3-§8, §11, §12`, ` §2 to §13`.
fn section_numbers(after: &str) -> Vec<String> {
    let mut out = Vec::new();
    let Some(mut rest) = after.strip_prefix(" §") else {
        return out;
    };
    loop {
        rest = rest.trim_start_matches('§');
        let mut number: String = rest
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '.')
            .collect();
        rest = &rest[number.len()..];
        while number.ends_with('.') {
            number.pop();
        }
        if number.is_empty() {
            break;
        }
        out.push(number);
        let next = ["-§", "–§", ", §", " to §", " and §", "/§"]
            .iter()
            .find_map(|sep| rest.strip_prefix(sep));
        match next {
            Some(r) => rest = r,
            None => break,
        }
    }
    out
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// The repository as (path, text) for every tracked file that is UTF-8 text, and the headings of
/// every docs/*.md page (keyed by file name) and of every other Markdown file (keyed by path).
struct Repo {
    files: Vec<(String, String)>,
    pages: BTreeMap<String, Headings>,
    markdown: BTreeMap<String, Headings>,
    exists: BTreeSet<String>,
}

impl Repo {
    fn new(files: Vec<(String, Option<String>)>) -> Self {
        let mut exists = BTreeSet::new();
        let mut texts = Vec::new();
        let mut pages = BTreeMap::new();
        let mut markdown = BTreeMap::new();
        for (path, text) in files {
            // A folder exists when a file below it does.
            let mut p = Path::new(&path);
            while let Some(parent) = p.parent() {
                if parent.as_os_str().is_empty() {
                    break;
                }
                exists.insert(parent.to_string_lossy().into_owned());
                p = parent;
            }
            exists.insert(path.clone());
            let Some(text) = text else { continue };
            if path.ends_with(".md") {
                let h = headings(&text);
                if let Some(name) = path.strip_prefix("docs/").filter(|n| !n.contains('/')) {
                    pages.insert(name.to_string(), headings(&text));
                }
                markdown.insert(path.clone(), h);
            }
            texts.push((path, text));
        }
        Repo {
            files: texts,
            pages,
            markdown,
            exists,
        }
    }

    /// Every broken reference, as "path:line: what".
    fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let shared = ["..", "/shared"].concat();
        let old_spec = ["spec", " §"].concat();
        for (path, text) in &self.files {
            let is_markdown_doc = path == "README.md" || path.starts_with("docs/");
            // This file's own examples cite made-up pages and bare names on purpose.
            let own = path == "tests/doc_references.rs";
            for (n, line) in text.lines().enumerate() {
                let at = format!("{path}:{}", n + 1);
                if line.contains(&shared) {
                    out.push(format!("{at}: refers to {shared}, outside the repository"));
                }
                if line.contains(&old_spec) {
                    out.push(format!(
                        "{at}: old citation `{old_spec}`; cite docs/equations.md §N"
                    ));
                }
                // The old form is a section of a bare `model.md`; links to `model.md` in
                // Markdown fixtures and file names are not citations.
                if !is_markdown_doc && !own {
                    for (i, _) in line.match_indices("model.md §") {
                        if !line[..i].ends_with("docs/") {
                            out.push(format!("{at}: bare model.md; cite docs/model.md §N"));
                        }
                    }
                }
                if !own {
                    self.citations(&at, line, &mut out);
                }
            }
            if is_markdown_doc && path.ends_with(".md") {
                self.links(path, text, &mut out);
            }
        }
        out
    }

    /// `docs/PAGE.md`, `docs/PAGE.md#slug` and `docs/PAGE.md §N` in one line.
    fn citations(&self, at: &str, line: &str, out: &mut Vec<String>) {
        for (i, _) in line.match_indices("docs/") {
            if line[..i]
                .chars()
                .next_back()
                .is_some_and(|c| is_name_char(c) || c == '/' || c == '.')
            {
                continue; // fmu/docs/…, not a citation of the docs folder
            }
            let rest = &line[i + 5..];
            let name_len = rest.find(|c: char| !is_name_char(c)).unwrap_or(rest.len());
            let Some(after) = rest[name_len..].strip_prefix(".md") else {
                continue; // docs/img/…, docs/*.md: not a page citation
            };
            if name_len == 0 {
                continue;
            }
            let page = format!("{}.md", &rest[..name_len]);
            let Some(h) = self.pages.get(&page) else {
                out.push(format!("{at}: cites docs/{page}, which does not exist"));
                continue;
            };
            if let Some(anchor) = after.strip_prefix('#') {
                let a: String = anchor
                    .chars()
                    .take_while(|c| is_name_char(*c) || c.is_alphanumeric())
                    .collect();
                if !h.slugs.contains(&a) {
                    out.push(format!("{at}: docs/{page} has no heading #{a}"));
                }
            }
            for s in section_numbers(after) {
                if !h.numbers.contains(&s) {
                    out.push(format!("{at}: docs/{page} has no section §{s}"));
                }
            }
        }
    }

    /// Relative Markdown links `[text](target)` and `![alt](target)` outside code blocks.
    fn links(&self, path: &str, text: &str, out: &mut Vec<String>) {
        let dir = Path::new(path).parent().unwrap_or(Path::new(""));
        for (n, line) in prose_lines(text) {
            let mut rest = line;
            while let Some(i) = rest.find("](") {
                rest = &rest[i + 2..];
                let end = rest.find(')').unwrap_or(rest.len());
                let target = rest[..end].split_whitespace().next().unwrap_or("");
                rest = &rest[end..];
                if target.contains("://") || target.starts_with("mailto:") {
                    continue;
                }
                let at = format!("{path}:{n}: link ({target})");
                let (file, anchor) = match target.split_once('#') {
                    Some((f, a)) => (f, Some(a)),
                    None => (target, None),
                };
                let resolved = if file.is_empty() {
                    path.to_string()
                } else {
                    match normalise(&dir.join(file)) {
                        Some(p) => p,
                        None => {
                            out.push(format!("{at}: leaves the repository"));
                            continue;
                        }
                    }
                };
                if !self.exists.contains(&resolved) {
                    out.push(format!("{at}: {resolved} does not exist"));
                    continue;
                }
                if let (Some(a), Some(h)) = (anchor, self.markdown.get(&resolved))
                    && !h.slugs.contains(a)
                {
                    out.push(format!("{at}: {resolved} has no heading #{a}"));
                }
            }
        }
    }
}

/// `a/b/../c` → `a/c`; None when the path climbs above the repository root.
fn normalise(p: &Path) -> Option<String> {
    let mut parts: Vec<String> = Vec::new();
    for c in p.components() {
        match c {
            std::path::Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
            std::path::Component::ParentDir => {
                parts.pop()?;
            }
            std::path::Component::CurDir => {}
            _ => return None,
        }
    }
    let s = parts.join("/");
    Some(s.trim_end_matches('/').to_string())
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The tracked files and the new ones git does not ignore (git ls-files), each with its text
/// when it is UTF-8. Outside a git checkout (a source tarball), the files below the root minus
/// the build and tool folders.
fn tracked() -> Vec<(String, Option<String>)> {
    let listed = Command::new("git")
        .args([
            "ls-files",
            "-z",
            "--cached",
            "--others",
            "--exclude-standard",
        ])
        .current_dir(root())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| {
            String::from_utf8(o.stdout)
                .expect("UTF-8 file names")
                .split('\0')
                .filter(|p| !p.is_empty())
                .map(str::to_string)
                .collect::<Vec<_>>()
        });
    let paths = listed.unwrap_or_else(|| {
        let mut out = Vec::new();
        walk(&root(), "", &mut out);
        out
    });
    paths
        .into_iter()
        .filter(|p| root().join(p).is_file()) // deleted in the work tree
        .map(|p| {
            let text = std::fs::read(root().join(&p))
                .ok()
                .and_then(|b| String::from_utf8(b).ok());
            (p, text)
        })
        .collect()
}

fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>) {
    const SKIP: [&str; 6] = [
        ".git",
        "target",
        ".venv",
        ".tools",
        "results",
        "__pycache__",
    ];
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let rel = format!("{prefix}{name}");
        let path = e.path();
        if path.is_dir() {
            if !SKIP.contains(&name.as_str()) {
                walk(&path, &format!("{rel}/"), out);
            }
        } else if !name.ends_with(".fmu") && !name.ends_with(".ssp") {
            out.push(rel);
        }
    }
}

#[test]
fn every_reference_into_docs_resolves_and_none_leaves_the_repository() {
    let files = tracked();
    assert!(
        files.iter().any(|(p, _)| p == "docs/equations.md"),
        "docs/equations.md is tracked"
    );
    let repo = Repo::new(files);
    let problems = repo.problems();
    assert!(
        problems.is_empty(),
        "{} broken references:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn the_code_cites_the_docs() {
    // The check above must have something to check: the code cites sections of docs/.
    let repo = Repo::new(tracked());
    let cited = repo
        .files
        .iter()
        .filter(|(p, _)| p.starts_with("src/") || p.starts_with("modelDescription/"))
        .map(|(_, t)| {
            t.matches("docs/equations.md §").count() + t.matches("docs/model.md §").count()
        })
        .sum::<usize>();
    assert!(
        cited >= 40,
        "only {cited} section citations in src/ and modelDescription/"
    );
}

fn fake(files: &[(&str, &str)]) -> Repo {
    Repo::new(
        files
            .iter()
            .map(|(p, t)| (p.to_string(), Some(t.to_string())))
            .collect(),
    )
}

#[test]
fn the_checker_catches_each_kind_of_broken_reference() {
    let page =
        "# Eq\n\n## 8. Observer (R2)\n\n### 8.1 Reading R2\n\n```\n## 99. not a heading\n```\n";
    let good = fake(&[
        ("docs/equations.md", page),
        ("docs/img/fig.png.txt", ""),
        (
            "src/a.rs",
            "// docs/equations.md §8, docs/equations.md §8.1 and docs/equations.md#8-observer-r2\n",
        ),
        (
            "README.md",
            "[eq](docs/equations.md#81-reading-r2) ![f](docs/img/fig.png.txt)\n",
        ),
        ("fmu/docs/X.html", "fmu/docs/X.md is not a citation\n"),
    ]);
    assert_eq!(good.problems(), Vec::<String>::new());

    let shared = ["..", "/shared/spec.md"].concat();
    let cases = [
        ("src/a.rs", "// docs/equations.md §9\n".to_string()),
        ("src/a.rs", "// docs/equations.md §8-§99\n".to_string()),
        (
            "src/a.rs",
            "// docs/equations.md §99 (fenced heading)\n".to_string(),
        ),
        ("src/a.rs", "// docs/nowhere.md §1\n".to_string()),
        ("src/a.rs", "// docs/equations.md#8-observer\n".to_string()),
        ("src/a.rs", format!("// see {shared}\n")),
        ("src/a.rs", ["// ", "spec", " §8\n"].concat()),
        ("src/a.rs", "// model.md §3\n".to_string()),
        ("README.md", "[x](docs/missing.md)\n".to_string()),
        (
            "README.md",
            "[x](docs/equations.md#9-nothing)\n".to_string(),
        ),
        (
            "docs/other.md",
            "[x](equations.md#8-observer)\n".to_string(),
        ),
        ("docs/other.md", "[x](../../outside.md)\n".to_string()),
    ];
    for (path, text) in cases {
        let repo = fake(&[("docs/equations.md", page), (path, &text)]);
        assert!(!repo.problems().is_empty(), "not caught: {path}: {text}");
    }
}

#[test]
fn slugs_follow_github() {
    assert_eq!(
        slug("8. Nonlinear disturbance observer: the sign problem"),
        "8-nonlinear-disturbance-observer-the-sign-problem"
    );
    assert_eq!(
        slug("10.1 Why Table 2's PID row"),
        "101-why-table-2s-pid-row"
    );
    assert_eq!(
        slug("6. Pitfalls on the masters' side"),
        "6-pitfalls-on-the-masters-side"
    );
    assert_eq!(
        section_numbers(" §3-§8, §11, §12 and more"),
        ["3", "8", "11", "12"]
    );
    assert_eq!(section_numbers(" §13 step 5"), ["13"]);
    assert_eq!(section_numbers(". §13"), Vec::<String>::new());
}
