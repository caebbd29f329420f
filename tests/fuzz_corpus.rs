//! Replays every committed fuzz input (fuzz/corpus/<target>/*) through the same entry
//! points as the fuzz targets (fuzz/src/lib.rs, included here), so that the ordinary
//! test run needs no fuzzer and every crash once found stays fixed. The corpus is the
//! minimised set of inputs that reached new code, plus the regression input of each
//! crash found (see fuzz/README.md).

#[path = "../fuzz/src/lib.rs"]
mod entry;

use std::path::Path;

/// Run `target` on every file of fuzz/corpus/`name`; returns how many there were.
fn replay(name: &str, target: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(name);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let mut failed = Vec::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        if std::panic::catch_unwind(|| target(&data)).is_err() {
            failed.push(p.display().to_string());
        }
    }
    assert!(
        failed.is_empty(),
        "{name}: {} of {} corpus inputs break the contract:\n{}",
        failed.len(),
        files.len(),
        failed.join("\n")
    );
    files.len()
}

#[test]
fn hand_file_corpus() {
    assert!(replay("hand_file", entry::hand_file) > 0, "empty corpus");
}

#[test]
fn scenario_file_corpus() {
    assert!(
        replay("scenario_file", entry::scenario_file) > 0,
        "empty corpus"
    );
}

#[test]
fn task_file_corpus() {
    assert!(replay("task_file", entry::task_file) > 0, "empty corpus");
}

#[test]
fn evaluator_corpus() {
    assert!(replay("evaluator", entry::evaluator) > 0, "empty corpus");
}
