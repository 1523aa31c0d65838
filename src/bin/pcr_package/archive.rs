//! Writing one `.fmu` archive (zip): `modelDescription.xml`, the binary
//! (`binaries/linux64/<modelIdentifier>.so` in FMI 2.0,
//! `binaries/x86_64-linux/<modelIdentifier>.so` in FMI 3.0),
//! `documentation/index.html`, `licenses/LICENSE.txt`.

use std::io::Write;
use std::path::{Path, PathBuf};

use pcr_fmu::fmi::Model;
use zip::write::SimpleFileOptions;

use crate::docs::{documentation, LICENSE};
use crate::Version;

/// Write `<out_dir>/<modelIdentifier>.fmu` of `version` with the shared
/// library `so` (the bytes of `libpcr_fmu.so`). Returns the path written.
pub fn write_fmu(
    model: Model,
    version: Version,
    so: &[u8],
    out_dir: &Path,
) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(out_dir)?;
    let id = model.identifier();
    let path = out_dir.join(format!("{id}.fmu"));
    let file = std::fs::File::create(&path)?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let (xml, token) = version.description(model);
    let doc = documentation(model, version, &token);
    let entries: [(String, &[u8]); 4] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{}/{id}.so", version.platform()), so),
        ("documentation/index.html".into(), doc.as_bytes()),
        ("licenses/LICENSE.txt".into(), LICENSE.as_bytes()),
    ];
    for (name, bytes) in entries {
        let o = if name.ends_with(".so") {
            opts.unix_permissions(0o755)
        } else {
            opts
        };
        zip.start_file(name, o).map_err(std::io::Error::other)?;
        zip.write_all(bytes)?;
    }
    zip.finish().map_err(std::io::Error::other)?;
    Ok(path)
}
