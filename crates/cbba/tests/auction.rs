//! Teams of agents running the auction over an in-memory broadcast medium with loss: they
//! reach a conflict-free assignment, the one CBBA is known to reach with capacity 1 (the
//! sequential greedy: the highest score of all pairs first), and re-run it when one dies.

use mrbp_cbba::{conflict_free, Agent, AgentConfig};
use proptest::prelude::*;

/// A broadcast medium over which every live agent hears every other, each copy lost with
/// probability `loss` (a seeded LCG, so a case reproduces).
struct Team {
    agents: Vec<Agent>,
    alive: Vec<bool>,
    loss: f64,
    rng: u64,
    now_us: u64,
}

const STEP_US: u64 = 10_000;

impl Team {
    fn new(scores: &[Vec<Option<f64>>], loss: f64, seed: u64) -> Team {
        Team::with_config(scores, loss, seed, AgentConfig::default())
    }

    fn with_config(scores: &[Vec<Option<f64>>], loss: f64, seed: u64, config: AgentConfig) -> Team {
        let tasks = scores[0].len();
        let agents = (0..scores.len())
            .map(|i| {
                let mut a = Agent::new(i as u32, scores.len(), tasks, config.clone(), 0)
                    .expect("a valid agent");
                a.set_scores(&scores[i]);
                a
            })
            .collect();
        Team {
            agents,
            alive: vec![true; scores.len()],
            loss,
            rng: seed | 1,
            now_us: 0,
        }
    }

    fn lost(&mut self) -> bool {
        self.rng = self
            .rng
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.rng >> 11) as f64 / (1u64 << 53) as f64) < self.loss
    }

    /// Runs for `seconds`: every step, timeouts, then every bulletin to every live agent.
    fn run(&mut self, seconds: f64) {
        let end = self.now_us + (seconds * 1e6) as u64;
        while self.now_us < end {
            self.now_us += STEP_US;
            let now = self.now_us;
            let mut sent = Vec::new();
            for (i, a) in self.agents.iter_mut().enumerate() {
                if !self.alive[i] {
                    continue;
                }
                if a.poll_timeout() <= now {
                    a.handle_timeout(now);
                }
                if let Some(bytes) = a.poll_transmit(now) {
                    sent.push((i, bytes));
                }
            }
            for (from, bytes) in sent {
                for to in 0..self.agents.len() {
                    if to != from && self.alive[to] && !self.lost() {
                        self.agents[to]
                            .handle_datagram(now, from as u32, &bytes)
                            .expect("a teammate's bulletin is accepted");
                    }
                }
            }
        }
    }

    /// Per task, the agent holding it, when every live agent agrees on every task.
    fn agreed(&self) -> Option<Vec<Option<u32>>> {
        let live: Vec<&Agent> = (0..self.agents.len())
            .filter(|&i| self.alive[i])
            .map(|i| &self.agents[i])
            .collect();
        conflict_free(&live).then(|| live[0].claims().iter().map(|c| c.winner).collect())
    }
}

/// The sequential greedy assignment over agents `alive`: the best remaining pair first, ties
/// to the lower agent, then the lower task.
fn sequential_greedy(scores: &[Vec<Option<f64>>], alive: &[bool]) -> Vec<Option<u32>> {
    let tasks = scores[0].len();
    let mut winner = vec![None; tasks];
    let mut free: Vec<bool> = alive.to_vec();
    loop {
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, row) in scores.iter().enumerate() {
            for (j, s) in row.iter().enumerate() {
                let Some(s) = *s else { continue };
                if !free[i] || winner[j].is_some() {
                    continue;
                }
                if best.is_none_or(|(b, _, _)| s > b) {
                    best = Some((s, i, j));
                }
            }
        }
        let Some((_, i, j)) = best else { break };
        winner[j] = Some(i as u32);
        free[i] = false;
    }
    winner
}

fn scores_strategy() -> impl Strategy<Value = Vec<Vec<Option<f64>>>> {
    (2usize..7, 1usize..5).prop_flat_map(|(agents, tasks)| {
        proptest::collection::vec(
            proptest::collection::vec(proptest::option::weighted(0.9, 1u32..1000), tasks),
            agents,
        )
        .prop_map(|rows| {
            // Distinct integer scores: no ties, so the greedy assignment is unique.
            let mut seen = std::collections::BTreeSet::new();
            rows.into_iter()
                .enumerate()
                .map(|(i, row)| {
                    row.into_iter()
                        .enumerate()
                        .map(|(j, s)| {
                            let s = s?;
                            let unique = s as f64 + (i * 10 + j) as f64 * 1e-3;
                            seen.insert(unique.to_bits()).then_some(unique)
                        })
                        .collect()
                })
                .collect()
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_lossy_team_agrees_on_the_sequential_greedy_assignment(
        scores in scores_strategy(),
        loss in 0.0f64..0.4,
        seed in any::<u64>(),
    ) {
        // Nobody dies here: a loss timeout longer than the run keeps a live winner that loss
        // silenced for a while from being taken for dead at the moment of the check (what
        // the timeout does is the next test's).
        let config = AgentConfig {
            lost_after: std::time::Duration::from_secs(60),
            ..AgentConfig::default()
        };
        let mut team = Team::with_config(&scores, loss, seed, config);
        team.run(20.0);
        let alive = vec![true; scores.len()];
        prop_assert_eq!(team.agreed(), Some(sequential_greedy(&scores, &alive)));
    }
}

#[test]
fn a_dead_winners_task_goes_to_the_best_agent_left() {
    // Agent 0 is best at the only task, agent 2 next best.
    let scores = vec![vec![Some(9.0)], vec![Some(1.0)], vec![Some(5.0)]];
    let mut team = Team::new(&scores, 0.1, 7);
    team.run(5.0);
    assert_eq!(team.agreed(), Some(vec![Some(0)]));
    team.alive[0] = false;
    // Before the loss timeout nobody takes the dead agent's task from it.
    team.run(1.0);
    assert_eq!(team.agents[2].bundle(), &[] as &[usize]);
    team.run(10.0);
    assert_eq!(team.agreed(), Some(vec![Some(2)]));
    assert!(team.agents[1].counters().losses >= 1);
}

#[test]
fn a_silent_team_still_sends_heartbeats_and_a_foreign_datagram_changes_nothing() {
    let scores = vec![vec![Some(2.0), Some(1.0)], vec![Some(1.0), Some(2.0)]];
    let mut team = Team::new(&scores, 0.0, 1);
    team.run(10.0);
    let sent = team.agents[0].counters().sent;
    // Two heartbeats a second, and a handful of bulletins while the claims settle.
    assert!((19..=25).contains(&sent), "sent {sent}");
    let before = team.agents[1].claims().to_vec();
    assert!(team.agents[1]
        .handle_datagram(team.now_us, 0, b"CBBA\x01garbage")
        .is_err());
    assert!(team.agents[1].handle_datagram(team.now_us, 5, b"").is_err());
    assert_eq!(team.agents[1].claims(), before.as_slice());
    assert_eq!(team.agents[1].counters().refused, 2);
}
