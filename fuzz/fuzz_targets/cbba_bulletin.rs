//! Fuzzes CBBA's bulletin decoder and an agent's merge: no input panics, what decodes
//! re-encodes to itself, and an agent fed any datagram keeps a bundle within its capacity
//! whose tasks it claims.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mrbp_cbba::{Agent, AgentConfig, Bulletin};

const TASKS: usize = 3;
const AGENTS: usize = 5;

fuzz_target!(|bytes: &[u8]| {
    // The byte after magic and version is a small sender id in a valid bulletin.
    let from = bytes.get(5).map_or(1, |b| u32::from(*b) % AGENTS as u32);
    if let Ok(b) = Bulletin::decode(bytes, from, TASKS, AGENTS) {
        assert_eq!(Bulletin::decode(&b.encode(), from, TASKS, AGENTS), Ok(b));
    }
    let mut agent = Agent::new(0, AGENTS, TASKS, AgentConfig::default(), 0).expect("an agent");
    agent.set_scores(&[Some(0.5), Some(0.25), None]);
    let _ = agent.handle_datagram(1_000, from, bytes);
    assert!(agent.bundle().len() <= 1);
    for &task in agent.bundle() {
        assert_eq!(agent.claims()[task].winner, Some(0));
    }
});
