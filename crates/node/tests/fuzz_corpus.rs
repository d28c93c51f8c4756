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

/// The signed target's corpus (datagram bodies the target signs): each, signed with the
/// target's key, decodes or errs without a panic, and the `valid-*` seeds decode.
#[test]
fn every_body_of_the_signed_corpus_signed_decodes_or_errs() {
    let key = mrbp_node::wire::TeamKey::new([5; 32]);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/decode_signed");
    let mut valid = 0;
    for entry in fs::read_dir(&dir).expect("the corpus is committed") {
        let path = entry.expect("a readable directory entry").path();
        let mut bytes = fs::read(&path).expect("a readable seed");
        let tag = key.tag(&bytes);
        bytes.extend_from_slice(&tag);
        let result = decode(&bytes, Some(&key), 16);
        let name = path
            .file_name()
            .and_then(|n| n.to_str())
            .unwrap_or_default();
        if name.starts_with("valid-") {
            assert!(result.is_ok(), "{name}: {result:?}");
            valid += 1;
        }
    }
    assert_eq!(valid, 3, "the three seeds");
}
