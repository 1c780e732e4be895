//! The FMI 3.0 FMUs: fmu/fmi3/<modelIdentifier>.fmu with the FMI 3.0 model description and the
//! binaries of the same build as the FMI 2.0 FMUs (each exports both APIs) under FMI 3.0's
//! platform folders (`x86_64-linux`, `aarch64-linux`, `x86_64-windows`, and one thin Mach-O
//! each in `x86_64-darwin` and `aarch64-darwin`; platforms.rs), written by the same `crf-fmu
//! package` run (docs/fmi3.md §1).

use std::path::Path;

use crf::fmi::model::ModelDescription;
use crf::fmi3::xml::model_description;
use crf::fmus::MODELS;

use super::write_fmu;

/// Writes both FMI 3.0 FMUs into `out/fmi3`; `documentation` gives each model's pages.
pub fn package(
    out: &Path,
    binaries: &[(&str, &str, &[u8])],
    documentation: impl Fn(&ModelDescription) -> Result<Vec<(String, String)>, String>,
) -> Result<(), String> {
    let dir = out.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for m in MODELS {
        let path = dir.join(format!("{}.fmu", m.model_identifier));
        let docs = documentation(m)?;
        write_fmu(&path, m, &model_description(m), binaries, &docs)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let folders: Vec<&str> = binaries.iter().map(|(f, _, _)| *f).collect();
        println!(
            "wrote {} (FMI 3.0, {}; {})",
            path.display(),
            m.guid(),
            folders.join(", ")
        );
    }
    Ok(())
}
