//! Which robot a chain recruits next: the one an assignment of the free robots it hears to
//! the places the chain still needs gives the next place (the nearest-successor rule).
//!
//! A chain grows one stage at a time from the goal, and taking for each stage the robot
//! nearest its place is greedy: the robot standing by the start is taken for a middle place,
//! and the last place, by the start, goes to a robot at the far end of the floor (paper-5,
//! seed 9: 36.5 m driven, the chain at 82.9 s against the optimum's 41.9 s). The places the
//! chain still needs follow from the compatibility kernel alone, each row's peak leading to
//! the next, so a robot can weigh the whole rest of the chain when it picks its successor.

use mrbp_bp::SparseKernel;
use pathfinding::prelude::{kuhn_munkres_min, Matrix};

use crate::RobotId;

/// The most places ahead a chooser looks at: a chain of more robots is rare, and the
/// assignment's cost grows with the cube of its size.
pub const MAX_PLACES_AHEAD: usize = 12;

/// The most candidates a chooser weighs, the nearest to any place first.
pub const MAX_CANDIDATES: usize = 12;

/// The places a chain whose end stands at `from` still needs: the peak of `from`'s row of
/// `psi`, the peak of that one's, and so on until a place whose row is uniform (it sees the
/// start), a place met twice, or [`MAX_PLACES_AHEAD`].
pub fn places_ahead(psi: &SparseKernel, from: usize) -> Vec<usize> {
    psi.peaks_from(from, MAX_PLACES_AHEAD)
}

/// For each of `candidates` (each with the travel from where it stands to every place, in
/// the order of the places), the total travel of the best assignment that gives it the first
/// place: it takes the first place and the others are assigned to the rest (Hungarian
/// method, whole centimetres). Empty without places.
pub fn totals_for_first(candidates: &[(RobotId, Vec<f32>)]) -> Vec<(RobotId, f32)> {
    let places = candidates.first().map_or(0, |c| c.1.len());
    if places == 0 {
        return Vec::new();
    }
    (0..candidates.len())
        .map(|c| {
            let rest: Vec<&[f32]> = (candidates.iter().enumerate())
                .filter(|&(k, _)| k != c)
                .map(|(_, (_, t))| &t[1..])
                .collect();
            (candidates[c].0, candidates[c].1[0] + least_total(&rest))
        })
        .collect()
}

/// The total travel, given each candidate's travel to every remaining place, of the best
/// assignment of one candidate to a place (as many pairs as the fewer of the two).
pub fn least_total(travel: &[&[f32]]) -> f32 {
    let places = travel.first().map_or(0, |t| t.len());
    if travel.is_empty() || places == 0 {
        return 0.0;
    }
    let cm = |x: f32| (x * 100.0).round() as i64;
    // The Hungarian method wants no more rows than columns.
    let (rows, columns) = (travel.len().min(places), travel.len().max(places));
    let weights: Vec<i64> = if travel.len() <= places {
        travel
            .iter()
            .flat_map(|t| t.iter().map(|&x| cm(x)))
            .collect()
    } else {
        (0..places)
            .flat_map(|k| travel.iter().map(move |t| cm(t[k])))
            .collect()
    };
    match Matrix::from_vec(rows, columns, weights) {
        Ok(m) => kuhn_munkres_min(&m).0 as f32 / 100.0,
        Err(_) => f32::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_by_the_start_is_left_for_the_place_by_the_start() {
        // Two places: a middle one and one by the start. Robot 1 stands by the start (1 m
        // from it, 10 m from the middle); robot 2 at the far end (12 m from the middle,
        // 36 m from the start's place). Greedy takes robot 1 for the middle: 10 + 36.
        let candidates = vec![
            (RobotId(1), vec![10.0, 1.0]),
            (RobotId(2), vec![12.0, 36.0]),
        ];
        assert_eq!(
            totals_for_first(&candidates),
            vec![(RobotId(1), 46.0), (RobotId(2), 13.0)]
        );
    }

    #[test]
    fn more_candidates_than_places_and_the_reverse_assign_the_fewer() {
        let a: &[f32] = &[3.0, 9.0];
        let b: &[f32] = &[4.0, 1.0];
        let c: &[f32] = &[1.0, 8.0];
        assert_eq!(least_total(&[a, b, c]), 2.0);
        let one: &[f32] = &[5.0, 2.0, 7.0];
        assert_eq!(least_total(&[one]), 2.0);
        assert_eq!(least_total(&[]), 0.0);
        assert_eq!(totals_for_first(&[]), vec![]);
    }
}
