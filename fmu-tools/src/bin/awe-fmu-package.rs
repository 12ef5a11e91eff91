//! Packs the FMUs: `awe-fmu-package --out AweTurbine.fmu [--out3
//! AweTurbine-fmi3.fmu] (--lib LIB.so | --binary PLATFORM=LIB)...`.
//!
//! Each archive holds its `modelDescription.xml` (with
//! `generationDateAndTime` from `SOURCE_DATE_EPOCH`, else the commit date),
//! one library per platform under `binaries/` (no `lib` prefix: importers
//! load `<modelIdentifier>.<so|dll>`; `--lib` is the x86_64 Linux one),
//! `documentation/index.html` and `sources/` (the Rust crates that build
//! the library). One library exports both ABIs, so both FMUs run the same
//! model code. The packager refuses when a committed description is stale.
//! `scripts/package-fmu` and `scripts/dist` build the libraries and call
//! this; the logic is [`awe_fmu_tools`].

use awe_fmu_tools::{generation_epoch, package, DateSource, Package, Platform, PLATFORMS};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: awe-fmu-package --out FILE.fmu [--out3 FILE-fmi3.fmu] (--lib LIB.so | --binary PLATFORM=LIB)... \
                     | awe-fmu-package --list-platforms";

fn run() -> Result<Vec<PathBuf>, String> {
    let (mut out2, mut out3, mut binaries) = (None, None, Vec::new());
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or(format!("`{a}` needs a value; {USAGE}"));
        match a.as_str() {
            "--list-platforms" => {
                // for scripts/dist: FMI 3 tuple, Rust target, library file name
                for p in PLATFORMS {
                    let file = if p.extension == "dll" { "awe_fmu.dll" } else { "libawe_fmu.so" };
                    println!("{} {} {file}", p.fmi3, p.rust_target);
                }
                return Ok(Vec::new());
            }
            "--lib" => binaries.push((PLATFORMS[0], PathBuf::from(value()?))),
            "--binary" => {
                let v = value()?;
                let (name, path) = v.split_once('=').ok_or(format!("--binary `{v}` is not PLATFORM=LIB; {USAGE}"))?;
                binaries.push((Platform::named(name).map_err(|e| e.to_string())?, PathBuf::from(path)));
            }
            "--out" => out2 = Some(PathBuf::from(value()?)),
            "--out3" => out3 = Some(PathBuf::from(value()?)),
            _ => return Err(format!("unknown argument `{a}`; {USAGE}")),
        }
    }
    let out2 = out2.ok_or(format!("missing --out FILE.fmu; {USAGE}"))?;
    if binaries.is_empty() {
        return Err(format!("no library: give --lib or --binary; {USAGE}"));
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let epoch = std::env::var("SOURCE_DATE_EPOCH").ok();
    let (epoch_s, from) = generation_epoch(epoch.as_deref(), &root).map_err(|e| e.to_string())?;
    if from == DateSource::Fallback {
        eprintln!(
            "awe-fmu-package: no SOURCE_DATE_EPOCH and no git commit: generationDateAndTime is the fixed {}",
            awe_fmu::xml::generation_date(epoch_s)
        );
    }
    package(&Package { binaries, out2, out3, root, epoch_s }).map_err(|e| e.to_string())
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
