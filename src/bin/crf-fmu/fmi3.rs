//! The FMI 3.0 FMUs: fmu/fmi3/<modelIdentifier>.fmu with the FMI 3.0 model description and the
//! same binary as the FMI 2.0 FMUs (it exports both APIs) under FMI 3.0's platform folder
//! `binaries/x86_64-linux/`, written by the same `crf-fmu package` run (docs/fmi3.md §1).

use std::fs::File;
use std::io::Write;
use std::path::Path;

use crf::fmi::model::ModelDescription;
use crf::fmi3::xml::model_description;
use crf::fmus::MODELS;
use zip::write::SimpleFileOptions;

/// Writes both FMI 3.0 FMUs into `out/fmi3`; `documentation` gives each model's pages.
pub fn package(
    out: &Path,
    binary: &[u8],
    documentation: impl Fn(&ModelDescription) -> Result<Vec<(String, String)>, String>,
) -> Result<(), String> {
    let dir = out.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for m in MODELS {
        let path = dir.join(format!("{}.fmu", m.model_identifier));
        let docs = documentation(m)?;
        write(&path, m, binary, &docs).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {} (FMI 3.0, {})", path.display(), m.guid());
    }
    Ok(())
}

fn write(
    path: &Path,
    m: &ModelDescription,
    binary: &[u8],
    documentation: &[(String, String)],
) -> zip::result::ZipResult<()> {
    let mut z = zip::ZipWriter::new(File::create(path)?);
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    z.start_file("modelDescription.xml", opts)?;
    z.write_all(model_description(m).as_bytes())?;
    let exe = opts.unix_permissions(0o755);
    z.start_file(
        format!("binaries/x86_64-linux/{}.so", m.model_identifier),
        exe,
    )?;
    z.write_all(binary)?;
    for (name, text) in documentation {
        z.start_file(format!("documentation/{name}"), opts)?;
        z.write_all(text.as_bytes())?;
    }
    z.finish()?;
    Ok(())
}
