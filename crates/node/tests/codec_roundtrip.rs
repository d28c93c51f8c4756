//! Property tests of the codec: every message round-trips within the quantisation, never
//! exceeds the budget, and reports the mass it dropped.

use mrbp_bp::Distribution;
use mrbp_node::wire::{decode, encode, Ack, BeaconMessage, Message, Outgoing, Stamp, TeamKey};
use mrbp_node::RobotId;
use proptest::prelude::*;

fn distribution(states: usize) -> impl Strategy<Value = Distribution> {
    prop::collection::vec(prop_oneof![Just(0.0f32), 0.0f32..1.0], states).prop_map(|mut w| {
        w[0] += 1e-3;
        Distribution::from_weights(w, None)
            .expect("finite weights")
            .0
    })
}

proptest! {
    #[test]
    fn advice_round_trips_within_the_budget(
        (states, a, b) in (1usize..400).prop_flat_map(|n| (Just(n), distribution(n), distribution(n))),
        key_byte in any::<u8>(),
        budget in 120usize..1500,
        keyed in any::<bool>(),
        (sender, epoch, sequence, recipient) in (any::<u32>(), any::<u32>(), any::<u64>(), any::<u32>()),
    ) {
        let key = keyed.then(|| TeamKey::new([key_byte; 32]));
        let stamp = Stamp { sender: RobotId(sender), epoch, sequence };
        let body = Outgoing::Advice { recipient: RobotId(recipient), stage: Some(recipient % 7), advice: Some(&a), belief: &b };
        let e = encode(stamp, &body, key.as_ref(), budget).expect("fits");
        prop_assert!(e.bytes.len() <= budget);
        let d = decode(&e.bytes, key.as_ref(), states).expect("decodes");
        prop_assert_eq!(d.header.sender, RobotId(sender));
        prop_assert_eq!(d.header.sequence, sequence);
        let Message::Advice(m) = d.message else { panic!("advice decoded as another kind") };
        prop_assert_eq!(m.recipient, RobotId(recipient));
        prop_assert_eq!(m.stage, Some(recipient % 7));
        let advice = m.advice.as_ref().expect("advice was sent");
        for (sent, got, dropped) in [(&a, advice, e.advice_dropped), (&b, &m.belief, e.belief_dropped)] {
            let sum: f32 = got.as_slice().iter().sum();
            prop_assert!((sum - 1.0).abs() < 1e-4);
            prop_assert!((0.0..=1.0).contains(&dropped));
            // The mass reported dropped is the mass of the states that did not arrive.
            let missing: f64 = sent.as_slice().iter().zip(got.as_slice())
                .filter(|&(_, &g)| g == 0.0)
                .map(|(&p, _)| f64::from(p))
                .sum();
            prop_assert!((f64::from(dropped) - missing).abs() < 1e-5, "dropped {} missing {}", dropped, missing);
            if dropped < 1e-6 {
                // Nothing but sub-quantum masses dropped: every state within quantisation.
                prop_assert!(sent.max_abs_diff(got) < 1e-3, "diff {}", sent.max_abs_diff(got));
            }
        }
    }

    #[test]
    fn beacons_round_trip(
        sender in any::<u32>(),
        epoch in any::<u32>(),
        sequence in any::<u64>(),
        stage in prop::option::of(any::<u32>()),
        allocation in prop::option::of(0u32..7),
        anchor in prop::option::of(any::<u32>()),
        successor in prop::option::of(any::<u32>()),
        at in prop::option::of(0u32..7),
        acks in prop::collection::vec((any::<u32>(), any::<u64>()), 0..8),
    ) {
        let stamp = Stamp { sender: RobotId(sender), epoch, sequence };
        let acks = acks.into_iter().map(|(sender, sequence)| Ack { sender, sequence }).collect();
        let beacon = BeaconMessage { stage, allocation, anchor, successor, at, acks };
        let e = encode(stamp, &Outgoing::Beacon(beacon.clone()), None, 1200).expect("fits");
        let d = decode(&e.bytes, None, 7).expect("decodes");
        prop_assert_eq!(d.message, Message::Beacon(beacon));
        prop_assert_eq!((d.header.epoch, d.header.sequence), (epoch, sequence));
    }

    #[test]
    fn arbitrary_bytes_never_panic_the_decoder(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        let _ = decode(&bytes, None, 50);
        let _ = decode(&bytes, Some(&TeamKey::new([1; 32])), 50);
    }
}
