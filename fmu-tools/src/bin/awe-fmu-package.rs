//! Packs the FMU: `awe-fmu-package --lib <libawe_fmu.so> --out <AweTurbine.fmu>`.
//!
//! The archive holds `modelDescription.xml`, `binaries/linux64/AweTurbine.so`
//! (no `lib` prefix: importers load `<modelIdentifier>.so`) and
//! `documentation/index.html`, all generated from the same variable table as
//! the binary. The binary carries the GUID of the committed
//! `modelDescription/modelDescription.xml`, so the packager refuses when that
//! file is stale (the GUIDs would disagree). `scripts/package-fmu` builds the
//! library and calls this.

use awe_fmu::{identity, xml};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use zip::write::SimpleFileOptions;

fn run() -> Result<PathBuf, String> {
    let mut lib = None;
    let mut out = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--lib" => lib = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from),
            _ => return Err(format!("unknown argument `{a}`; usage: awe-fmu-package --lib LIB.so --out FILE.fmu")),
        }
    }
    let lib = lib.ok_or("missing --lib LIB.so")?;
    if xml::guid() != identity::GUID {
        return Err(format!(
            "modelDescription/modelDescription.xml is stale (GUID {}, the variable table gives {}): \
             run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`, then build the library again",
            identity::GUID,
            xml::guid()
        ));
    }
    let out = out.ok_or("missing --out FILE.fmu")?;
    let binary = std::fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let entries: [(String, Vec<u8>, u32); 3] = [
        ("modelDescription.xml".into(), xml::model_description().into_bytes(), 0o644),
        (format!("binaries/linux64/{}.so", identity::MODEL_IDENTIFIER), binary, 0o755),
        ("documentation/index.html".into(), xml::documentation_html().into_bytes(), 0o644),
    ];
    for (name, data, mode) in entries {
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(mode);
        zip.start_file(name.as_str(), opts).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&data).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(out)
}

fn main() -> ExitCode {
    match run() {
        Ok(out) => {
            println!("wrote {}", out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("awe-fmu-package: {e}");
            ExitCode::FAILURE
        }
    }
}
