//! The importer's `logMessage` of `fmi3InstantiateCoSimulation` as the
//! shared instance logs through it ([`Sink`]), with the model's messages,
//! which name FMI 2.0 functions, in FMI 3.0 words.

use super::types::{fmi3InstanceEnvironment, fmi3LogMessageCallback};
use crate::ffi::log::{c_message, Level, Sink};

/// A message of the shared model, which names FMI 2.0 functions, with the
/// FMI 3.0 names instead.
fn fmi3_names(msg: &str) -> String {
    const NAMES: [(&str, &str); 6] = [
        ("fmi2SetReal", "fmi3SetFloat64"),
        ("fmi2GetReal", "fmi3GetFloat64"),
        ("fmi2SetInteger", "fmi3SetInt32/fmi3SetInt64"),
        ("fmi2GetInteger", "fmi3GetInt32/fmi3GetInt64"),
        ("fmi2SetupExperiment", "fmi3EnterInitializationMode"),
        ("fmi2DeSerializeFMUstate", "fmi3DeserializeFMUState"),
    ];
    if !msg.contains("fmi2") {
        return msg.to_string();
    }
    let mut m = msg.to_string();
    for (a, b) in NAMES {
        m = m.replace(a, b);
    }
    m.replace("fmi2", "fmi3")
}

/// The `logMessage` of `fmi3InstantiateCoSimulation` (NULL: no logging),
/// with the instance's environment.
pub(super) struct Logger {
    pub(super) logger: Option<fmi3LogMessageCallback>,
    pub(super) env: fmi3InstanceEnvironment,
}

impl Sink for Logger {
    fn fmi3(&self) -> bool {
        true
    }

    fn localize(&self, msg: &str) -> String {
        fmi3_names(msg)
    }

    fn send(&self, level: Level, category: &str, msg: &str) {
        let Some(logger) = self.logger else { return };
        let category = c_message(category, '#');
        let message = c_message(msg, '#');
        // SAFETY: `logger` is the importer's callback given to
        // fmi3InstantiateCoSimulation; the strings are valid, NUL-terminated
        // and outlive the call.
        unsafe { logger(self.env, level.into(), category.as_ptr(), message.as_ptr()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_messages_name_fmi3_functions() {
        assert_eq!(
            fmi3_names("parameter `tau` is fixed: set it before fmi2ExitInitializationMode (or call fmi2Reset)"),
            "parameter `tau` is fixed: set it before fmi3ExitInitializationMode (or call fmi3Reset)"
        );
        assert_eq!(
            fmi3_names("unknown value reference 7 for fmi2SetReal"),
            "unknown value reference 7 for fmi3SetFloat64"
        );
    }
}
