//! `summary.json`: the figures of a suite, per method and per grid point, beside the paper's.
//!
//! Computed from the rows alone, so that `results.csv` rebuilds it exactly. Rows are taken in
//! id order, so the summary does not depend on the order in which trials finished.

use serde::Serialize;

use super::row::{ResultRow, Status};
use crate::trial::Method;

/// What the paper reports (Sec. VI-A): 5 robots, 5 configurations x 10 trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperFigures {
    /// Successful allocations of the 50 trials.
    pub successes: &'static str,
    /// Messages until a correct arrangement, fewest and most.
    pub messages_until_chain: [u64; 2],
    /// Fault trials that recovered.
    pub recoveries: &'static str,
}

/// The paper's figures.
pub const PAPER: PaperFigures = PaperFigures {
    successes: "50/50",
    messages_until_chain: [10, 80],
    recoveries: "10/10",
};

/// Five numbers of a sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Values in the sample.
    pub n: usize,
    /// Smallest.
    pub min: f64,
    /// Median (mean of the two middle values for an even count).
    pub median: f64,
    /// Mean.
    pub mean: f64,
    /// Largest.
    pub max: f64,
}

impl Stats {
    /// The stats of `values`, or `None` for an empty sample.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Option<Stats> {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            (v[n / 2 - 1] + v[n / 2]) / 2.0
        };
        Some(Stats {
            n,
            min: v[0],
            median,
            mean: v.iter().sum::<f64>() / n as f64,
            max: v[n - 1],
        })
    }
}

/// The figures of a set of trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    /// Trials in the set.
    pub trials: usize,
    /// Trials that ran to their limit (status `ok`).
    pub completed: usize,
    /// Trials that crashed, timed out or could not be set up.
    pub not_completed: usize,
    /// Successful trials.
    pub successes: usize,
    /// `successes / trials`.
    pub success_rate: f64,
    /// Advice messages until the allocations first formed a chain (the paper's measure).
    pub messages_until_allocation_chain: Option<Stats>,
    /// Advice messages until the positions' chain began to stand.
    pub messages_until_position_chain: Option<Stats>,
    /// CBBA: bulletins until the claims were first free of conflicts.
    pub messages_until_agreement: Option<Stats>,
    /// Seconds until the positions' chain began to stand.
    pub time_to_chain_s: Option<Stats>,
    /// Seconds until a robot first saw the goal (0 in a scenario whose goal is known).
    pub time_to_sighting_s: Option<Stats>,
    /// Kilobytes the robots put on the radio in the whole run.
    pub radio_kb: Option<Stats>,
    /// Robots in the chain minus robots in the minimal chain.
    pub extra_robots: Option<Stats>,
    /// Metres driven by the team.
    pub distance_m: Option<Stats>,
    /// Share of the time after formation during which a chain stood.
    pub chain_held_fraction: Option<Stats>,
    /// Seconds from the kill until a chain stood again (fault trials).
    pub recovery_s: Option<Stats>,
    /// Per trial, the longest time one robot went without progress, seconds.
    pub longest_stuck_s: Option<Stats>,
    /// Per trial, contact steps with walls and robots.
    pub contacts: Option<Stats>,
    /// Per trial, contact steps with other robots.
    pub robot_contacts: Option<Stats>,
}

impl Figures {
    /// The figures of `rows`.
    pub fn of(rows: &[&ResultRow]) -> Figures {
        let ok: Vec<&&ResultRow> = rows.iter().filter(|r| r.status == Status::Ok).collect();
        let successes = rows.iter().filter(|r| r.success).count();
        let stat =
            |f: &dyn Fn(&ResultRow) -> Option<f64>| Stats::of(ok.iter().filter_map(|r| f(r)));
        Figures {
            trials: rows.len(),
            completed: ok.len(),
            not_completed: rows.len() - ok.len(),
            successes,
            success_rate: if rows.is_empty() {
                0.0
            } else {
                successes as f64 / rows.len() as f64
            },
            messages_until_allocation_chain: stat(&|r| {
                r.messages_until_allocation_chain.map(|m| m as f64)
            }),
            messages_until_position_chain: stat(&|r| {
                r.messages_until_position_chain.map(|m| m as f64)
            }),
            messages_until_agreement: stat(&|r| r.messages_until_agreement.map(|m| m as f64)),
            time_to_chain_s: stat(&|r| r.chain_formed_at_s),
            time_to_sighting_s: stat(&|r| r.goal_sighted_at_s),
            radio_kb: stat(&|r| r.bytes_sent.map(|b| b as f64 / 1000.0)),
            extra_robots: stat(&ResultRow::extra_robots),
            distance_m: stat(&|r| r.distance_m),
            chain_held_fraction: stat(&|r| r.chain_formed_at_s.and(r.chain_held_fraction)),
            recovery_s: stat(&ResultRow::recovery_s),
            longest_stuck_s: stat(&|r| r.longest_stuck_s),
            contacts: stat(&|r| r.collisions.map(|c| c as f64)),
            robot_contacts: stat(&|r| r.robot_contacts.map(|c| c as f64)),
        }
    }
}

/// The figures of one method on one group of trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GroupFigures {
    /// `base`, a grid's name, or `fault`.
    pub group: String,
    /// The grid point, `key=value;...` (empty for none).
    pub overrides: String,
    /// The method.
    pub method: String,
    /// Its figures.
    #[serde(flatten)]
    pub figures: Figures,
}

/// Ours against the paper's, on the trials comparable to the paper's (MRBP, no grid).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OursFigures {
    /// Successes of MRBP's trials without a fault, `k/n`.
    pub successes: String,
    /// Fewest and most messages until the allocations formed a chain.
    pub messages_until_chain: Option<[f64; 2]>,
    /// MRBP's fault trials whose chain stood again, `k/n`.
    pub recoveries: String,
}

/// The summary of a suite.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// The suite's name.
    pub suite: String,
    /// Rows in `results.csv`.
    pub trials: usize,
    /// The paper's figures.
    pub paper: PaperFigures,
    /// Ours, measured the same way.
    pub ours: OursFigures,
    /// Per method, the trials without a fault.
    pub methods: Vec<GroupFigures>,
    /// Per method, the fault trials.
    pub faults: Vec<GroupFigures>,
    /// Per group, grid point and method, in that order.
    pub groups: Vec<GroupFigures>,
}

impl Summary {
    /// The summary of `rows` of the suite named `suite`.
    pub fn of(suite: &str, rows: &[ResultRow]) -> Summary {
        let mut sorted: Vec<&ResultRow> = rows.iter().collect();
        sorted.sort_by(|a, b| a.id.cmp(&b.id));
        let pick = |f: &dyn Fn(&ResultRow) -> bool| -> Vec<&ResultRow> {
            sorted.iter().copied().filter(|r| f(r)).collect()
        };
        let per_method = |fault: bool| -> Vec<GroupFigures> {
            Method::ALL
                .into_iter()
                .filter_map(|m| {
                    let set = pick(&|r| r.method == m && r.fault.is_empty() != fault);
                    (!set.is_empty()).then(|| GroupFigures {
                        group: if fault { "fault" } else { "all" }.into(),
                        overrides: String::new(),
                        method: m.name().into(),
                        figures: Figures::of(&set),
                    })
                })
                .collect()
        };
        let mut keys: Vec<(String, String, Method)> = sorted
            .iter()
            .map(|r| (r.group.clone(), r.overrides.clone(), r.method))
            .collect();
        keys.sort();
        keys.dedup();
        let groups = keys
            .into_iter()
            .map(|(g, o, m)| GroupFigures {
                figures: Figures::of(&pick(&|r| {
                    r.group == g && r.overrides == o && r.method == m
                })),
                group: g,
                overrides: o,
                method: m.name().into(),
            })
            .collect();
        let base =
            pick(&|r| r.method == Method::Mrbp && r.fault.is_empty() && r.overrides.is_empty());
        let faults = pick(&|r| r.method == Method::Mrbp && !r.fault.is_empty());
        let messages = Stats::of(
            base.iter()
                .filter_map(|r| r.messages_until_allocation_chain.map(|m| m as f64)),
        );
        Summary {
            suite: suite.to_owned(),
            trials: rows.len(),
            paper: PAPER,
            ours: OursFigures {
                successes: format!(
                    "{}/{}",
                    base.iter().filter(|r| r.success).count(),
                    base.len()
                ),
                messages_until_chain: messages.map(|s| [s.min, s.max]),
                recoveries: format!(
                    "{}/{}",
                    faults.iter().filter(|r| r.success).count(),
                    faults.len()
                ),
            },
            methods: per_method(false),
            faults: per_method(true),
            groups,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::spec::TrialSpec;

    fn row(id: &str, method: Method, success: bool, messages: Option<u64>) -> ResultRow {
        let spec = TrialSpec {
            id: id.into(),
            group: "base".into(),
            scenario: "p.toml".into(),
            method,
            seed: 0,
            overrides: vec![],
            fault: None,
            duration_s: None,
        };
        ResultRow {
            status: Status::Ok,
            success,
            messages_until_allocation_chain: messages,
            ..ResultRow::failed(&spec, Status::Ok, "", 0.0)
        }
    }

    #[test]
    fn medians_of_odd_and_even_samples() {
        assert_eq!(Stats::of([3.0, 1.0, 2.0]).map(|s| s.median), Some(2.0));
        assert_eq!(Stats::of([4.0, 1.0, 2.0, 3.0]).map(|s| s.median), Some(2.5));
        assert_eq!(Stats::of([]), None);
    }

    #[test]
    fn ours_counts_mrbp_successes_and_message_range_and_ignores_order() {
        let rows = vec![
            row("b", Method::Mrbp, true, Some(30)),
            row("a", Method::Mrbp, false, Some(12)),
            row("c", Method::Greedy, true, None),
        ];
        let s = Summary::of("t", &rows);
        assert_eq!(s.ours.successes, "1/2");
        assert_eq!(s.ours.messages_until_chain, Some([12.0, 30.0]));
        assert_eq!(s.methods.len(), 2);
        let mut reversed = rows.clone();
        reversed.reverse();
        assert_eq!(Summary::of("t", &reversed), s);
    }
}
