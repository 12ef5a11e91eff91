//! Bytes through the record reader with format detection; resample and
//! fill options from the first byte. The invariants are the library's
//! (`planner::record::fuzz::check_read`), shared with the normal suite.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = planner::record::fuzz::check_read(data);
});
