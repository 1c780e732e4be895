//! `crf-fmu package` puts the whole documentation into each FMU's documentation/: index.html,
//! the Markdown pages rendered to HTML with GitHub's heading anchors and their links between
//! each other rewritten, and both licence texts, all linked from index.html. Beside it, each FMU
//! gets terminalsAndIcons/ (FMI 3.0) or model.png (FMI 2.0), and a second run packs the same bytes.

use std::collections::{BTreeSet, HashMap};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const MODEL_MD: &str = "\
# Model of the robot

The discrete-time law is in [the algorithm](equations.md#13-discrete-time-algorithm); the
[kinematics](#11-kinematics-q--theta-phi) come first.

## 1.1 Kinematics: `q = (theta, phi)`

Mass $a_1 * b_2 * c_3$ stays TeX.

| joint | unit |
| --- | --- |
| theta | rad |

## Notes

## Notes
";

const EQUATIONS_MD: &str = "\
# Equations

## 1.3 Discrete-time algorithm

See [the model](model.md), its [kinematics](./model.md#11-kinematics-q--theta-phi) and the
[second notes](model.md#notes-1).

```math
\\dot{\\hat w}_i = -\\Gamma_i\\left[\\phi\\, e_{2i} + \\gamma_i \\lvert e_{2i}\\rvert\\,\\hat w_i\\right]
```

$$\\frac{e}{d} = \\frac{-s}{m s^3 + K_d s^2}$$
";

/// The pages split off the model and the equations, beside model.md and equations.md in the
/// packer's PAGES.
const OTHER_PAGES: [&str; 4] = [
    "model-table",
    "stability",
    "paper-scenario",
    "equations-in-code",
];

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("crf-fmu-doc-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scratch folder holding the two Markdown pages the packer renders, as `docs/` (the default
/// --docs in the current directory, as `make fmu` runs it).
fn with_docs(name: &str) -> PathBuf {
    let dir = tmp(name);
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    std::fs::write(dir.join("docs/model.md"), MODEL_MD).unwrap();
    std::fs::write(dir.join("docs/equations.md"), EQUATIONS_MD).unwrap();
    for stem in OTHER_PAGES {
        let text = format!("# {stem}\n\nBack to [the equations](equations.md), $x_1 = q$.\n");
        std::fs::write(dir.join(format!("docs/{stem}.md")), text).unwrap();
    }
    dir
}

/// [`package`] with no extra argument, which must succeed.
fn packed(cwd: &Path, out: &Path) {
    let o = package(cwd, out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Runs the packer in `cwd` with a stand-in library: the packer copies its bytes after checking
/// that it is an x86-64 ELF file newer than the sources, which a bare ELF header written now is.
fn package(cwd: &Path, out: &Path, extra: &[&str]) -> Output {
    let lib = cwd.join("libcrf.so");
    let mut elf = b"\x7fELF\x02\x01\x01".to_vec();
    elf.resize(64, 0);
    elf[18] = 0x3e; // e_machine = EM_X86_64
    std::fs::write(&lib, elf).unwrap();
    Command::new(env!("CARGO_BIN_EXE_crf-fmu"))
        .current_dir(cwd)
        .arg("package")
        .arg("--lib")
        .arg(&lib)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn documentation(fmu: &Path) -> HashMap<String, String> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut files = HashMap::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).unwrap();
        let name = f.name().unwrap().to_string();
        if let Some(name) = name.strip_prefix("documentation/") {
            let name = name.to_string();
            let mut text = String::new();
            f.read_to_string(&mut text).unwrap();
            files.insert(name, text);
        }
    }
    files
}

/// Every value of `attr="..."` in an HTML text.
fn attributes<'a>(html: &'a str, attr: &str) -> Vec<&'a str> {
    let key = format!("{attr}=\"");
    html.match_indices(&key)
        .map(|(i, _)| {
            let rest = &html[i + key.len()..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect()
}

#[test]
fn every_fmu_documents_itself_with_rendered_pages_and_the_licences() {
    let dir = with_docs("ok");
    let out = dir.join("fmu");
    packed(&dir, &out);

    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    for id in ["ContinuumRobot", "AftcController"] {
        let docs = documentation(&out.join(format!("{id}.fmu")));
        let names: BTreeSet<&str> = docs.keys().map(String::as_str).collect();
        assert_eq!(
            names,
            BTreeSet::from([
                "index.html",
                "model.html",
                "model-table.html",
                "equations.html",
                "stability.html",
                "paper-scenario.html",
                "equations-in-code.html",
                "LICENSE-MIT.txt",
                "LICENSE-APACHE.txt"
            ]),
            "{id}"
        );
        for (file, source) in [
            ("LICENSE-MIT.txt", "LICENSE-MIT"),
            ("LICENSE-APACHE.txt", "LICENSE-APACHE"),
        ] {
            assert_eq!(
                docs[file],
                std::fs::read_to_string(root.join(source)).unwrap(),
                "{id} {file}"
            );
        }
        let index_links = attributes(&docs["index.html"], "href");
        for page in names.iter().filter(|n| **n != "index.html") {
            assert!(index_links.contains(page), "{id}: index.html lacks {page}");
        }

        let model = &docs["model.html"];
        let equations = &docs["equations.html"];
        // GitHub's slugs: lowercase, punctuation dropped, each space a '-', repeats numbered.
        for anchor in [
            "<h1 id=\"model-of-the-robot\">",
            "<h2 id=\"11-kinematics-q--theta-phi\">",
            "<h2 id=\"notes\">",
            "<h2 id=\"notes-1\">",
        ] {
            assert!(
                model.contains(anchor),
                "{id}: model.html lacks {anchor}:\n{model}"
            );
        }
        assert!(equations.contains("<h2 id=\"13-discrete-time-algorithm\">"));
        // Rendered by a Markdown parser: the table, the code span, and math as MathML (no
        // <em> out of its '*'), inline in the text and as blocks from both display syntaxes.
        assert!(model.contains("<table>") && model.contains("<code>q = (theta, phi)</code>"));
        assert!(!model.contains("<em>") && !model.contains('$'), "{model}");
        assert!(model.contains("<math display=\"inline\">"), "{model}");
        assert!(
            model.contains("<msub><mi>a</mi><mn>1</mn></msub>"),
            "{model}"
        );
        assert_eq!(
            equations.matches("<math display=\"block\">").count(),
            2,
            "{equations}"
        );
        assert!(
            equations.contains("<mfrac>") && equations.contains("<mover"),
            "{equations}"
        );
        assert!(
            !equations.contains("```") && !equations.contains("$$"),
            "{equations}"
        );
        // Same page style as index.html, and a way back to it.
        assert!(model.contains("<style>body{font-family:sans-serif"));
        assert!(attributes(model, "href").contains(&"index.html"));

        // Every link between the pages is rewritten to .html and lands on an existing anchor.
        let mut checked = 0;
        for (page, html) in docs
            .iter()
            .filter(|(n, _)| n.ends_with(".html") && *n != "index.html")
        {
            let page = page.as_str();
            for href in attributes(html, "href") {
                assert!(!href.contains(".md"), "{id} {page}: {href} not rewritten");
                let (target, fragment) = href.split_once('#').unwrap_or((href, ""));
                let target = if target.is_empty() { page } else { target };
                let Some(target_html) = docs.get(target) else {
                    panic!("{id} {page}: link to {target}, not in documentation/")
                };
                if !fragment.is_empty() {
                    assert!(
                        attributes(target_html, "id").contains(&fragment),
                        "{id} {page}: {href} has no target"
                    );
                }
                checked += 1;
            }
        }
        assert!(checked >= 9, "{id}: only {checked} links");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_missing_page_is_named_and_nothing_is_packed() {
    let dir = tmp("missing");
    let docs = dir.join("pages");
    std::fs::create_dir_all(&docs).unwrap();
    std::fs::write(docs.join("model.md"), MODEL_MD).unwrap();
    for stem in OTHER_PAGES {
        std::fs::write(docs.join(format!("{stem}.md")), format!("# {stem}\n")).unwrap();
    }
    let out = dir.join("fmu");
    let o = package(&dir, &out, &["--docs", docs.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("equations.md") && err.contains("--docs"),
        "{err}"
    );
    assert!(!out.exists(), "no FMU without its documentation");
    std::fs::remove_dir_all(&dir).ok();
}

/// Every file of one archive, by name.
fn entries(fmu: &Path) -> HashMap<String, Vec<u8>> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let mut files = HashMap::new();
    for i in 0..zip.len() {
        let mut f = zip.by_index(i).unwrap();
        let mut bytes = vec![];
        f.read_to_end(&mut bytes).unwrap();
        files.insert(f.name().unwrap().to_string(), bytes);
    }
    files
}

/// An image that decodes to `side` x `side` pixels with something drawn on it: more than a
/// tenth of the pixels opaque, in at least `colours` colours.
fn assert_drawn_png(bytes: &[u8], side: u32, colours: usize, what: &str) {
    let pixmap = tiny_skia::Pixmap::decode_png(bytes).unwrap_or_else(|e| panic!("{what}: {e}"));
    assert_eq!((pixmap.width(), pixmap.height()), (side, side), "{what}");
    let opaque: Vec<_> = pixmap
        .pixels()
        .iter()
        .filter(|p| p.alpha() == 255)
        .collect();
    assert!(
        opaque.len() * 10 > pixmap.pixels().len(),
        "{what}: nearly empty"
    );
    let seen: BTreeSet<_> = opaque
        .iter()
        .map(|p| (p.red(), p.green(), p.blue()))
        .collect();
    assert!(seen.len() >= colours, "{what}: {} colours", seen.len());
}

#[test]
fn every_fmu_carries_its_icons_and_terminals_and_packs_the_same_bytes_twice() {
    let dir = with_docs("icons");
    let runs = [dir.join("a"), dir.join("b")];
    for out in &runs {
        packed(&dir, out);
    }
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut archives = 0;
    for sub in ["", "fmi3"] {
        for id in ["ContinuumRobot", "AftcController"] {
            let name = Path::new(sub).join(format!("{id}.fmu"));
            let (a, b) = (runs[0].join(&name), runs[1].join(&name));
            assert!(
                std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
                "{}: two runs packed different bytes",
                name.display()
            );
            archives += 1;
            let files = entries(&a);
            if sub.is_empty() {
                // FMI 2.0: the FMI 3.0 FMU's icon as model.png, and no terminalsAndIcons/.
                let fmi3 = entries(&runs[0].join(format!("fmi3/{id}.fmu")));
                assert_eq!(
                    files.get("model.png"),
                    Some(&fmi3["terminalsAndIcons/icon.png"]),
                    "{id}"
                );
                assert!(
                    !files.keys().any(|k| k.starts_with("terminalsAndIcons/")),
                    "{id}"
                );
                continue;
            }
            let xml = std::str::from_utf8(&files["terminalsAndIcons/terminalsAndIcons.xml"])
                .unwrap()
                .to_string();
            let checked_in = root.join(format!("modelDescription/fmi3/{id}.terminalsAndIcons.xml"));
            assert_eq!(xml, std::fs::read_to_string(checked_in).unwrap(), "{id}");
            // The tile, the ink and the drawing's colours.
            let icon = &files["terminalsAndIcons/icon.png"];
            assert_drawn_png(icon, 256, 4, &format!("{id} icon"));
            assert!(files.contains_key("terminalsAndIcons/icon.svg"));
            for base in attributes(&xml, "iconBaseName") {
                let png = &files[&format!("terminalsAndIcons/{base}.png")];
                assert_drawn_png(png, 64, 1, base);
                assert!(files.contains_key(&format!("terminalsAndIcons/{base}.svg")));
            }
            assert!(!files.contains_key("model.png"), "{}", name.display());
        }
    }
    assert_eq!(archives, 4);
    let ssp = Path::new("ClosedLoop.ssp");
    assert!(std::fs::read(runs[0].join(ssp)).unwrap() == std::fs::read(runs[1].join(ssp)).unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

/// The text of an HTML fragment: tags dropped, the entities the renderer writes decoded.
fn text(html: &str) -> String {
    let mut out = String::new();
    let mut in_tag = false;
    for c in html.chars() {
        match c {
            '<' => in_tag = true,
            '>' if in_tag => in_tag = false,
            c if !in_tag => out.push(c),
            _ => {}
        }
    }
    out.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// The rows of every table of a page whose first cell is a code span: name → cell texts.
fn table_rows(html: &str) -> HashMap<String, Vec<String>> {
    let mut rows = HashMap::new();
    for tr in html.split("<tr>").skip(1) {
        let tr = tr.split("</tr>").next().unwrap();
        let cells: Vec<String> = tr
            .split("<td>")
            .skip(1)
            .map(|c| text(c.split("</td>").next().unwrap()).trim().to_string())
            .collect();
        if tr.trim_start().starts_with("<td><code>") {
            rows.insert(cells[0].clone(), cells);
        }
    }
    rows
}

/// A value as the page states it (`0.21`, `10`, `true`, `1 (RK6)`), read back as the table's
/// f64 and checked against the variable's type; `what` names it in a failure.
fn stated_value(v: &crf::fmi::variables::Variable, stated: &str, what: &str) -> f64 {
    use crf::fmi::variables::VarType;
    match v.ty {
        VarType::Real => stated
            .parse()
            .unwrap_or_else(|_| panic!("{what}: `{stated}` is no number")),
        VarType::Integer => stated
            .parse::<i64>()
            .unwrap_or_else(|_| panic!("{what}: `{stated}` is no integer"))
            as f64,
        VarType::Boolean => match stated {
            "true" => 1.0,
            "false" => 0.0,
            _ => panic!("{what}: `{stated}` is no Boolean"),
        },
        VarType::Enumeration(e) => {
            let (n, item) = stated
                .split_once(" (")
                .unwrap_or_else(|| panic!("{what}: `{stated}` has no item name"));
            let n: i32 = n.parse().unwrap();
            assert_eq!(
                e.item(n),
                Some(item.trim_end_matches(')')),
                "{what}: item name of {n}"
            );
            n as f64
        }
    }
}

/// Every `` `name` = value unit `` the overview states: (name, value text, unit text).
fn stated_defaults(prose: &str) -> Vec<(String, String, String)> {
    let mut out = vec![];
    for (i, _) in prose.match_indices("<code>") {
        let rest = &prose[i + "<code>".len()..];
        let Some((name, after)) = rest.split_once("</code>") else {
            continue;
        };
        let Some(after) = after.strip_prefix(" = ") else {
            continue;
        };
        // Up to the list separator or the sentence's end, without the parenthesis the
        // statement may close.
        let end = [", ", ". ", ".\n", ".<", "<"]
            .iter()
            .filter_map(|s| after.find(s))
            .min()
            .unwrap_or(after.len());
        let mut stated = text(&after[..end]);
        if stated.matches(')').count() > stated.matches('(').count() {
            stated.pop();
        }
        // A number, an enumeration's item in parentheses (`1 (RK6)`), then the unit.
        let (number, rest) = stated.split_once(' ').unwrap_or((&stated, ""));
        let (value, unit) = match rest.strip_prefix('(').and_then(|r| r.split_once(')')) {
            Some((item, unit)) => (format!("{number} ({item})"), unit.trim().to_string()),
            None => (number.to_string(), rest.trim().to_string()),
        };
        out.push((name.to_string(), value, unit));
    }
    out
}

#[test]
fn every_index_html_states_the_defaults_of_the_table_and_the_core() {
    use crf::robot::PlantParams;
    use crf::sim::Scenario;
    let dir = with_docs("defaults");
    let out = dir.join("fmu");
    packed(&dir, &out);

    let plant = PlantParams::default();
    let scenario = Scenario::default();
    let mut pages = 0;
    for m in crf::models::MODELS {
        let id = m.model_identifier;
        for fmu in [format!("{id}.fmu"), format!("fmi3/{id}.fmu")] {
            let what = |x: &str| format!("{fmu}: {x}");
            let index = documentation(&out.join(&fmu)).remove("index.html").unwrap();
            pages += 1;

            // The variable table: a row per variable with the table's value reference, unit
            // and start, and FMI 3.0's `time` after the last.
            let rows = table_rows(&index);
            for v in m.variables {
                let row = rows
                    .get(v.name)
                    .unwrap_or_else(|| panic!("{}", what(&format!("no row for {}", v.name))));
                assert_eq!(row[1], v.vr.to_string(), "{}", what(v.name));
                assert_eq!(row[5], v.unit.unwrap_or(""), "{}", what(v.name));
                match v.start {
                    None => assert_eq!(row[6], "", "{}", what(v.name)),
                    Some(start) => assert_eq!(
                        stated_value(v, &row[6], &what(v.name)),
                        start,
                        "{}: start stated on the page",
                        what(v.name)
                    ),
                }
            }
            assert_eq!(rows["time"][1], m.time_vr().to_string(), "{}", what("time"));

            // The overview: every default it states is the variable's start in the table.
            let prose = index
                .split("<p>Source:")
                .next()
                .expect("index.html has the source paragraph");
            let defaults = stated_defaults(prose);
            for (name, value, unit) in &defaults {
                let v = m
                    .by_name(name)
                    .unwrap_or_else(|| panic!("{}", what(&format!("{name} is no variable"))));
                assert_eq!(
                    Some(stated_value(v, value, &what(name))),
                    v.start,
                    "{}: default stated in the overview",
                    what(name)
                );
                assert_eq!(unit, v.unit.unwrap_or(""), "{}: unit", what(name));
            }
            assert!(
                defaults.len() >= 2,
                "{}",
                what(&format!("the overview states {} defaults", defaults.len()))
            );

            // The plant's integration, wherever the overview names a scheme or a step in ms,
            // is the core's default.
            if m.variables.iter().any(|v| v.name == "internal_step") {
                let words = text(prose);
                let schemes: Vec<&str> = words
                    .split(|c: char| !c.is_alphanumeric())
                    .filter(|w| w.len() == 3 && w.starts_with("RK"))
                    .collect();
                assert!(!schemes.is_empty(), "{}", what("no integrator named"));
                let default = plant.integrator.name().to_uppercase();
                for s in schemes {
                    assert_eq!(s, default, "{}", what("integrator named in the overview"));
                }
                let steps: Vec<f64> = words
                    .match_indices(" ms")
                    .map(|(i, _)| {
                        let number = words[..i].rsplit(' ').next().unwrap();
                        number.parse().unwrap_or_else(|_| panic!("{number} ms"))
                    })
                    .collect();
                assert!(!steps.is_empty(), "{}", what("no internal step stated"));
                for ms in steps {
                    assert_eq!(ms, plant.internal_step * 1e3, "{}", what("step in ms"));
                }
            }

            // The plots' heading states the scenario they were computed from.
            let heading = format!(
                "Paper scenario ({} s, {} ms)",
                scenario.t_end,
                scenario.sample_period * 1e3
            );
            assert!(index.contains(&heading), "{}", what(&heading));
        }
    }
    assert_eq!(pages, 4);
    std::fs::remove_dir_all(&dir).ok();
}

/// The text of an HTML page outside its `<math>` elements.
fn outside_math(html: &str) -> String {
    let mut rest = html;
    let mut out = String::new();
    while let Some(i) = rest.find("<math") {
        out.push_str(&rest[..i]);
        let end = rest[i..].find("</math>").expect("closed <math>");
        rest = &rest[i + end + "</math>".len()..];
    }
    out + rest
}

#[test]
fn the_repositorys_pages_render_their_math_as_mathml() {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let dir = tmp("repo-docs");
    let out = dir.join("fmu");
    packed_from(&dir, &out, &root.join("docs"));
    let docs = documentation(&out.join("AftcController.fmu"));
    let mut formulas = 0;
    for stem in ["model", "equations"].into_iter().chain(OTHER_PAGES) {
        let page = &docs[&format!("{stem}.html")];
        let source = std::fs::read_to_string(root.join(format!("docs/{stem}.md"))).unwrap();
        let n = page.matches("<math").count();
        assert!(n > 0, "{stem}.html has no formula");
        // Every delimiter became MathML: no `$` and no math fence is left in the text, and
        // pulldown-latex flagged nothing it only half understood.
        let text = outside_math(page);
        assert!(!text.contains('$'), "{stem}.html: a `$` outside the math");
        assert!(
            !text.contains("language-math"),
            "{stem}.html: a math block left as code"
        );
        assert!(!page.contains("<merror"), "{stem}.html: a conversion error");
        assert!(
            !page.contains("&amp;nbsp;"),
            "{stem}.html: an escaped &nbsp;"
        );
        assert!(
            !page.contains("><</") && !page.contains(">></"),
            "{stem}.html: a bare < or >"
        );
        for script in ["<msup><mspace", "<msub><mspace", "<msubsup><mspace"] {
            assert!(
                !page.contains(script),
                "{stem}.html: {script}, a script of three children"
            );
        }
        // As many formulas as the Markdown has math spans and blocks.
        let expected = source.matches("```math").count() + math_spans(&source).len();
        assert_eq!(n, expected, "{stem}.html");
        formulas += n;
    }
    assert!(formulas > 500, "{formulas}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Every `$…$` and `$$…$$` of a Markdown text, as pulldown-cmark with GitHub's math reads it.
fn math_spans(markdown: &str) -> Vec<String> {
    use pulldown_cmark::{Event, Options, Parser};
    Parser::new_ext(markdown, Options::ENABLE_MATH | Options::ENABLE_TABLES)
        .filter_map(|e| match e {
            Event::InlineMath(t) | Event::DisplayMath(t) => Some(t.to_string()),
            _ => None,
        })
        .collect()
}

#[test]
fn inline_math_in_the_docs_is_written_as_github_reads_it() {
    // GitHub takes `$…$` as math only when no space follows the opening `$` or precedes the
    // closing one; a formula written otherwise shows up as dollars on the repository.
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    for stem in ["model", "equations", "results"]
        .into_iter()
        .chain(OTHER_PAGES)
    {
        let source = std::fs::read_to_string(root.join(format!("docs/{stem}.md"))).unwrap();
        for tex in math_spans(&source) {
            assert!(
                tex.trim() == tex || tex.contains('\n'),
                "docs/{stem}.md: `${tex}$` starts or ends with a space"
            );
            // A backslash before ASCII punctuation is a Markdown escape wherever the Markdown
            // is parsed before the math, so `\,`, `\\` or `\{` inside `$…$` may lose their
            // backslash; a ```math block is never parsed as Markdown and takes them safely.
            let escaped = tex
                .as_bytes()
                .windows(2)
                .any(|w| w[0] == b'\\' && w[1].is_ascii_punctuation());
            assert!(
                !escaped,
                "docs/{stem}.md: `${tex}$` has a backslash before punctuation"
            );
        }
    }
}

#[test]
fn a_formula_that_cannot_be_converted_is_named_and_nothing_is_packed() {
    let dir = with_docs("bad-formula");
    let bad = EQUATIONS_MD.replace("## 1.3", "Broken: $\\fraq{1}{2}$.\n\n## 1.3");
    std::fs::write(dir.join("docs/equations.md"), bad).unwrap();
    let out = dir.join("fmu");
    let o = package(&dir, &out, &[]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("equations.md") && err.contains("line 3") && err.contains("`\\fraq{1}{2}`"),
        "{err}"
    );
    assert!(!out.exists(), "no FMU with a page it cannot typeset");
    std::fs::remove_dir_all(&dir).ok();
}

/// [`package`] with `--docs docs` must succeed.
fn packed_from(cwd: &Path, out: &Path, docs: &Path) {
    let o = package(cwd, out, &["--docs", docs.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
