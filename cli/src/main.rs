//! `awe`: the command-line program. The whole program is the library's
//! [`awe_cli::program::run`], which the Python package's `awe` console
//! script calls too; this binary only hands it the arguments.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(awe_cli::program::run(std::env::args_os()))
}
