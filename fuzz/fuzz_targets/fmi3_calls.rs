//! FMI 3.0 call sequences: arbitrary bytes decoded into array getters and
//! setters (right and wrong `nValues`, unknown value references, bad
//! values), steps, lifecycle calls and FMU-state round trips on one
//! instance (`awe_fmu::harness::fmi3_calls`, which the normal test suite
//! replays over `fuzz/corpus/fmi3_calls` and on seeded random sequences).

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    awe_fmu::harness::fmi3_calls(data);
});
