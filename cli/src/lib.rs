//! The front end of the `awe` program: the program itself as a function
//! ([`program::run`], which the binary and the Python package's console
//! script call), command-line arguments, parameter files, the record loading
//! the subcommands share, and the outputs (tables, report files, figures).
//! The science lives in the `planner` library; this crate only reads, calls
//! it and writes, so that the FMU links the science without any of this.

pub mod args;
pub mod cap;
pub mod compare;
pub mod config_file;
pub mod figures;
pub mod files;
pub mod finite;
pub mod fit;
pub mod html;
pub mod program;
pub mod report;
pub mod scale;
pub mod study;
pub mod verdicts;
