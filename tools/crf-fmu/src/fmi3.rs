//! The FMI 3.0 FMUs: fmu/fmi3/<modelIdentifier>.fmu with the FMI 3.0 model description and the
//! binaries of the same build as the FMI 2.0 FMUs (each exports both APIs) under FMI 3.0's
//! platform folders (`x86_64-linux`, `aarch64-linux`, `x86_64-windows`, and one thin Mach-O
//! each in `x86_64-darwin` and `aarch64-darwin`; platforms.rs) and `terminalsAndIcons/`
//! (icon.rs), written by the same `crf-fmu package` run (docs/fmi3.md §1).

use std::path::Path;

use crf::fmi::model::ModelDescription;
use crf::fmi3::xml::model_description;
use crf::models::MODELS;

use super::write_fmu;

/// The pages of `documentation/` and the files of `terminalsAndIcons/` of one FMU.
type Content = (Vec<(String, String)>, Vec<(String, Vec<u8>)>);

/// Writes both FMI 3.0 FMUs into `out/fmi3`; `content` gives the documentation pages and the
/// `terminalsAndIcons/` files of the model at that index of `MODELS`.
pub fn package(
    out: &Path,
    binaries: &[(&str, &str, &[u8])],
    content: impl Fn(usize, &ModelDescription) -> Result<Content, String>,
) -> Result<(), String> {
    let dir = out.join("fmi3");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (i, m) in MODELS.iter().enumerate() {
        let path = dir.join(format!("{}.fmu", m.model_identifier));
        let (docs, icons) = content(i, m)?;
        write_fmu(&path, m, &model_description(m), binaries, &docs, &icons)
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
