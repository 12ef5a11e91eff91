//! `awe`: the command-line front end (arriving with the study).
fn main() {}
