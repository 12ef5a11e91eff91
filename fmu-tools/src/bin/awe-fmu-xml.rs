//! Writes `modelDescription/modelDescription.xml` (generated from the
//! variable table); with `--check`, only reports whether the file is current.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let check = std::env::args().any(|a| a == "--check");
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/modelDescription.xml");
    let xml = awe_fmu::xml::model_description();
    let current = std::fs::read_to_string(&path).map(|s| s == xml).unwrap_or(false);
    if check {
        if current {
            println!("{} is current", path.display());
            return ExitCode::SUCCESS;
        }
        eprintln!("{} is stale: run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`", path.display());
        return ExitCode::FAILURE;
    }
    if let Err(e) = std::fs::write(&path, xml) {
        eprintln!("cannot write {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    println!("wrote {}{}", path.display(), if current { " (unchanged)" } else { "" });
    ExitCode::SUCCESS
}
