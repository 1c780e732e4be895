//! The Markdown pages of the project (docs/model.md, docs/equations.md and the pages split off
//! it) as HTML pages of each FMU's documentation/, rendered at package time so the FMU documents
//! the model it was built from. Headings get the anchors GitHub gives them, so a link that works
//! on the repository (`equations.md#13-discrete-time-algorithm`) works inside the FMU once `.md`
//! becomes `.html`. Math is written as GitHub renders it (`$…$` inline, `$$…$$` or a ```` ```math ````
//! block for display) and becomes MathML, which browsers render without a script; a formula
//! pulldown-latex cannot convert fails the packing, naming the page and the formula.

use std::collections::HashMap;
use std::path::Path;

use pulldown_cmark::{CodeBlockKind, CowStr, Event, Options, Parser, Tag, TagEnd, html};
use pulldown_latex::config::DisplayMode;
use pulldown_latex::{ParserError, RenderConfig, Storage};

/// The pages rendered into documentation/: source file stem (`<stem>.md` in the docs folder
/// becomes `<stem>.html`), and the title of the link from index.html.
pub const PAGES: [(&str, &str); 6] = [
    ("model", "Model: the robot's dynamics and the controllers"),
    ("model-table", "The robot model's disk sums as a table"),
    ("equations", "Equations"),
    ("stability", "Stability conditions of the paper's Appendix"),
    (
        "paper-scenario",
        "The paper's simulation: the scenario and the AFFTC baseline",
    ),
    ("equations-in-code", "The equations in the code"),
];

/// Reads every page of `PAGES` from `dir`: (stem, Markdown text). Fails on the first missing
/// one, naming it, so an FMU is never packed with a link to a page it lacks.
pub fn read_pages(dir: &Path) -> Result<Vec<(&'static str, String)>, String> {
    PAGES
        .iter()
        .map(|&(stem, _)| {
            let path = dir.join(format!("{stem}.md"));
            let text = std::fs::read_to_string(&path).map_err(|e| {
                format!(
                    "{}: {e} (the FMU documentation is rendered from it; \
                     `crf-fmu package --docs DIR` names the folder of the Markdown pages)",
                    path.display()
                )
            })?;
            // Rendered once here, so a formula that cannot be converted stops the packer
            // before anything is written.
            render_body(&text).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((stem, text))
        })
        .collect()
}

/// One TeX formula as MathML (`display` for a block), via pulldown-latex. The TeX source goes
/// along as the formula's annotation, which browsers do not show but copy. An error names the
/// formula and what pulldown-latex found wrong in it.
pub fn mathml(tex: &str, display: bool) -> Result<String, String> {
    let storage = Storage::new();
    let events = pulldown_latex::Parser::new(tex, &storage)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| format!("formula `{}`: {e}", tex.trim()))?;
    let annotation = super::doc::escape(tex.trim());
    let config = RenderConfig {
        display_mode: if display {
            DisplayMode::Block
        } else {
            DisplayMode::Inline
        },
        annotation: Some(&annotation),
        ..RenderConfig::default()
    };
    let mut out = String::new();
    pulldown_latex::push_mathml(
        &mut out,
        events.into_iter().map(Ok::<_, ParserError>),
        config,
    )
    .map_err(|e| format!("formula `{}`: {e}", tex.trim()))?;
    // Four slips of pulldown-latex 0.8, repaired in its output. It writes the operators `<`
    // and `>` unescaped (`<mo><</mo>`, which HTML parsers only forgive). It writes `\mu` as
    // U+00B5 MICRO SIGN, which fonts draw upright and screen readers call "micro"; the Greek
    // letter is U+03BC. It escapes its own `&nbsp;` for a control space (`\ `), which then
    // shows as text.
    // And an operator name with a script after an ordinary (`x\sin^2\beta`) takes the
    // thin space in front of it into the script element, `<msup><mspace/><mi>sin</mi><mn>2</mn>`,
    // three children where MathML has two, which browsers draw as a subscript-sized "sin2".
    let mut out = out
        .replace("><</", ">&lt;</")
        .replace(">></", ">&gt;</")
        .replace('\u{b5}', "\u{3bc}")
        .replace("&amp;nbsp;", "\u{a0}");
    for script in [
        "<msup>",
        "<msub>",
        "<msubsup>",
        "<mover>",
        "<munder>",
        "<munderover>",
    ] {
        let space = "<mspace width=\"0.1667em\" />";
        out = out.replace(&format!("{script}{space}"), &format!("{space}{script}"));
    }
    Ok(out)
}

/// 1-based line of byte `offset` in `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset].matches('\n').count() + 1
}

/// Replaces every math event by its MathML: `InlineMath` inline, `DisplayMath` and a fenced
/// block whose info string is `math` (GitHub's other display syntax) as a block. Each event
/// comes with its byte range in `markdown`, for the line an error names.
fn typeset(
    markdown: &str,
    events: Vec<(Event<'_>, std::ops::Range<usize>)>,
) -> Result<Vec<Event<'static>>, String> {
    let mut out = Vec::with_capacity(events.len());
    let mut iter = events.into_iter();
    let at = |range: &std::ops::Range<usize>, e: String| {
        format!("line {}: {e}", line_of(markdown, range.start))
    };
    while let Some((event, range)) = iter.next() {
        match event {
            Event::InlineMath(tex) => out.push(Event::InlineHtml(CowStr::from(
                mathml(&tex, false).map_err(|e| at(&range, e))?,
            ))),
            Event::DisplayMath(tex) => out.push(Event::Html(CowStr::from(
                mathml(&tex, true).map_err(|e| at(&range, e))? + "\n",
            ))),
            Event::Start(Tag::CodeBlock(CodeBlockKind::Fenced(info)))
                if info.split_whitespace().next() == Some("math") =>
            {
                let mut tex = String::new();
                for (inner, _) in iter.by_ref() {
                    match inner {
                        Event::End(TagEnd::CodeBlock) => break,
                        Event::Text(t) => tex.push_str(&t),
                        _ => {}
                    }
                }
                out.push(Event::Html(CowStr::from(
                    mathml(&tex, true).map_err(|e| at(&range, e))? + "\n",
                )));
            }
            other => out.push(other.into_static()),
        }
    }
    Ok(out)
}

/// GitHub's heading anchor (github-slugger): lowercase; letters, digits, `-` and `_` kept;
/// each space becomes `-`; everything else is dropped. "1.3 Discrete-time algorithm" →
/// "13-discrete-time-algorithm".
pub fn slug(text: &str) -> String {
    text.trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// A relative link to one of `PAGES` (`model.md`, `./model.md#x`) points at its HTML page;
/// any other link is left as written.
fn rewrite_link(dest: &str) -> Option<String> {
    let (path, fragment) = match dest.split_once('#') {
        Some((p, f)) => (p, Some(f)),
        None => (dest, None),
    };
    let stem = path
        .strip_prefix("./")
        .unwrap_or(path)
        .strip_suffix(".md")?;
    PAGES.iter().find(|(s, _)| *s == stem)?;
    Some(match fragment {
        Some(f) => format!("{stem}.html#{f}"),
        None => format!("{stem}.html"),
    })
}

/// The body of a page: Markdown rendered with GitHub's extensions (tables, footnotes,
/// strikethrough, task lists, math as MathML: no script, no network), and the heading's plain
/// text (for the title). Fails on a formula pulldown-latex cannot convert.
fn render_body(markdown: &str) -> Result<(String, Option<String>), String> {
    let options = Options::ENABLE_TABLES
        | Options::ENABLE_FOOTNOTES
        | Options::ENABLE_STRIKETHROUGH
        | Options::ENABLE_TASKLISTS
        // `$…$` and `$$…$$` as GitHub reads them: math, not emphasis (`$a_1 * b_2$`).
        | Options::ENABLE_MATH;
    let (mut events, ranges): (Vec<Event>, Vec<_>) = Parser::new_ext(markdown, options)
        .into_offset_iter()
        .unzip();

    // Anchors: a heading's text is all its text, code and math, as GitHub slugs it; a repeated
    // slug gets -1, -2, ... in document order, as on GitHub.
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut title = None;
    let mut i = 0;
    while i < events.len() {
        // No ENABLE_HEADING_ATTRIBUTES: GitHub has no `{#id}` syntax, so every heading gets
        // the slug GitHub would give it.
        if let Event::Start(Tag::Heading { .. }) = &events[i] {
            let mut text = String::new();
            let mut j = i + 1;
            while !matches!(events[j], Event::End(TagEnd::Heading(_))) {
                match &events[j] {
                    Event::Text(t) | Event::Code(t) | Event::InlineMath(t) => text.push_str(t),
                    _ => {}
                }
                j += 1;
            }
            if title.is_none() {
                title = Some(text.clone());
            }
            let base = slug(&text);
            let n = seen.entry(base.clone()).or_insert(0);
            let anchor = if *n == 0 { base } else { format!("{base}-{n}") };
            *n += 1;
            if let Event::Start(Tag::Heading { id, .. }) = &mut events[i] {
                *id = Some(CowStr::from(anchor));
            }
        } else if let Event::Start(Tag::Link { dest_url, .. }) = &mut events[i]
            && let Some(new) = rewrite_link(dest_url)
        {
            *dest_url = CowStr::from(new);
        }
        i += 1;
    }
    let events = typeset(markdown, events.into_iter().zip(ranges).collect())?;
    let mut body = String::new();
    html::push_html(&mut body, events.into_iter());
    Ok((body, title))
}

/// A Markdown text rendered to an HTML fragment, as the pages are (for index.html). The texts
/// it is given are generated from the tables; a formula in them that cannot be converted is a
/// bug of the generator, so it panics with the message.
pub fn fragment(markdown: &str) -> String {
    render_body(markdown)
        .unwrap_or_else(|e| panic!("generated Markdown: {e}"))
        .0
}

/// One documentation page: `markdown` rendered, in the page style of index.html, with a line
/// of links back to the FMU's index and to the other pages.
/// The pages' math style: a font with an OpenType MATH table where the reader has one (Latin
/// Modern Math on TeX installations and Debian's fonts-lmodern, STIX Two Math on macOS, Cambria
/// Math on Windows), which the browser needs to stretch brackets, radicals and fraction bars;
/// a wide display formula scrolls instead of overflowing the page.
const MATH_STYLE: &str = "math{font-family:\"Latin Modern Math\",\"STIX Two Math\",\"Cambria Math\",math}\
    math[display=block]{margin:.6em 0;overflow-x:auto;overflow-y:hidden}";

/// `markdown` is a page [`read_pages`] returned, which has rendered it once already.
pub fn page(model_identifier: &str, stem: &str, markdown: &str) -> String {
    let (body, title) =
        render_body(markdown).unwrap_or_else(|e| panic!("{stem}.md, checked by read_pages: {e}"));
    let title = title.unwrap_or_else(|| stem.to_string());
    let mut nav = format!("<a href=\"index.html\">{model_identifier}</a>");
    for (other, _) in PAGES {
        if other != stem {
            nav += &format!(" · <a href=\"{other}.html\">{other}</a>");
        }
    }
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{model_identifier}: {}</title>\
         <style>{}{MATH_STYLE}</style></head><body>\n<p>{nav}</p>\n{body}</body></html>\n",
        super::doc::escape(&title),
        super::doc::STYLE,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slugs_are_githubs() {
        // Expected values as GitHub renders these headings.
        assert_eq!(
            slug("1.3 Discrete-time algorithm"),
            "13-discrete-time-algorithm"
        );
        assert_eq!(slug("Why M(q) is SPD?"), "why-mq-is-spd");
        assert_eq!(slug("The θ joint & φ"), "the-θ-joint--φ");
        assert_eq!(slug("snake_case stays"), "snake_case-stays");
    }

    #[test]
    fn formulas_become_mathml_and_a_broken_one_is_named() {
        let inline = mathml(r"\mu_i < \frac{1}{2}", false).unwrap();
        assert!(inline.starts_with("<math display=\"inline\">"), "{inline}");
        assert!(
            inline.contains("<mfrac>") && inline.contains("<mo>&lt;</mo>"),
            "{inline}"
        );
        assert!(mathml("a > b", false).unwrap().contains("<mo>&gt;</mo>"));
        assert!(
            inline.contains("<mi>\u{3bc}</mi>") && !inline.contains('\u{b5}'),
            "{inline}"
        );
        let space = mathml(r"a,\ b", false).unwrap();
        assert!(space.contains("<mtext>\u{a0}</mtext>"), "{space}");
        let script = mathml(r"x\sin^2\beta", true).unwrap();
        assert!(
            script.contains("<msup><mi>sin</mi><mn>2</mn></msup>"),
            "{script}"
        );
        // The TeX rides along, escaped, as the annotation.
        assert!(
            inline.contains(r"\mu_i &lt; \frac{1}{2}</annotation>"),
            "{inline}"
        );
        assert!(
            mathml(r"\sqrt{x}", true)
                .unwrap()
                .starts_with("<math display=\"block\">")
        );
        let err = mathml(r"\fraq{1}{2}", false).unwrap_err();
        assert!(err.contains(r"`\fraq{1}{2}`"), "{err}");
        let err = render_body("# T\n\nfine $x$\n\n```math\n\\begin{bmatrix} a\n```\n").unwrap_err();
        assert!(
            err.starts_with("line 5: formula `\\begin{bmatrix} a`"),
            "{err}"
        );
    }

    #[test]
    fn only_links_to_shipped_pages_are_rewritten() {
        assert_eq!(rewrite_link("model.md").as_deref(), Some("model.html"));
        assert_eq!(
            rewrite_link("./equations.md#a-b").as_deref(),
            Some("equations.html#a-b")
        );
        assert_eq!(rewrite_link("README.md"), None);
        assert_eq!(rewrite_link("https://example.org/model.md"), None);
        assert_eq!(rewrite_link("#local"), None);
    }
}
