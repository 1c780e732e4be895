//! `documentation/` of each FMU: index.html (what it is and its defaults, the paper, a plot from
//! a native run of the paper scenario, the variable reference, links to the rest), the Markdown
//! pages rendered to HTML (markdown.rs) and the licence texts. The overview and the variable
//! reference are the Markdown of `crf::models::pages` and `crf::fmi::reference`, the text of
//! docs/reference/variables.md, rendered here.

use std::fmt::Write;

use crf::fmi::model::ModelDescription;
use crf::fmi::reference;
use crf::models::pages;
use crf::sim::{self, Scenario};

use super::markdown;
use super::plot::{Series, svg};

/// The licences the crate is published under (Cargo.toml: MIT OR Apache-2.0), shipped inside
/// every FMU because the FMU carries the compiled code. Embedded at build time so the packer
/// does not depend on the directory it runs from.
const LICENCES: [(&str, &str, &str); 2] = [
    (
        "LICENSE-MIT.txt",
        "MIT",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../LICENSE-MIT")),
    ),
    (
        "LICENSE-APACHE.txt",
        "Apache-2.0",
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../LICENSE-APACHE")),
    ),
];

/// The page style of index.html, shared by the rendered Markdown pages.
pub const STYLE: &str = "body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}\
    table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}\
    svg{display:block;margin:1em 0}pre{background:#f6f6f6;padding:.5em;overflow-x:auto}";

/// Every file of documentation/ for one FMU: (name inside documentation/, contents). `pages`
/// are the Markdown pages of markdown::PAGES as read by markdown::read_pages.
pub fn documentation(desc: &ModelDescription, pages: &[(&str, String)]) -> Vec<(String, String)> {
    let mut files = vec![("index.html".to_string(), index_html(desc))];
    for (stem, text) in pages {
        files.push((
            format!("{stem}.html"),
            markdown::page(desc.model_identifier, stem, text),
        ));
    }
    for (name, _, text) in LICENCES {
        files.push((name.to_string(), text.to_string()));
    }
    files
}

pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Time series of the paper scenario under AFTC, for the plots.
struct Run {
    t: Vec<f64>,
    q: [Vec<f64>; 2],
    q_d: [Vec<f64>; 2],
    e1: [Vec<f64>; 2],
    k_b: [Vec<f64>; 2],
    k_c: [Vec<f64>; 2],
}

fn paper_run() -> Run {
    let mut r = Run {
        t: vec![],
        q: [vec![], vec![]],
        q_d: [vec![], vec![]],
        e1: [vec![], vec![]],
        k_b: [vec![], vec![]],
        k_c: [vec![], vec![]],
    };
    sim::run(&Scenario::default(), |row| {
        r.t.push(row.t);
        for i in 0..2 {
            r.q[i].push(row.q[i]);
            r.q_d[i].push(row.control.q_d[i]);
            r.e1[i].push(row.control.e1[i]);
            r.k_b[i].push(row.control.k_b[i]);
            r.k_c[i].push(row.control.k_c[i]);
        }
    })
    .expect("the paper scenario is valid");
    r
}

fn plots(desc: &ModelDescription, run: &Run) -> String {
    let joints = ["θ", "φ"];
    let mut out = String::new();
    if desc.model_identifier == "ContinuumRobot" {
        for (i, joint) in joints.iter().enumerate() {
            out += &svg(
                &format!("{joint} tracking under AFTC, paper scenario"),
                "rad",
                &run.t,
                &[
                    Series {
                        name: "desired",
                        color: "#888",
                        y: &run.q_d[i],
                        dashed: true,
                    },
                    Series {
                        name: "robot",
                        color: "#1f5fbf",
                        y: &run.q[i],
                        dashed: false,
                    },
                ],
            );
        }
    } else {
        for (i, joint) in joints.iter().enumerate() {
            out += &svg(
                &format!("AFTC tracking error e1 of {joint} inside its bounds (paper Fig. 2)"),
                "rad",
                &run.t,
                &[
                    Series {
                        name: "k_b(t)",
                        color: "#c03030",
                        y: &run.k_b[i],
                        dashed: true,
                    },
                    Series {
                        name: "k_c(t)",
                        color: "#c03030",
                        y: &run.k_c[i],
                        dashed: true,
                    },
                    Series {
                        name: "e1",
                        color: "#1f5fbf",
                        y: &run.e1[i],
                        dashed: false,
                    },
                ],
            );
        }
    }
    out
}

pub fn index_html(desc: &ModelDescription) -> String {
    let run = paper_run();
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{id}</title>\
         <style>{STYLE}</style></head><body>\n<h1>{id}</h1>\n<p>{desc}</p>\n{overview}",
        id = desc.model_identifier,
        desc = escape(desc.description),
        overview = markdown::fragment(&pages::overview(desc)),
    );
    h.push_str(
        "<p>Source: S. Xu, \"Disturbance Observer-Based Adaptive Fault Tolerant Control with \
         Prescribed Performance of a Continuum Robot\", <i>Actuators</i> 2024, 13(7), 267, \
         <a href=\"https://doi.org/10.3390/act13070267\">doi:10.3390/act13070267</a>. The paper \
         does not print its robot model; this FMU uses the model derived on the \
         <a href=\"model.html\">model page</a>, so numbers differ from the paper's Table 2. \
         References such as \"docs/equations.md §12\" in the descriptions below are to the \
         numbered sections of the <a href=\"equations.html\">equations</a> and \
         <a href=\"model.html\">model</a> pages, which are the crf repository's docs/ pages.</p>\n",
    );
    h.push_str("<h2>Documentation</h2>\n<ul>\n");
    for (stem, title) in markdown::PAGES {
        let _ = writeln!(h, "<li><a href=\"{stem}.html\">{}</a></li>", escape(title));
    }
    h.push_str("</ul>\n<p>Licence: MIT OR Apache-2.0, at your option:");
    for (i, (file, name, _)) in LICENCES.iter().enumerate() {
        let sep = if i == 0 { "" } else { "," };
        let _ = write!(h, "{sep} <a href=\"{file}\">{name}</a>");
    }
    h.push_str(".</p>\n");
    let scenario = Scenario::default();
    let _ = write!(
        h,
        "<h2>Paper scenario ({} s, {} ms), computed when this FMU was built</h2>\n{}\n",
        scenario.t_end,
        scenario.sample_period * 1e3,
        plots(desc, &run)
    );
    let _ = writeln!(h, "<p>GUID {}</p>", desc.guid());
    h.push_str(&markdown::fragment(&reference::model_reference(desc, 2)));
    h.push_str("</body></html>\n");
    h
}
