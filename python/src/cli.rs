//! The `awe` command-line program inside the extension module, for the
//! wheel's `awe` console script (`awe/_cli.py`): the Rust program itself
//! ([`awe_cli::program::run`]), not a Python re-implementation, so that
//! `pip install awe-altitude` gives the same output, files and exit codes
//! as the `awe` binary of a source build. It writes to the process's own
//! file descriptors 1 and 2, as the binary does.

use pyo3::prelude::*;
use std::ffi::OsString;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Exit status of a Rust program whose `main` panicked: what the `awe`
/// binary returns then.
const PANIC_EXIT_CODE: u8 = 101;

/// Runs the `awe` program on `args` (the program's name first) without the
/// GIL and returns its exit status. Ctrl-C does what the process's SIGINT
/// disposition says (the console script restores the default, which ends
/// the process as it ends the binary). A panic is reported by Rust's panic
/// hook on stderr and gives status 101, as in the binary.
#[pyfunction]
fn cli_main(py: Python<'_>, args: Vec<OsString>) -> u8 {
    py.detach(|| catch_unwind(AssertUnwindSafe(|| awe_cli::program::run(args))).unwrap_or(PANIC_EXIT_CODE))
}

/// Adds [`cli_main`] to the extension module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cli_main, m)?)
}
