//! Serialized FMU states: arbitrary bytes through the FMU's state
//! validation, restore and the steps after it (`awe_fmu::harness::fuzz_state`,
//! which the normal test suite replays over `fuzz/corpus/fmu_state`).

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| awe_fmu::harness::fuzz_state(data));
