//! Who this FMU is: model identifier, FMI version strings, log categories,
//! the GUID and the stable hash behind it. A leaf: every layer reads it,
//! it reads nothing of the crate.
//!
//! The GUID is a hash of the model description written with a placeholder
//! GUID ([`guid_of`]), so that it changes whenever the interface does. The
//! model description is generated from the variable table ([`crate::xml`]),
//! which sits above every layer of the FMU; so the binary takes its GUID from
//! the committed, generated `modelDescription/modelDescription.xml` at
//! compile time ([`GUID`]). A test fails when that file is stale, and the
//! packager refuses to package then, so the GUID of the binary and of the
//! packaged description always agree.
//!
//! The FMI 3.0 interface has its own description
//! (`modelDescription/fmi3/modelDescription.xml`) and so its own
//! `instantiationToken` ([`INSTANTIATION_TOKEN`], the same hash of that
//! description), taken from the committed file in the same way. The saved
//! FMU state identifies the model ([`GUID`]), which both interfaces share.

use std::ffi::CStr;

/// The FMU's model identifier: binary name and function-name prefix.
pub const MODEL_IDENTIFIER: &str = "AweTurbine";

/// The FMI version implemented (`fmiVersion`, `fmi2GetVersion`).
pub const FMI_VERSION: &CStr = c"2.0";

/// The FMI 3.0 version implemented (`fmiVersion`, `fmi3GetVersion`).
pub const FMI3_VERSION: &CStr = c"3.0";

/// `author` of both model descriptions (as in `CITATION.cff`).
pub const AUTHOR: &str = "The awe-altitude contributors";

/// `copyright` of both model descriptions: the notice of `LICENSE-MIT`.
pub const COPYRIGHT: &str = "Copyright (c) 2026 the awe-altitude contributors";

/// `license` of both model descriptions: the workspace's licence.
pub const LICENSE: &str = env!("CARGO_PKG_LICENSE");

/// The types platform (`fmi2GetTypesPlatform`).
pub const TYPES_PLATFORM: &CStr = c"default";

/// Log categories `(name, description)` of the model description.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    ("logEvents", "Initialization summary and other non-error events (debug logging)"),
    ("logStatusWarning", "Calls that complete with fmi2Warning (always logged)"),
    ("logStatusError", "Calls that fail with fmi2Error, with the reason (always logged)"),
];

/// Index of `logEvents` in [`LOG_CATEGORIES`].
pub const LOG_EVENTS: usize = 0;
/// Index of `logStatusWarning` in [`LOG_CATEGORIES`].
pub const LOG_STATUS_WARNING: usize = 1;
/// Index of `logStatusError` in [`LOG_CATEGORIES`].
pub const LOG_STATUS_ERROR: usize = 2;

/// Stands for the GUID in the text the GUID is the hash of.
pub const GUID_PLACEHOLDER: &str = "@GUID@";

/// The committed model description (generated; see the module documentation).
const COMMITTED_DESCRIPTION: &str = include_str!("../../modelDescription/modelDescription.xml");

/// The GUID of this build: the `guid` attribute of the committed model
/// description, which is [`guid_of`] the description as generated.
pub const GUID: &str = attribute(COMMITTED_DESCRIPTION, b"guid=\"");

/// The committed FMI 3.0 model description (generated, as the FMI 2.0 one).
const COMMITTED_DESCRIPTION3: &str = include_str!("../../modelDescription/fmi3/modelDescription.xml");

/// The FMI 3.0 `instantiationToken` of this build: the attribute of the
/// committed FMI 3.0 description, which is [`guid_of`] that description as
/// generated with [`GUID_PLACEHOLDER`] as its token.
pub const INSTANTIATION_TOKEN: &str = attribute(COMMITTED_DESCRIPTION3, b"instantiationToken=\"");

/// 64-bit FNV-1a: a stable hash (the same in every process and build).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The GUID of a model description written with [`GUID_PLACEHOLDER`] as
/// its GUID: `{8-4-4-4-12}` hex digits of two FNV-1a hashes of the text.
pub fn guid_of(description: &str) -> String {
    let h1 = fnv1a(description.as_bytes());
    let h2 = fnv1a(format!("awe-fmu:{description}").as_bytes());
    let hex = format!("{h1:016x}{h2:016x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

/// The value of the first attribute starting with `key` (`name="`) in
/// `text`, up to the next `"`; fails the build when there is none.
const fn attribute(text: &'static str, key: &[u8]) -> &'static str {
    let b = text.as_bytes();
    let mut i = 0;
    while i + key.len() <= b.len() {
        let mut j = 0;
        while j < key.len() && b[i + j] == key[j] {
            j += 1;
        }
        if j == key.len() {
            let (_, rest) = b.split_at(i + key.len());
            let mut n = 0;
            while n < rest.len() && rest[n] != b'"' {
                n += 1;
            }
            let (value, _) = rest.split_at(n);
            return match std::str::from_utf8(value) {
                Ok(s) => s,
                Err(_) => panic!("the attribute is not UTF-8"),
            };
        }
        i += 1;
    }
    panic!("a committed model description lacks its guid or instantiationToken attribute")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn guid_is_well_formed_and_the_hash_stable() {
        assert_eq!(GUID.len(), 38);
        assert!(GUID.starts_with('{') && GUID.ends_with('}'));
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(guid_of("x").len(), 38);
        assert_eq!(attribute(r#"<a b="1" guid="{x}">"#, b"guid=\""), "{x}");
        assert_eq!(INSTANTIATION_TOKEN.len(), 38);
        assert_ne!(INSTANTIATION_TOKEN, GUID, "the two descriptions differ, so do their hashes");
    }
}
