//! The C ABIs of FMI 2.0 ([`fmi2`]) and FMI 3.0 ([`fmi3`]), `extern "C"`,
//! exported by one library (the symbol names do not clash), over one shared
//! part that neither of them is imported by. The layers, top-down:
//!
//! 1. [`fmi2`] and [`fmi3`]: the C types of each interface and its
//!    functions, the instance functions generated from tables
//!    ([`fmi_functions!`]; one for FMI 2.0, the provided and the unsupported
//!    functions for FMI 3.0): each row writes an FMI function once,
//!    with its allowed-state mask (and, where the call changes the state,
//!    the state after it) beside it, and a body that runs through
//!    [`guard::call`];
//! 2. `guard`: the registry of live instances and the one helper every
//!    instance function runs through: pointer check, interface check, state
//!    mask ([`crate::machine`]), `catch_unwind`, a failure turned into a
//!    logged message plus `fmiXError` (the instance is then Terminated, as in
//!    the Reference FMUs), and safety against an importer calling back into
//!    the instance from a callback (re-entrant calls refused, a free deferred
//!    until the call returns);
//! 3. `instance`: one instance (the model, its machine state, logging
//!    settings, FMU states) and the bodies both interfaces share; `log`:
//!    message levels and the callback each interface implements.
//!
//! Pointers are checked for null before slices are formed; `n == 0` never
//! touches the arrays.

#![allow(non_camel_case_types, non_snake_case)]

pub mod fmi2;
pub mod fmi3;
mod guard;
mod instance;
mod log;

/// The `n` elements at `p` (empty when `n == 0`, whatever `p` is).
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` valid elements.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], String> {
    if n == 0 {
        return Ok(&[]);
    }
    non_null(p, what)?;
    // SAFETY: non-null, and the caller guarantees `n` valid elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable variant of [`slice`].
///
/// # Safety
/// When `n > 0` and `p` is not null, `p` must point to `n` writable elements.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], String> {
    if n == 0 {
        return Ok(&mut []);
    }
    non_null(p, what)?;
    // SAFETY: non-null, and the caller guarantees `n` writable elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// The folder of a `file:` URI (FMI 2.0's `fmuResourceLocation`:
/// `file:///dir`, `file://localhost/dir` or `file:/dir`, percent-encoded);
/// `None` for another scheme or a malformed escape.
pub(crate) fn path_of_file_uri(uri: &str) -> Option<std::path::PathBuf> {
    let rest = match uri.strip_prefix("file://") {
        Some(r) => r.strip_prefix("localhost").unwrap_or(r),
        None => uri.strip_prefix("file:")?,
    };
    if !rest.starts_with('/') {
        return None;
    }
    let mut bytes = Vec::with_capacity(rest.len());
    let mut it = rest.bytes();
    while let Some(b) = it.next() {
        if b == b'%' {
            let hex = [it.next()?, it.next()?];
            bytes.push(u8::from_str_radix(std::str::from_utf8(&hex).ok()?, 16).ok()?);
        } else {
            bytes.push(b);
        }
    }
    Some(std::path::PathBuf::from(String::from_utf8(bytes).ok()?))
}

pub(crate) fn non_null<T>(p: *const T, what: &str) -> Result<(), String> {
    if p.is_null() {
        Err(format!("argument `{what}` must not be NULL"))
    } else {
        Ok(())
    }
}

// ------------------------------------------------------------------------
// The table of instance functions
// ------------------------------------------------------------------------

/// Generates the instance functions of one interface from their rows. The
/// table starts with the interface's handle and status types and the
/// [`crate::machine::Function`] defaults of its rows (`instance: T, status: S, defaults: D;`),
/// then a row is
///
/// ```text
/// /// docs
/// [unsafe] fn fmiXName(arg: type, ...) { mask: MASK [, then: Some(State)] [, keeps_state_on_error: true] }
///     |instance [, function]| { body }
/// ```
///
/// and becomes the `#[no_mangle] extern "C"` function `fmiXName(c, arg, ...)`
/// whose body runs through [`guard::call`] with the row's [`crate::machine::Function`]
/// (`spec::fmiXName`: the name, the fields given, the defaults for the
/// rest). The body sees the instance and, when it names a second
/// parameter, the row's `Function`; it returns `Result<S, String>`.
/// (The `[$unsafe:tt]` after `unsafe` is never written: it only gives the
/// optional keyword a metavariable, so that it can be repeated in the output.)
macro_rules! fmi_functions {
    (
        instance: $C:ty, status: $S:ty, defaults: $D:expr;
        $(
            $(#[$doc:meta])*
            $(unsafe $([$unsafe:tt])?)? fn $name:ident($($arg:ident: $ty:ty),* $(,)?)
                { $($field:ident: $value:expr),* $(,)? }
                |$inst:pat_param $(, $func:pat_param)?| $body:block
        )*
    ) => {
        /// The state-machine half of every row of the table.
        #[allow(non_upper_case_globals)]
        pub(super) mod spec {
            use super::*;
            $(
                pub(super) const $name: $crate::machine::Function =
                    $crate::machine::Function { name: stringify!($name), $($field: $value,)* ..$D };
            )*
            /// Every row of the table.
            #[cfg(test)]
            pub(crate) const ALL: &[$crate::machine::Function] = &[$($name),*];
        }
        $(
            $(#[$doc])*
            #[no_mangle]
            pub $(unsafe $($unsafe)?)? extern "C" fn $name(c: $C, $($arg: $ty),*) -> $S {
                $crate::ffi::guard::call(
                    c,
                    &spec::$name,
                    |$inst: &mut $crate::ffi::instance::Instance, _func: &'static $crate::machine::Function| -> Result<$S, String> {
                        $(let $func = _func;)?
                        $body
                    },
                )
            }
        )*
    };
}
pub(crate) use fmi_functions;

#[cfg(test)]
mod tests {
    use super::path_of_file_uri;
    use std::path::PathBuf;

    #[test]
    fn file_uris_give_their_folder() {
        assert_eq!(path_of_file_uri("file:///tmp/fmu/resources"), Some(PathBuf::from("/tmp/fmu/resources")));
        assert_eq!(path_of_file_uri("file://localhost/a%20b/"), Some(PathBuf::from("/a b/")));
        assert_eq!(path_of_file_uri("file:/x"), Some(PathBuf::from("/x")));
        for bad in ["http://x/y", "file://host/x", "file:///a%2", "file:///a%zz", "relative"] {
            assert_eq!(path_of_file_uri(bad), None, "{bad}");
        }
    }
}
