//! The radio medium's statistics and faults: loss rate, range cut-off, partitions,
//! duplication, reordering and seeded determinism.

use mrbp_cos::Point;
use mrbp_sim::radio::{Delivery, Destination, Radio, RadioConfig, RadioFault};

fn line(n: usize, spacing: f64) -> Vec<Point> {
    (0..n)
        .map(|i| Point::new(i as f64 * spacing, 0.0))
        .collect()
}

/// Robot 0 broadcasts `n` datagrams, one per millisecond; returns every delivery.
fn broadcast_burst(radio: &mut Radio, at: &[Point], n: u64) -> Vec<Delivery> {
    let mut out = Vec::new();
    for k in 0..n {
        radio
            .send(
                k * 1_000,
                0,
                Destination::Broadcast,
                k.to_le_bytes().to_vec(),
                at,
            )
            .expect("valid robots");
        out.extend(std::iter::from_fn(|| radio.poll(k * 1_000)));
    }
    out.extend(std::iter::from_fn(|| radio.poll(u64::MAX)));
    out
}

#[test]
fn the_loss_rate_matches_the_configured_probability() {
    let cfg = RadioConfig {
        loss: 0.3,
        ..RadioConfig::default()
    };
    let mut radio = Radio::new(cfg, 2, 5).unwrap();
    let got = broadcast_burst(&mut radio, &line(2, 1.0), 20_000);
    let rate = 1.0 - got.len() as f64 / 20_000.0;
    // Binomial standard deviation is about 0.0032: five of them either side.
    assert!((rate - 0.3).abs() < 0.016, "loss rate {rate}");
    let c = radio.counters();
    assert_eq!(c.dropped_loss + c.delivered, c.copies);
}

#[test]
fn only_robots_within_range_hear_a_broadcast() {
    let cfg = RadioConfig {
        range_m: Some(2.5),
        ..RadioConfig::default()
    };
    let mut radio = Radio::new(cfg, 5, 1).unwrap();
    let got = broadcast_burst(&mut radio, &line(5, 1.0), 1);
    let to: Vec<usize> = got.iter().map(|d| d.to).collect();
    assert_eq!(to, vec![1, 2]);
    assert_eq!(radio.counters().dropped_range, 2);
}

#[test]
fn a_partition_separates_its_groups_only_while_it_lasts() {
    let mut radio = Radio::new(RadioConfig::default(), 4, 1).unwrap();
    radio.add_fault(RadioFault::Partition {
        groups: vec![vec![0, 1], vec![2]],
        from_us: 1_000,
        to_us: 2_000,
    });
    let at = line(4, 1.0);
    let hear = |radio: &mut Radio, t: u64| -> Vec<usize> {
        radio
            .send(t, 0, Destination::Broadcast, vec![], &at)
            .unwrap();
        std::iter::from_fn(|| radio.poll(u64::MAX))
            .map(|d| d.to)
            .collect()
    };
    assert_eq!(hear(&mut radio, 0), vec![1, 2, 3]);
    assert_eq!(
        hear(&mut radio, 1_500),
        vec![1, 3],
        "robot 3 is in no group"
    );
    assert_eq!(hear(&mut radio, 2_000), vec![1, 2, 3]);
    assert_eq!(radio.counters().dropped_partition, 1);
}

#[test]
fn reordered_and_duplicated_copies_still_arrive_in_time_order() {
    let cfg = RadioConfig {
        jitter_s: 0.001,
        duplicate: 0.2,
        reorder: 0.2,
        reorder_delay_s: 0.02,
        ..RadioConfig::default()
    };
    let mut radio = Radio::new(cfg, 2, 9).unwrap();
    let got = broadcast_burst(&mut radio, &line(2, 1.0), 2_000);
    assert!(got.windows(2).all(|w| w[0].at_us <= w[1].at_us));
    let dup = radio.counters().duplicated;
    assert!((300..500).contains(&dup), "{dup} duplicates of 2000");
    assert_eq!(got.len() as u64, 2_000 + dup);
    let sent_order: Vec<u64> = got
        .iter()
        .map(|d| u64::from_le_bytes(d.payload[..8].try_into().expect("8-byte payload")))
        .collect();
    assert!(
        sent_order.windows(2).any(|w| w[0] > w[1]),
        "nothing was reordered"
    );
}

#[test]
fn a_seed_reproduces_the_traffic_and_another_seed_changes_it() {
    let cfg = RadioConfig {
        loss: 0.2,
        jitter_s: 0.01,
        duplicate: 0.1,
        reorder: 0.1,
        ..RadioConfig::default()
    };
    let run = |seed| {
        let mut radio = Radio::new(cfg.clone(), 6, seed).unwrap();
        broadcast_burst(&mut radio, &line(6, 1.0), 300)
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}
