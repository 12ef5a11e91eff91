//! Writes the generated model descriptions, `modelDescription/modelDescription.xml`
//! (FMI 2.0) and `modelDescription/fmi3/modelDescription.xml` (FMI 3.0), from
//! the variable table; with `--check`, only reports whether both are current.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let check = std::env::args().any(|a| a == "--check");
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../modelDescription");
    let files = [
        (dir.join("modelDescription.xml"), awe_fmu::xml::model_description()),
        (dir.join("fmi3/modelDescription.xml"), awe_fmu::xml3::model_description()),
    ];
    let mut ok = true;
    for (path, xml) in files {
        let current = std::fs::read_to_string(&path).map(|s| s == xml).unwrap_or(false);
        if check {
            if current {
                println!("{} is current", path.display());
            } else {
                eprintln!("{} is stale: run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`", path.display());
                ok = false;
            }
            continue;
        }
        let written = path.parent().map_or(Ok(()), std::fs::create_dir_all).and_then(|()| std::fs::write(&path, xml));
        match written {
            Ok(()) => println!("wrote {}{}", path.display(), if current { " (unchanged)" } else { "" }),
            Err(e) => {
                eprintln!("cannot write {}: {e}", path.display());
                ok = false;
            }
        }
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
