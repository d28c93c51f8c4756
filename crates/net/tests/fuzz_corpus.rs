//! Replays the committed corpus of the world-protocol fuzz target
//! (`fuzz/corpus/world_protocol`, inputs the fuzzer found that reach different code), as the
//! target reads them (first byte odd: the rest signed under a team key): every file decodes
//! or errs in both directions without a panic, and what decodes and checks encodes back to
//! the same message.

use std::path::Path;

use mrbp_net::protocol::{decode, encode, ToRobot, ToWorld};
use mrbp_node::wire::TeamKey;

#[test]
fn the_world_protocol_corpus_decodes_or_errs_and_round_trips() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/world_protocol");
    let team_key = TeamKey::new([0x42; 32]);
    let (mut decoded, mut signed) = (0, 0);
    for entry in std::fs::read_dir(&dir).unwrap() {
        let bytes = std::fs::read(entry.unwrap().path()).unwrap();
        let Some((&choice, rest)) = bytes.split_first() else {
            continue;
        };
        let key = (choice & 1 == 1).then_some(&team_key);
        let mut datagram = rest.to_vec();
        if let Some(key) = key {
            datagram.extend_from_slice(&key.tag(rest));
        }
        if let Ok((seal, m)) = decode::<ToWorld>(&datagram, key) {
            if m.check().is_ok() {
                decoded += 1;
                signed += usize::from(key.is_some());
                assert_eq!(decode(&encode(&m, seal, key), key), Ok((seal, m)));
            }
        }
        if let Ok((seal, m)) = decode::<ToRobot>(&datagram, key) {
            if m.check().is_ok() {
                decoded += 1;
                signed += usize::from(key.is_some());
                let m = m.clamped();
                assert_eq!(decode(&encode(&m, seal, key), key), Ok((seal, m)));
            }
        }
    }
    assert!(decoded > 0, "the corpus holds no message at all");
    assert!(signed > 0, "the corpus holds no signed message");
}
