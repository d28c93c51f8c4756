//! Fuzzes the datagram decoder behind a valid tag: the input is a datagram's header and
//! payload, which the target signs with the team key before decoding, so that the fuzzer
//! explores what an authenticated sender could send, not only the tag check. It must never
//! panic, and what it accepts must be normalised distributions over the expected states.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_node::wire::{decode, Message, TeamKey};

const STATES: usize = 16;

fuzz_target!(|body: &[u8]| {
    let key = TeamKey::new([5; 32]);
    let mut signed = body.to_vec();
    signed.extend_from_slice(&key.tag(body));
    for (bytes, key) in [(body, None), (&signed[..], Some(&key))] {
        let Ok(d) = decode(bytes, key, STATES) else {
            continue;
        };
        match d.message {
            Message::Advice(m) => {
                for p in m.advice.iter().chain([&m.belief]) {
                    assert_eq!(p.len(), STATES);
                    let sum: f32 = p.as_slice().iter().sum();
                    assert!((sum - 1.0).abs() < 1e-3);
                    assert!(p.as_slice().iter().all(|w| w.is_finite() && *w >= 0.0));
                }
            }
            Message::Beacon(b) => {
                assert!(b.allocation.is_none_or(|a| (a as usize) < STATES));
            }
        }
    }
});
