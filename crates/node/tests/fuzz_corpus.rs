//! Runs the decoder over every file of the fuzz target's seed corpus: files named `valid-*`
//! must decode, all others must be rejected, none may panic.

use std::fs;
use std::path::Path;

use mrbp_node::wire::decode;

#[test]
fn every_seed_of_the_decode_corpus_decodes_as_its_name_says() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/decode");
    let mut entries: Vec<_> = fs::read_dir(&dir)
        .expect("the seed corpus is committed")
        .map(|e| e.expect("a readable directory entry").path())
        .collect();
    entries.sort();
    assert!(
        entries.len() >= 5,
        "seed corpus has {} files",
        entries.len()
    );
    for path in entries {
        let bytes = fs::read(&path).expect("a readable seed");
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        let result = decode(&bytes, None, 16);
        assert_eq!(
            result.is_ok(),
            name.starts_with("valid-"),
            "{name}: {result:?}"
        );
    }
}
