//! Whether a team's auction has settled: what an observer outside the team (a test, the
//! trial runner's measurement) checks, never an agent itself.

use crate::Agent;

/// Whether the `agents` (the live ones of a team) agree on every task's winner, and every
/// winner is one of them and holds the task it is said to win: the allocation is free of
/// conflicts. `false` for no agents.
pub fn conflict_free(agents: &[&Agent]) -> bool {
    let Some(first) = agents.first() else {
        return false;
    };
    let winners = || first.claims().iter().map(|c| c.winner);
    let agree = agents
        .iter()
        .all(|a| a.claims().iter().map(|c| c.winner).eq(winners()));
    let held = |task: usize, w: u32| {
        agents
            .iter()
            .any(|a| a.id() == w && a.bundle().contains(&task))
    };
    agree
        && winners()
            .enumerate()
            .all(|(task, winner)| winner.is_none_or(|w| held(task, w)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::AgentConfig;

    #[test]
    fn two_agents_that_each_claim_the_task_are_not_conflict_free_until_they_talk() {
        let mut a = Agent::new(0, 2, 1, AgentConfig::default(), 0).unwrap();
        let mut b = Agent::new(1, 2, 1, AgentConfig::default(), 0).unwrap();
        a.set_scores(&[Some(1.0)]);
        b.set_scores(&[Some(2.0)]);
        assert!(!conflict_free(&[&a, &b]));
        let from_b = b.poll_transmit(0).unwrap();
        a.handle_datagram(10, 1, &from_b).unwrap();
        // a now agrees that b wins, but b has not heard a: both say b wins, and b holds it.
        assert!(conflict_free(&[&a, &b]));
        // Without b, the claim names an agent that is not there.
        assert!(!conflict_free(&[&a]));
        assert!(!conflict_free(&[]));
    }
}
