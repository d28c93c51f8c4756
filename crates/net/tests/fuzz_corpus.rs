//! Replays the committed corpus of the world-protocol fuzz target
//! (`fuzz/corpus/world_protocol`, inputs the fuzzer found that reach different code): every
//! file decodes or errs in both directions without a panic, and what decodes and checks
//! encodes back to the same message.

use std::path::Path;

use mrbp_net::protocol::{decode, encode, ToRobot, ToWorld};

#[test]
fn the_world_protocol_corpus_decodes_or_errs_and_round_trips() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/world_protocol");
    let mut decoded = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let bytes = std::fs::read(entry.unwrap().path()).unwrap();
        if let Ok(m) = decode::<ToWorld>(&bytes) {
            if m.check().is_ok() {
                decoded += 1;
                assert_eq!(decode::<ToWorld>(&encode(&m)).unwrap(), m);
            }
        }
        if let Ok(m) = decode::<ToRobot>(&bytes) {
            if m.check().is_ok() {
                decoded += 1;
                let m = m.clamped();
                assert_eq!(decode::<ToRobot>(&encode(&m)).unwrap(), m);
            }
        }
    }
    assert!(decoded > 0, "the corpus holds no message at all");
}
