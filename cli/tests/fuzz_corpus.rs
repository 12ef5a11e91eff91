//! Replays every file of the cargo-fuzz seed corpora (`fuzz/corpus/<target>/`)
//! through the functions the targets call, so that a corpus file (or a
//! crash a fuzzer found and someone added there) is a regression test of
//! every CI run, without nightly.

use awe_cli::config_file::check_config_bytes;
use planner::record::fuzz::{check_read, check_read_with};
use planner::record::ReadOptions;

const CORPUS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../fuzz/corpus");

fn files(target: &str) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(format!("{CORPUS}/{target}"))
        .unwrap_or_else(|e| panic!("{CORPUS}/{target}: {e}"))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| (p.display().to_string(), std::fs::read(&p).unwrap()))
        .collect();
    out.sort();
    out
}

#[test]
fn records_corpus_replays() {
    let corpus = files("records");
    assert!(corpus.len() >= 5, "{} files", corpus.len());
    let mut accepted = 0;
    for (name, data) in &corpus {
        // The target's own options, then every option set.
        let _ = check_read(data);
        for resample_s in [None, Some(1800.0), Some(600.0), Some(1.0)] {
            for fill in [false, true] {
                if check_read_with(data, &ReadOptions { resample_s, fill }).is_ok() {
                    accepted += 1;
                }
            }
        }
        eprintln!("replayed {name}");
    }
    assert!(accepted > 0, "no corpus file reads under any options");
}

#[test]
fn params_corpus_replays() {
    let corpus = files("params");
    assert!(corpus.len() >= 3, "{} files", corpus.len());
    let mut accepted = 0;
    for (name, data) in &corpus {
        accepted += usize::from(check_config_bytes(data, true).is_ok());
        accepted += usize::from(check_config_bytes(data, false).is_ok());
        eprintln!("replayed {name}");
    }
    assert!(accepted > 0, "no corpus file parses");
}
