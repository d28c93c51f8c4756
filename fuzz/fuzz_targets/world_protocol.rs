//! Fuzzes the world protocol's decoder in both directions: it must never panic, a message it
//! accepts and checks encodes back to bytes that decode to the same message. The first byte
//! chooses the link: odd, the rest is signed here under a team key before it is decoded
//! with that key (so that the fuzzer gets past the tag); even, it is decoded without a key.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_net::protocol::{decode, encode, ToRobot, ToWorld};
use mrbp_node::wire::TeamKey;

fuzz_target!(|bytes: &[u8]| {
    let Some((&choice, rest)) = bytes.split_first() else {
        return;
    };
    let key = TeamKey::new([0x42; 32]);
    let key = (choice & 1 == 1).then_some(&key);
    let mut datagram = rest.to_vec();
    if let Some(key) = key {
        let tag = key.tag(&datagram);
        datagram.extend_from_slice(&tag);
    }
    if let Ok((seal, m)) = decode::<ToWorld>(&datagram, key) {
        if m.check().is_ok() {
            let (_, again): (_, ToWorld) =
                decode(&encode(&m, seal, key), key).expect("a checked message re-encodes");
            assert_eq!(format!("{again:?}"), format!("{m:?}"));
        }
    }
    if let Ok((seal, m)) = decode::<ToRobot>(&datagram, key) {
        if m.check().is_ok() {
            let m = m.clamped();
            let (_, again): (_, ToRobot) =
                decode(&encode(&m, seal, key), key).expect("a checked message re-encodes");
            assert_eq!(format!("{again:?}"), format!("{m:?}"));
        }
    }
});
