//! Packs the FMUs: `awe-fmu-package --lib <libawe_fmu.so> --out <AweTurbine.fmu> [--out3 <AweTurbine-fmi3.fmu>]`.
//!
//! The FMI 2.0 archive holds `modelDescription.xml`,
//! `binaries/linux64/AweTurbine.so` (no `lib` prefix: importers load
//! `<modelIdentifier>.so`) and `documentation/index.html`; the FMI 3.0
//! archive the FMI 3.0 `modelDescription.xml`, the same library as
//! `binaries/x86_64-linux/AweTurbine.so` and its documentation. One library
//! exports both ABIs, so both FMUs run the same model code. Everything is
//! generated from the same variable table as the binary, which carries the
//! GUID and the instantiation token of the committed descriptions; so the
//! packager refuses when either is stale (they would disagree).
//! `scripts/package-fmu` builds the library and calls this.

use awe_fmu::{identity, xml, xml3};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::write::SimpleFileOptions;

const USAGE: &str = "usage: awe-fmu-package --lib LIB.so --out FILE.fmu [--out3 FILE-fmi3.fmu]";

fn write_zip(out: &Path, entries: Vec<(String, Vec<u8>, u32)>) -> Result<(), String> {
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    for (name, data, mode) in entries {
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated).unix_permissions(mode);
        zip.start_file(name.as_str(), opts).map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&data).map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

fn run() -> Result<Vec<PathBuf>, String> {
    let (mut lib, mut out, mut out3) = (None, None, None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--lib" => lib = args.next().map(PathBuf::from),
            "--out" => out = args.next().map(PathBuf::from),
            "--out3" => out3 = args.next().map(PathBuf::from),
            _ => return Err(format!("unknown argument `{a}`; {USAGE}")),
        }
    }
    let lib = lib.ok_or(format!("missing --lib LIB.so; {USAGE}"))?;
    let out = out.ok_or(format!("missing --out FILE.fmu; {USAGE}"))?;
    let stale = |file: &str, has: &str, now: &str| {
        format!(
            "modelDescription/{file} is stale ({has}, the variable table gives {now}): \
             run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`, then build the library again"
        )
    };
    if xml::guid() != identity::GUID {
        return Err(stale("modelDescription.xml", identity::GUID, xml::guid()));
    }
    if xml3::instantiation_token() != identity::INSTANTIATION_TOKEN {
        return Err(stale("fmi3/modelDescription.xml", identity::INSTANTIATION_TOKEN, xml3::instantiation_token()));
    }
    let binary = std::fs::read(&lib).map_err(|e| format!("cannot read {}: {e}", lib.display()))?;
    let so = |platform: &str| format!("binaries/{platform}/{}.so", identity::MODEL_IDENTIFIER);
    write_zip(
        &out,
        vec![
            ("modelDescription.xml".into(), xml::model_description().into_bytes(), 0o644),
            (so("linux64"), binary.clone(), 0o755),
            ("documentation/index.html".into(), xml::documentation_html().into_bytes(), 0o644),
        ],
    )?;
    let mut written = vec![out];
    if let Some(out3) = out3 {
        write_zip(
            &out3,
            vec![
                ("modelDescription.xml".into(), xml3::model_description().into_bytes(), 0o644),
                (so("x86_64-linux"), binary, 0o755),
                ("documentation/index.html".into(), xml3::documentation_page().into_bytes(), 0o644),
            ],
        )?;
        written.push(out3);
    }
    Ok(written)
}

fn main() -> ExitCode {
    match run() {
        Ok(files) => {
            for f in files {
                println!("wrote {}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("awe-fmu-package: {e}");
            ExitCode::FAILURE
        }
    }
}
