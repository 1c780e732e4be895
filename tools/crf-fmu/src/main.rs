//! FMU packer and model-description generator:
//!   crf-fmu package [--lib [PLATFORM=]PATH]... [--out fmu] [--docs docs]
//!       zips fmu/ContinuumRobot.fmu and fmu/AftcController.fmu (modelDescription.xml,
//!       binaries/<platform>/<modelIdentifier>.<so|dll|dylib> for each --lib given (linux64,
//!       aarch64-linux, win64, darwin64, x86_64-darwin, aarch64-darwin: platforms.rs says
//!       which goes into which standard), default linux64=target/release/libcrf.so; documentation/:
//!       index.html, the pages of --docs (model.md, equations.md) as HTML, the licences;
//!       FMI 3.0's terminalsAndIcons/: terminalsAndIcons.xml, the icon and the terminals'
//!       images; FMI 2.0's model.png: icon.rs) and fmu/ClosedLoop.ssp
//!       (both FMUs wired into the closed loop of the paper scenario, SSP 1.0)
//!   crf-fmu model-description <ContinuumRobot|AftcController>
//!       prints the model description generated from the variable table

mod doc;
mod fmi3;
mod icon;
mod markdown;
mod platforms;
mod plot;
mod ssp;

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crf::fmi::model::ModelDescription;
use crf::fmi2::xml::model_description;
use crf::models::{MODELS, controller, robot};
use platforms::Platform;
use zip::write::SimpleFileOptions;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("package") => package(&args[1..]),
        Some("model-description") => match args.get(1).and_then(|id| find(id)) {
            Some(m) => {
                print!("{}", model_description(m));
                Ok(())
            }
            None => Err("model-description needs ContinuumRobot or AftcController".into()),
        },
        _ => Err(
            "usage: crf-fmu package [--lib [PLATFORM=]PATH]... [--out DIR] [--docs DIR] | crf-fmu model-description ID"
                .into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("crf-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}

fn find(id: &str) -> Option<&'static ModelDescription> {
    MODELS.iter().copied().find(|m| m.model_identifier == id)
}

fn package(args: &[String]) -> Result<(), String> {
    let mut libs: Vec<(Platform, PathBuf)> = Vec::new();
    let mut out = PathBuf::from("fmu");
    // Relative to the current directory, like --lib and --out: `make fmu` runs at the top.
    let mut docs_src = PathBuf::from("docs");
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let value = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--lib" => {
                let (platform, path) = platforms::parse_lib(value)?;
                if libs.iter().any(|(p, _)| *p == platform) {
                    return Err(format!("--lib {}: given twice", platform.arg()));
                }
                libs.push((platform, path));
            }
            "--out" => out = value.into(),
            "--docs" => docs_src = value.into(),
            other => return Err(format!("unknown option {other}")),
        }
    }
    if libs.is_empty() {
        libs.push((Platform::Linux64, "target/release/libcrf.so".into()));
    }
    let sources = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../src")).to_path_buf();
    let mut binaries = Vec::new();
    for (platform, path) in &libs {
        binaries.push((*platform, platforms::load(*platform, path, &sources)?));
    }
    let pages = markdown::read_pages(&docs_src)?;
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    // terminalsAndIcons/ goes into the FMI 3.0 FMUs; the FMI 2.0 ones carry the icon as
    // model.png. FMI 2.0.4 §2.3 would allow the folder there too, but FMI Library refuses its
    // fmiVersion "3.0" (which the FMI 3.0 XSD requires) beside a 2.0 model description
    // (docs/compatibility.md).
    let mut icons = Vec::new();
    for m in MODELS {
        let scene = icon::model_icon(m)?;
        icons.push((icon::files(m, &scene)?, scene.png(icon::ICON_PX)?));
    }
    for (m, (_, model_png)) in MODELS.iter().zip(&icons) {
        let path = out.join(format!("{}.fmu", m.model_identifier));
        let libs: Vec<_> = binaries
            .iter()
            .filter_map(|(p, b)| Some((p.fmi2_name()?, p.extension(), b.as_slice())))
            .collect();
        let xml = model_description(m);
        let extra = [("model.png".to_string(), model_png.clone())];
        write_fmu(
            &path,
            m,
            &xml,
            &libs,
            &doc::documentation(m, &pages),
            &extra,
        )
        .map_err(|e| format!("{}: {e}", path.display()))?;
        let names: Vec<&str> = libs.iter().map(|(folder, _, _)| *folder).collect();
        println!(
            "wrote {} ({}; {})",
            path.display(),
            m.guid(),
            names.join(", ")
        );
    }
    let fmi3_libs: Vec<_> = binaries
        .iter()
        .filter_map(|(p, b)| Some((p.fmi3_name()?, p.extension(), b.as_slice())))
        .collect();
    fmi3::package(&out, &fmi3_libs, |i, m| {
        Ok((doc::documentation(m, &pages), icons[i].0.clone()))
    })?;
    let system = [
        ssp::Component {
            name: "robot",
            model: &robot::DESCRIPTION,
        },
        ssp::Component {
            name: "controller",
            model: &controller::DESCRIPTION,
        },
    ];
    let path = out.join("ClosedLoop.ssp");
    ssp::write_ssp(&path, "ClosedLoop", &system, &out)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// One FMU archive, of either standard: its model description, one library per platform folder
/// (folder name, file extension, bytes), the documentation pages and further files (archive
/// name, bytes: the icons and terminals).
fn write_fmu(
    path: &Path,
    m: &ModelDescription,
    model_description: &str,
    binaries: &[(&str, &str, &[u8])],
    documentation: &[(String, String)],
    extra: &[(String, Vec<u8>)],
) -> zip::result::ZipResult<()> {
    let mut z = zip::ZipWriter::new(File::create(path)?);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opts)?;
    z.write_all(model_description.as_bytes())?;
    let exe = opts.unix_permissions(0o755);
    for (folder, extension, binary) in binaries {
        let name = format!("binaries/{folder}/{}.{extension}", m.model_identifier);
        z.start_file(name, exe)?;
        z.write_all(binary)?;
    }
    for (name, text) in documentation {
        z.start_file(format!("documentation/{name}"), opts)?;
        z.write_all(text.as_bytes())?;
    }
    for (name, bytes) in extra {
        z.start_file(name.as_str(), opts)?;
        z.write_all(bytes)?;
    }
    z.finish()?;
    Ok(())
}
