//! The FMI 3.0 C ABI: every function of `fmi3Functions.h`, `extern "C"`,
//! for a Co-Simulation FMU without event mode, clocks or intermediate
//! update, over the same guard, instance and model as the FMI 2.0 ABI
//! ([`crate::ffi`]); one library exports both (the symbol names do not
//! clash).
//!
//! The instance functions are tables (`fmi_functions!`, as for FMI 2.0):
//! each row has its allowed-state mask ([`crate::machine`], FMI 3.0 names)
//! and runs through the shared guard (live-instance and interface check,
//! state mask, `catch_unwind`, logging, transition). What differs from FMI
//! 2.0:
//!
//! - arrays: a value reference names one variable of the FMI 3 view of the
//!   variable table ([`lookup3`](crate::variables::lookup3)), a per-gate row being one array, and
//!   `nValues` must equal the number of elements the value references hold
//!   (checked before anything is read or written);
//! - types: `Float64`, `Int32`, `UInt64`, `Boolean`, and Enumerations
//!   through `fmi3GetInt64`/`fmi3SetInt64`; the accessor must match the
//!   variable's type; `time` is read-only;
//! - `fmi3Boolean` arguments are read as bytes (any nonzero byte is true),
//!   so that a value other than 0 or 1 from C is not undefined behaviour;
//! - messages are plain text (not format strings) and name FMI 3 functions;
//! - the functions of what this FMU does not provide (Model Exchange,
//!   Scheduled Execution, event mode, clocks, configuration mode,
//!   derivatives, dependencies) exist and fail with `fmi3Error` and a
//!   message saying so.
//!
//! The files, from the top down:
//!
//! - `functions`: the table of the instance functions this FMU provides
//!   (initialization, the accessors of its variables, FMU states, the step);
//! - `unsupported`: the table of those it does not provide, each of which
//!   fails with a message saying why;
//! - `instantiate`: the functions without an instance (the version, the
//!   three instantiations, `fmi3FreeInstance`);
//! - `values`: value references as arrays of the variable table, checked
//!   against the accessor's type, and the accessors' shared bodies;
//! - `log`: the importer's `logMessage`, with the model's messages in FMI
//!   3.0 words;
//! - `types`: the C types of `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`.

mod functions;
mod instantiate;
mod log;
mod types;
mod unsupported;
mod values;

pub use functions::*;
pub use instantiate::*;
pub use types::*;
pub use unsupported::*;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::State;
    use State::*;

    #[test]
    fn every_row_has_a_mask_and_a_unique_fmi3_name() {
        let mut names = std::collections::HashSet::new();
        let all = [functions::spec::ALL, unsupported::spec::ALL].concat();
        for f in &all {
            assert!(f.fmi3 && f.name.starts_with("fmi3") && names.insert(f.name), "{}", f.name);
            assert!(State::ALL.iter().any(|&s| f.mask.allows(s)), "{} is allowed nowhere", f.name);
            assert!(!f.mask.allows(StartAndEnd), "{}", f.name);
        }
        // fmi3Functions.h has 75 functions: 5 without an instance (version,
        // three instantiations, fmi3FreeInstance) and these 70.
        assert_eq!(all.len(), 70);
        let keep: Vec<&str> = all.iter().filter(|f| f.keeps_state_on_error).map(|f| f.name).collect();
        assert_eq!(keep.len(), 6);
        assert!(keep.iter().all(|n| n.contains("FMUState")));
    }
}
