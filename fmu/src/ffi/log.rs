//! How an instance reports: the severity of a message ([`Level`]) and the
//! importer's callback behind it ([`Sink`]), which each interface implements
//! for its own C callback (FMI 2.0 `logger`, FMI 3.0 `logMessage`). This
//! module knows neither callback type; the interfaces know this one.

use std::ffi::CString;

/// The severity of a message, as both interfaces have it (`fmiXOK` ...
/// `fmiXFatal`); each interface maps it to its own status type.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Level {
    /// Information (debug logging).
    Ok,
    /// Completed, with something to report.
    Warning,
    /// Not completed, the instance can go on.
    Discard,
    /// Failed.
    Error,
}

impl Level {
    /// Whether a message of this level is sent whatever `loggingOn` and the
    /// debug-logging categories say: warnings and worse, in both
    /// interfaces. The FMI 3.0 standard's development branch makes error
    /// logging mandatory ("Make error logging mandatory"); without it an
    /// importer that starts with `loggingOn = false` (fmusim's default)
    /// shows only that a call failed, never why. Information (debug
    /// logging) still waits for `loggingOn` or `fmiXSetDebugLogging`.
    pub(crate) fn always_logged(self) -> bool {
        self >= Level::Warning
    }
}

/// The importer's logging callback of one instance, with its environment.
pub(crate) trait Sink {
    /// Whether the instance was created through the FMI 3.0 interface.
    fn fmi3(&self) -> bool;
    /// A message of the shared model (which names FMI 2.0 functions) in
    /// this interface's terms.
    fn localize(&self, msg: &str) -> String;
    /// Sends `msg` as it is (escaped for the importer) in `category`.
    fn send(&self, level: Level, category: &str, msg: &str);
}

/// `msg` as a C string with NUL bytes dropped and every `escape` doubled:
/// FMI 2.0 importers format the message (`%`), FMI 3.0 ones may replace
/// `#<value reference>#` by a variable name (`#`).
pub(crate) fn c_message(msg: &str, escape: char) -> CString {
    let doubled: String = msg
        .chars()
        .filter(|&c| c != '\0')
        .flat_map(|c| std::iter::repeat_n(c, if c == escape { 2 } else { 1 }))
        .collect();
    CString::new(doubled).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn warnings_and_errors_are_always_logged_information_is_not() {
        assert!(!Level::Ok.always_logged());
        assert!(Level::Warning.always_logged() && Level::Discard.always_logged() && Level::Error.always_logged());
    }

    #[test]
    fn messages_lose_nul_bytes_and_double_the_escape() {
        assert_eq!(c_message("50% of #3#\0!", '%').to_bytes(), b"50%% of #3#!");
        assert_eq!(c_message("50% of #3#\0!", '#').to_bytes(), b"50% of ##3##!");
    }
}
