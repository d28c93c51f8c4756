//! Fuzzes the world protocol's decoder in both directions: it must never panic, a message it
//! accepts and checks encodes back to bytes that decode to the same message.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_net::protocol::{decode, encode, ToRobot, ToWorld};

fuzz_target!(|bytes: &[u8]| {
    if let Ok(m) = decode::<ToWorld>(bytes) {
        if m.check().is_ok() {
            let again: ToWorld = decode(&encode(&m)).expect("a checked message re-encodes");
            assert_eq!(format!("{again:?}"), format!("{m:?}"));
        }
    }
    if let Ok(m) = decode::<ToRobot>(bytes) {
        if m.check().is_ok() {
            let m = m.clamped();
            let again: ToRobot = decode(&encode(&m)).expect("a checked message re-encodes");
            assert_eq!(format!("{again:?}"), format!("{m:?}"));
        }
    }
});
