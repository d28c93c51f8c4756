//! Fuzzes the datagram decoder, with and without a team key: it must never panic, and what
//! it accepts must be a normalised distribution over the expected states.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_node::wire::{decode, Message, TeamKey};

fuzz_target!(|bytes: &[u8]| {
    for key in [None, Some(TeamKey::new([5; 32]))] {
        if let Ok(d) = decode(bytes, key.as_ref(), 16) {
            if let Message::Advice(m) = d.message {
                for p in m.advice.iter().chain([&m.belief]) {
                    assert_eq!(p.len(), 16);
                    let sum: f32 = p.as_slice().iter().sum();
                    assert!((sum - 1.0).abs() < 1e-3 && p.as_slice().iter().all(|w| w.is_finite()));
                }
            }
        }
    }
});
