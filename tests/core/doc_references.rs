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
//! - any path into the sibling folder that held the paper reconstruction (".." + "/shared"),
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
            let own = path == "tests/core/doc_references.rs";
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

// ---------------------------------------------------------------------------------------------
// No development history in what a user reads.

/// Upstream tools whose version is a commit of theirs: a line that names the tool may give that
/// commit. (tool as the line spells it, case-insensitive; the commit, as a prefix of the hash.)
const TOOL_COMMITS: [(&str, &str); 5] = [
    ("fmusim", "31d7d40"),
    ("Reference-FMUs", "31d7d40"),
    ("FMI Library", "1599ab1"),
    ("fmi-library", "1599ab1"),
    ("FMIL", "1599ab1"),
];

/// How a file's readable text is found.
#[derive(Clone, Copy, PartialEq)]
enum Syntax {
    /// Markdown, XML, HTML: every line is read (Markdown fences tracked for the home-folder rule).
    Prose,
    /// Rust, C, C++: `//` and `/* */` comments outside string and character literals.
    Slashes,
    /// Python: `#` comments and the text of triple-quoted strings (docstrings).
    Python,
    /// Shell and Makefile: `#` comments at a line start or after white space, outside quotes.
    Shell,
}

fn history_syntax(path: &str) -> Option<Syntax> {
    let ext = Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("");
    let top = path.split('/').next().unwrap_or("");
    let code = |e: &str| match e {
        "rs" | "c" | "cpp" | "h" => Some(Syntax::Slashes),
        "py" => Some(Syntax::Python),
        "sh" => Some(Syntax::Shell),
        _ => None,
    };
    match top {
        "README.md" => Some(Syntax::Prose),
        "Makefile" => Some(Syntax::Shell),
        "docs" if ext == "md" => Some(Syntax::Prose),
        "modelDescription" if ext == "xml" => Some(Syntax::Prose),
        "fmu" if path.starts_with("fmu/docs/") && matches!(ext, "html" | "md" | "css") => {
            Some(Syntax::Prose)
        }
        "src" | "tests" | "examples" | "python" | "benches" | "include" => code(ext),
        "scripts" if ext != "tbd" => code(ext),
        _ => None,
    }
}

/// A piece of readable text: its line, the text, and whether it sits in a Markdown code fence.
struct Readable {
    line: usize,
    text: String,
    fenced: bool,
}

/// Comments of Rust/C text, per line; string, raw-string and character literals are code.
fn slash_comments(text: &str, out: &mut Vec<Readable>) {
    let mut block = false;
    // None: code; Some(None): a "…" string; Some(Some(k)): a raw string closed by `"` and k `#`.
    let mut string: Option<Option<usize>> = None;
    for (n, line) in text.lines().enumerate() {
        let c: Vec<char> = line.chars().collect();
        let mut comment = String::new();
        let mut i = 0;
        while i < c.len() {
            if block {
                if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    block = false;
                    comment.push(' ');
                    i += 2;
                } else {
                    comment.push(c[i]);
                    i += 1;
                }
                continue;
            }
            match string {
                Some(None) => {
                    match c[i] {
                        '\\' => i += 1,
                        '"' => string = None,
                        _ => {}
                    }
                    i += 1;
                    continue;
                }
                Some(Some(k)) => {
                    if c[i] == '"' && (1..=k).all(|j| c.get(i + j) == Some(&'#')) {
                        string = None;
                        i += k;
                    }
                    i += 1;
                    continue;
                }
                None => {}
            }
            let ident_before = i > 0 && (c[i - 1].is_alphanumeric() || c[i - 1] == '_');
            match c[i] {
                '/' if c.get(i + 1) == Some(&'/') => {
                    // `///` and `//!` are doc comments: the text starts after them.
                    let text = c[i + 2..].iter().skip_while(|x| **x == '/' || **x == '!');
                    comment.extend(text);
                    break;
                }
                '/' if c.get(i + 1) == Some(&'*') => {
                    block = true;
                    i += 2;
                }
                '"' => {
                    string = Some(None);
                    i += 1;
                }
                'r' if !ident_before => {
                    let k = c[i + 1..].iter().take_while(|x| **x == '#').count();
                    if c.get(i + 1 + k) == Some(&'"') {
                        string = Some(Some(k));
                        i += k + 2;
                    } else {
                        i += 1;
                    }
                }
                '\'' if c.get(i + 1) == Some(&'\\') => {
                    // '\n', '\'', '\u{…}': skip to the closing quote.
                    let end = c[i + 3..].iter().position(|x| *x == '\'');
                    i += end.map_or(1, |e| e + 4);
                }
                '\'' if c.get(i + 2) == Some(&'\'') => i += 3,
                _ => i += 1,
            }
        }
        if !comment.trim().is_empty() {
            out.push(Readable {
                line: n + 1,
                text: comment,
                fenced: false,
            });
        }
    }
}

/// `#` comments (Python: also triple-quoted text), per line.
fn hash_comments(text: &str, python: bool, out: &mut Vec<Readable>) {
    let mut triple: Option<&str> = None;
    for (n, line) in text.lines().enumerate() {
        let mut readable = String::new();
        let mut rest = line;
        let mut quote: Option<char> = None;
        while !rest.is_empty() {
            if let Some(t) = triple {
                match rest.find(t) {
                    Some(e) => {
                        readable.push_str(&rest[..e]);
                        readable.push(' ');
                        rest = &rest[e + 3..];
                        triple = None;
                    }
                    None => {
                        readable.push_str(rest);
                        rest = "";
                    }
                }
                continue;
            }
            let ch = rest.chars().next().expect("not empty");
            let len = ch.len_utf8();
            if let Some(q) = quote {
                if ch == '\\' {
                    rest = rest.get(len + 1..).unwrap_or("");
                    continue;
                }
                if ch == q {
                    quote = None;
                }
            } else if python && (rest.starts_with("\"\"\"") || rest.starts_with("'''")) {
                triple = Some(&rest[..3]);
                rest = &rest[3..];
                continue;
            } else if ch == '"' || ch == '\'' {
                quote = Some(ch);
            } else if ch == '#' {
                let before = line[..line.len() - rest.len()].chars().next_back();
                if python || before.is_none_or(char::is_whitespace) {
                    if !rest.starts_with("#!") {
                        readable.push_str(&rest[1..]);
                    }
                    break;
                }
            }
            rest = &rest[len..];
        }
        if !readable.trim().is_empty() {
            out.push(Readable {
                line: n + 1,
                text: readable,
                fenced: false,
            });
        }
    }
}

/// Function names (`fn name`, `def name`) as words: a test's name is read as prose.
fn function_names(text: &str, out: &mut Vec<Readable>) {
    for (n, line) in text.lines().enumerate() {
        let t = line.trim_start();
        let t = t.strip_prefix("pub ").unwrap_or(t);
        let t = t.strip_prefix("async ").unwrap_or(t);
        let Some(rest) = t.strip_prefix("fn ").or_else(|| t.strip_prefix("def ")) else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .map(|c| if c == '_' { ' ' } else { c })
            .collect();
        out.push(Readable {
            line: n + 1,
            text: name,
            fenced: false,
        });
    }
}

fn readable(path: &str, text: &str) -> Vec<Readable> {
    let mut out = Vec::new();
    match history_syntax(path) {
        None => {}
        Some(Syntax::Prose) => {
            let mut fenced = false;
            for (n, line) in text.lines().enumerate() {
                let fence = line.trim_start().starts_with("```");
                out.push(Readable {
                    line: n + 1,
                    text: line.to_string(),
                    fenced: fenced || fence,
                });
                fenced ^= fence && path.ends_with(".md");
            }
        }
        Some(Syntax::Slashes) => {
            slash_comments(text, &mut out);
            function_names(text, &mut out);
        }
        Some(Syntax::Python) => {
            hash_comments(text, true, &mut out);
            function_names(text, &mut out);
        }
        Some(Syntax::Shell) => hash_comments(text, false, &mut out),
    }
    out
}

/// Start of a word: the text before `i` does not end in a letter, digit or `_`.
fn word_start(s: &str, i: usize) -> bool {
    s[..i]
        .chars()
        .next_back()
        .is_none_or(|c| !c.is_alphanumeric() && c != '_')
}

/// End of a word: the text from `i` does not start with a letter, digit or `_`.
fn word_end(s: &str, i: usize) -> bool {
    s[i..]
        .chars()
        .next()
        .is_none_or(|c| !c.is_alphanumeric() && c != '_')
}

/// Each whole-word occurrence of `word` in `s`, as (start, the text after it).
fn words<'a>(s: &'a str, word: &'a str) -> impl Iterator<Item = (usize, &'a str)> + 'a {
    s.match_indices(word)
        .filter(move |(i, _)| word_start(s, *i) && word_end(s, i + word.len()))
        .map(move |(i, w)| (i, &s[i + w.len()..]))
}

fn starts_with_digit(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_digit())
}

/// The history patterns one piece of readable text matches, by name.
fn history(r: &Readable) -> Vec<&'static str> {
    let l = r.text.to_lowercase();
    let mut hits = Vec::new();
    // An issue number: the word, then a number with or without `#`.
    if ["issue", "issues"].iter().any(|w| {
        words(&l, w).any(|(_, a)| {
            let a = a.strip_prefix(' ').unwrap_or(a);
            starts_with_digit(a.strip_prefix('#').unwrap_or(a))
        })
    }) {
        hits.push("issue number");
    }
    if l.contains("before issue")
        || ["asks", "says", "wants"]
            .iter()
            .any(|v| l.contains(&format!("the issue {v}")))
    {
        hits.push("before issue");
    }
    // "#12" as a reference: after a space, `(` or the line start, and not a heading anchor
    // (`#14-where…`) or a colour (`"#888"`).
    if l.match_indices('#').any(|(i, _)| {
        let digits = l[i + 1..].chars().take_while(char::is_ascii_digit).count();
        let before = l[..i].chars().next_back();
        digits >= 2
            && before.is_none_or(|c| c.is_whitespace() || c == '(')
            && l[i + 1 + digits..]
                .chars()
                .next()
                .is_none_or(|c| !c.is_alphanumeric() && c != '-' && c != '_')
    }) {
        hits.push("#number");
    }
    // A commit hash: 7 to 40 hex digits with a digit and a letter, with "commit", "hash",
    // "checkout" or "main" in the 40 characters before or the 20 after, unless the line names
    // the upstream tool.
    let mut i = 0;
    while i < l.len() {
        let len = l[i..]
            .find(|c: char| !c.is_ascii_alphanumeric())
            .unwrap_or(l.len() - i);
        let token = &l[i..i + len];
        if (7..=40).contains(&len)
            && token.chars().all(|c| c.is_ascii_hexdigit())
            && token.chars().any(|c| c.is_ascii_digit())
            && token.chars().any(|c| c.is_ascii_alphabetic())
        {
            let mut from = i.saturating_sub(40);
            while !l.is_char_boundary(from) {
                from -= 1;
            }
            let mut to = (i + len + 20).min(l.len());
            while !l.is_char_boundary(to) {
                to += 1;
            }
            let near = &l[from..to];
            let tool = TOOL_COMMITS
                .iter()
                .any(|(t, h)| l.contains(&t.to_lowercase()) && token.starts_with(h));
            let git = ["commit", "hash", "checkout", "main"];
            if git.iter().any(|w| near.contains(w)) && !tool {
                hits.push("commit hash");
                break;
            }
        }
        i += len.max(1);
        while i < l.len() && !l.is_char_boundary(i) {
            i += 1;
        }
    }
    // Branch and merge narration.
    const MERGE: [&str; 14] = [
        "been merged",
        "merged `main`",
        "merged main",
        "merged into",
        "after the merge",
        "before the merge",
        "merge commit",
        "on its branch",
        "on this branch",
        "on the branch",
        "main branch",
        "branch `",
        "this branch's",
        "`main`'s",
    ];
    if MERGE.iter().any(|m| l.contains(m)) {
        hits.push("branch or merge narration");
    }
    // Absolute paths of a machine; a dot folder in the home folder (such as a tool's cache) and
    // a home path inside a Markdown fence (a command for the reader's own home) are allowed.
    let absolute = ["/tmp", "/work/", "/home/", "/root/"].iter().any(|p| {
        l.match_indices(p).any(|(i, _)| {
            l[..i]
                .chars()
                .next_back()
                .is_none_or(|c| !c.is_alphanumeric() && !"._-".contains(c))
                && (p.ends_with('/') || word_end(&l, i + p.len()))
        })
    });
    let home = !r.fenced
        && l.match_indices("~/")
            .any(|(i, _)| !l[i + 2..].starts_with('.'));
    if absolute || home {
        hits.push("absolute machine path");
    }
    // The build host, named as the machine the text was written on.
    let this_machine = words(&l, "this").any(|(_, a)| {
        // The word, then "machine", "host" or "VM" as one of the next two words.
        a.split_whitespace().take(2).any(|w| {
            let w = w.trim_end_matches(|c: char| !c.is_alphanumeric());
            let w = w.strip_suffix("'s").unwrap_or(w);
            ["machine", "host", "vm"].contains(&w)
        })
    });
    if this_machine
        || ["measured", "run", "ran", "built", "timed", "installed"]
            .iter()
            .any(|w| {
                words(&l, w).any(|(_, a)| a.strip_prefix(" here").is_some_and(|h| word_end(h, 0)))
            })
    {
        hits.push("this machine");
    }
    // A past state told with "used to" and a verb; the passive ("is used to compute") passes.
    const USED: [&str; 14] = [
        "be", "live", "have", "take", "run", "give", "say", "return", "fail", "pass", "default",
        "need", "keep", "cost",
    ];
    if words(&l, "used to").any(|(i, a)| {
        let before = l[..i].split_whitespace().next_back().unwrap_or("");
        let verb = a
            .trim_start()
            .split(|c: char| !c.is_alphabetic())
            .next()
            .unwrap_or("");
        USED.contains(&verb)
            && !["is", "are", "was", "were", "be", "been", "being"].contains(&before)
    }) {
        hits.push("used to");
    }
    // An old figure beside the new one: a comma or parenthesis, "was" and a number.
    if [", was ", "(was ", "; was "].iter().any(|w| {
        l.match_indices(w)
            .any(|(i, _)| starts_with_digit(&l[i + w.len()..]))
    }) {
        hits.push("was figure");
    }
    // Steps of a plan: "stop" or "step" and a number (a step "of §13" is the algorithm's).
    if words(&l, "stop").any(|(_, a)| a.strip_prefix(' ').is_some_and(starts_with_digit)) {
        hits.push("stop N");
    }
    if words(&l, "step").any(|(_, a)| {
        let a = a.strip_prefix(' ').unwrap_or("");
        let d = a.chars().take_while(char::is_ascii_digit).count();
        d > 0 && a[d..].starts_with(" of") && !a[d..].starts_with(" of §")
    }) {
        hits.push("step N of");
    }
    hits
}

/// Every line with development history, as "path:line: pattern: text".
fn history_problems(files: &[(String, String)]) -> Vec<String> {
    let mut out = Vec::new();
    for (path, text) in files {
        for r in readable(path, text) {
            for p in history(&r) {
                out.push(format!("{path}:{}: {p}: {}", r.line, r.text.trim()));
            }
        }
    }
    out
}

/// Docs, code comments, test names, model descriptions and the FMUs' documentation describe the
/// product as it is: no development history. Read are README.md, docs/**/*.md,
/// modelDescription/**/*.xml and fmu/docs/* as prose (every line), and the comments and function
/// names of src/, tests/, examples/, python/, benches/, include/, scripts/ and the Makefile.
/// CHANGELOG.md is exempt: history belongs there.
///
/// A line fails on: an issue number; `#` and two or more digits as a reference; a commit hash
/// next to "commit" or "hash" (unless the line names an upstream tool of `TOOL_COMMITS`, whose
/// version that commit is); branch or merge narration; an absolute path of a machine (the
/// temporary folder, home folders, the work folder); the build host named as the machine the
/// text was written on; a past state told with "used to"; an old figure beside the new one;
/// and the steps of a plan.
///
/// The rule for paths in code: only comments and docs are read, so a temporary folder that code
/// really uses (a default output folder, a resource location a C host passes) is code and
/// passes; the comment that explains it must not name the path.
#[test]
fn no_development_history_in_docs_comments_or_test_names() {
    let files: Vec<(String, String)> = tracked()
        .into_iter()
        .filter_map(|(p, t)| Some((p, t?)))
        .collect();
    assert!(
        files
            .iter()
            .filter(|(p, _)| history_syntax(p).is_some())
            .count()
            > 150,
        "the files to read were found"
    );
    let problems = history_problems(&files);
    assert!(
        problems.is_empty(),
        "{} lines with development history (describe the product as it is; history goes in \
         the CHANGELOG or the commit message):\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn the_history_check_catches_each_pattern_and_passes_legitimate_text() {
    let check = |path: &str, text: &str| history_problems(&[(path.to_string(), text.to_string())]);
    let caught = [
        ("src/a.rs", "/// What the plant used before issue 14.\n"),
        ("src/a.rs", "let x = 1; // issues 5 and 6\n"),
        ("src/a.rs", "/* see issue #3 */\n"),
        ("src/a.rs", "/* a block\n   comment, issue 7 */\n"),
        ("tests/a.rs", "#[test]\nfn issue_14_holds() {}\n"),
        ("docs/a.md", "Fixed in #123.\n"),
        ("docs/a.md", "The code before the table (commit ed8eddd).\n"),
        ("docs/a.md", "before (main ed8eddd, 25 508 per step)\n"),
        ("docs/a.md", "`main`'s libcrf.so beside this branch's\n"),
        (
            "docs/a.md",
            "not measured: they were installed here already\n",
        ),
        ("docs/a.md", "fmusim, and our own code at commit c9de418\n"),
        ("docs/a.md", "Measured after all of it had been merged.\n"),
        ("docs/a.md", "on the merged `main`\n"),
        ("docs/a.md", "Built on its branch first.\n"),
        ("docs/a.md", "The branch `history` adds it.\n"),
        ("docs/a.md", "`crf campaign --out /tmp/c1000`\n"),
        ("docs/a.md", "```\ncrf campaign --out /tmp/c1000\n```\n"),
        ("docs/a.md", "Cloned into /home/user/src.\n"),
        ("docs/a.md", "The tools sit in ~/src/fmi-library.\n"),
        ("modelDescription/a.xml", "<!-- built in /work/main -->\n"),
        ("docs/a.md", "The cross builds on this machine's 2 cores.\n"),
        ("docs/a.md", "beside other builds on this 2-core machine\n"),
        ("docs/a.md", "built and checked but not run here\n"),
        ("docs/a.md", "0.455 µs, measured here\n"),
        ("docs/a.md", "The FMU used to pass the raw number on.\n"),
        ("docs/a.md", "worst μ 163.102, was 162.965\n"),
        ("docs/a.md", "At stop 3 the table was added.\n"),
        ("docs/a.md", "This is step 2 of the plan.\n"),
        ("scripts/a.py", "x = 1  # the old code, issue 9\n"),
        (
            "tests/python/a.py",
            "\"\"\"Dask campaigns\n(issue 13).\"\"\"\n",
        ),
        ("tests/python/a.py", "def test_what_issue_12_asks():\n"),
        (
            "tests/python/a.py",
            "def test_declares_what_the_issue_asks():\n",
        ),
        ("scripts/a.sh", "# unpacked into /tmp/fmusim.XXXXXX\n"),
        ("Makefile", "all: # measured on this machine\n"),
        ("fmu/docs/A.html", "<p>since issue 14</p>\n"),
    ];
    for (path, text) in caught {
        assert!(!check(path, text).is_empty(), "not caught: {path}: {text}");
    }
    let passes = [
        (
            "src/a.rs",
            "let p = c\"file:///tmp/crf resources/\"; // the host's resources\n",
        ),
        ("src/a.rs", "let s = r#\"// issue 14 in a raw string\"#;\n"),
        ("src/a.rs", "let s = \"// issue 14 in a string\";\n"),
        (
            "src/a.rs",
            "let q = '\"'; // a quote character, then a plain comment\n",
        ),
        (
            "src/a.rs",
            "/// The length used to `*written`; the key is used to be sure.\n",
        ),
        (
            "src/a.rs",
            "/// Deep merge: tables recursively. The Taylor branch for small β.\n",
        ),
        (
            "src/a.rs",
            "let out = std::env::temp_dir(); // the system's temporary folder\n",
        ),
        (
            "tests/c/a.c",
            "f(\"file:///tmp\", 0); /* resource location */\n",
        ),
        (
            "scripts/a.sh",
            "find /tmp -maxdepth 1 -name 'fmusim.*'  # its unpacked folders\n",
        ),
        ("scripts/a.sh", "echo \"$#\" '# not a comment'\n"),
        (
            "docs/a.md",
            "See [§14](#14-where-the-code-departs) and `equations.md#13-x`.\n",
        ),
        ("fmu/docs/A.html", "<rect stroke=\"#444\"/>\n"),
        (
            "docs/a.md",
            "| fmusim (Reference-FMUs, C) | commit 31d7d40 |\n",
        ),
        ("docs/a.md", "| FMI Library | commit 1599ab1 (3.0a5-36) |\n"),
        (
            "scripts/a.sh",
            "# the last commit of its C fmusim, 31d7d40\n",
        ),
        ("docs/a.md", "The tools' cache is `~/.cache/crf-tools`.\n"),
        ("docs/a.md", "```\nmkdir -p ~/src/reference-fmus\n```\n"),
        ("docs/a.md", "Observer anti-windup (step 5 of §13).\n"),
        (
            "docs/a.md",
            "`--stop-time 60`, one step of 1 ms; the GUID is a hash of the XML.\n",
        ),
        ("docs/a.md", "The results folder is target/tmp/out.\n"),
        ("docs/a.md", "The FMUs run on the local machine.\n"),
        ("tests/a.rs", "// this hostile input is refused\n"),
        ("docs/a.md", "## 12. Section\n"),
    ];
    for (path, text) in passes {
        assert_eq!(check(path, text), Vec::<String>::new(), "{path}: {text}");
    }
    // A hash beside "commit" fails when the line does not name its tool.
    assert!(!check("docs/a.md", "our code at commit 31d7d40\n").is_empty());
}

/// The layers the code of `text` reaches up into, as "line: layer": the shared FMI plumbing
/// (`src/fmi`) is handed its models and its logger sink by the adapters and names neither them
/// nor the models. Comments may name them.
fn upward_references(text: &str) -> Vec<String> {
    const ABOVE: [&str; 3] = ["crate::fmi2", "crate::fmi3", "crate::models"];
    text.lines()
        .enumerate()
        .filter_map(|(i, line)| {
            let code = line.split("//").next().unwrap_or("");
            ABOVE
                .iter()
                .find(|layer| code.contains(*layer))
                .map(|layer| format!("{}: {layer}", i + 1))
        })
        .collect()
}

#[test]
fn the_fmi_plumbing_names_no_adapter_and_no_model() {
    let found: Vec<String> = tracked()
        .into_iter()
        .filter(|(p, _)| p.starts_with("src/fmi/") && p.ends_with(".rs"))
        .flat_map(|(p, text)| {
            upward_references(text.as_deref().unwrap_or(""))
                .into_iter()
                .map(move |hit| format!("{p}:{hit}"))
        })
        .collect();
    assert!(
        found.is_empty(),
        "src/fmi reaches up:\n{}",
        found.join("\n")
    );
    assert_eq!(
        upward_references("//! see crate::models\nuse crate::fmi3::types::X; // the adapter\n"),
        ["2: crate::fmi3"],
        "the check itself"
    );
}
