//! Spreading a suite over machines: shard `K/N` runs every `N`-th trial of the suite's
//! order, starting with the `K`-th, and the shards' rows merge back into the suite's order.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use super::{ResultRow, TrialSpec};

/// Shard `index + 1` of `count`: the trials at positions `index`, `index + count`, ... of
/// the suite's order. Written `K/N` with `1 <= K <= N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// The whole suite: shard 1 of 1.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether the trial at `position` of the suite's order is this shard's.
    pub fn takes(&self, position: usize) -> bool {
        position % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("`{s}`: expected K/N with 1 <= K <= N, for instance 2/8");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (k.parse().map_err(|_| bad())?, n.parse().map_err(|_| bad())?);
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard {
            index: k - 1,
            count: n,
        })
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

/// Two results files hold different rows for one trial.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("trial {id} has two different rows (from {first} and {second})")]
pub struct MergeConflict {
    /// The trial.
    pub id: String,
    /// Where the first row came from.
    pub first: String,
    /// Where the other came from.
    pub second: String,
}

/// The rows of several results files (each named by its source) as one, in the suite's
/// order: a trial of `specs` comes at its place, rows of trials no longer in the suite come
/// after, by id. A trial found twice must have the same row both times.
pub fn merge_rows(
    specs: &[TrialSpec],
    sources: Vec<(String, Vec<ResultRow>)>,
) -> Result<Vec<ResultRow>, MergeConflict> {
    let mut by_id: BTreeMap<String, (String, ResultRow)> = BTreeMap::new();
    for (source, rows) in sources {
        for row in rows {
            match by_id.get(&row.id) {
                Some((first, kept)) if super::csv::line(kept) != super::csv::line(&row) => {
                    return Err(MergeConflict {
                        id: row.id.clone(),
                        first: first.clone(),
                        second: source.clone(),
                    })
                }
                Some(_) => {}
                None => {
                    by_id.insert(row.id.clone(), (source.clone(), row));
                }
            }
        }
    }
    let mut merged: Vec<ResultRow> = specs
        .iter()
        .filter_map(|s| by_id.remove(&s.id).map(|(_, r)| r))
        .collect();
    merged.extend(by_id.into_values().map(|(_, r)| r));
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_order_between_them_and_read_as_written() {
        let shards: Vec<Shard> = (1..=3).map(|k| format!("{k}/3").parse().unwrap()).collect();
        for position in 0..10 {
            assert_eq!(shards.iter().filter(|s| s.takes(position)).count(), 1);
        }
        assert!(shards[1].takes(1) && shards[1].takes(4));
        assert_eq!(shards[2].to_string(), "3/3");
        assert!(Shard::ALL.takes(7));
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", "-1/2"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
