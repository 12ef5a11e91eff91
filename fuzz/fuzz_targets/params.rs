//! Bytes as a TOML and as a JSON parameter file through the config parser,
//! `Params::validate` and `Grid::new` on the default gates
//! (`awe_cli::config_file::check_config_bytes`, shared with the normal suite).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = awe_cli::config_file::check_config_bytes(data, true);
    let _ = awe_cli::config_file::check_config_bytes(data, false);
});
