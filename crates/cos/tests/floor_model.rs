//! The shipped floor, the model built on it, its psi cache and the chain functions.

use std::path::Path;

use mrbp_bp::{AllocationModel, Distribution};
use mrbp_cos::{
    chain, floor, greedy_assignment, load_map, minimal_chain, optimal_assignment, ChainOfSight,
    CosParams, LocationId, Point, PsiSource,
};

const START: Point = Point::new(2.0, 10.0);

fn model() -> ChainOfSight {
    ChainOfSight::build(floor(), START, CosParams::default(), None).unwrap()
}

#[test]
fn the_shipped_floor_file_equals_the_generator() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml");
    assert_eq!(load_map(&path).unwrap(), floor());
}

#[test]
fn minimal_chains_on_the_floor_need_two_to_five_robots() {
    let m = model();
    for (goal, robots) in [
        ((13.0, 15.0), 2),
        ((13.0, 2.0), 3),
        ((21.0, 2.0), 3),
        ((25.0, 2.0), 4),
        ((38.5, 2.0), 5),
    ] {
        let goal = Point::new(goal.0, goal.1);
        let c = minimal_chain(&m, &[goal]).unwrap();
        assert_eq!(c.len(), robots, "goal {goal:?}");
        // The locations really form a chain, and no shorter one exists among them.
        let pts: Vec<Point> = c.iter().map(|&id| m.lattice().point(id)).collect();
        let found = chain(m.map(), START, &[goal], &pts, 8.0).unwrap();
        assert_eq!(found.len(), robots);
    }
}

#[test]
fn baselines_assign_the_chain_and_the_optimum_is_no_worse_than_greedy() {
    let m = model();
    let goal = Point::new(21.0, 2.0);
    let robots = [
        Point::new(3.0, 10.0),
        Point::new(20.0, 10.0),
        Point::new(10.0, 9.0),
        Point::new(35.0, 15.0),
    ];
    let best = optimal_assignment(&m, &[goal], &robots).unwrap();
    let greedy = greedy_assignment(&m, &[goal], &robots).unwrap();
    assert_eq!(best.targets.iter().flatten().count(), 3);
    assert!(best.total_m <= greedy.total_m + 1e-9);
    assert!(optimal_assignment(&m, &[goal], &robots[..2]).is_err());
}

#[test]
fn local_evidence_is_the_product_of_its_parts() {
    let m = model();
    let blocked = vec![LocationId(5)];
    let obs = m.observe(Point::new(10.0, 10.0), Some(0), blocked);
    let b = Distribution::uniform(m.states());
    let mut out = vec![0.0; m.states()];
    m.local_evidence(&obs, &[&b], &mut out);
    let parts = obs.local_evidence_parts(m.lattice(), m.params(), &[&b]);
    for (i, &o) in out.iter().enumerate() {
        let p = parts.distance[i] * parts.goal[i] * parts.occupancy[i] * parts.exploration[i];
        assert!((o - p).abs() <= 1e-6 * p.max(1e-30), "state {i}");
    }
    assert_eq!(out[5], 0.0);
    let here = m.lattice().nearest(Point::new(10.0, 10.0)).unwrap();
    assert_eq!(
        Distribution::from_weights(out, None).unwrap().0.argmax(),
        here.index()
    );
}

/// A robot that has not moved and senses what it sensed gives the evidence it gave, and says
/// so without a vector compared; one that moved, sees otherwise or is blocked elsewhere does
/// not.
#[test]
fn an_observation_repeated_where_the_robot_stands_says_it_gives_the_same_evidence() {
    let m = model();
    let here = Point::new(10.0, 10.0);
    let first = m.observe(here, None, vec![LocationId(5)]);
    let again = m.observe_after(Some(&first), here, None, vec![LocationId(5)]);
    assert!(m.same_evidence(&first, &again));
    let b = Distribution::uniform(m.states());
    let (mut a, mut c) = (vec![0.0; m.states()], vec![0.0; m.states()]);
    m.local_evidence(&first, &[&b], &mut a);
    m.local_evidence(&again, &[&b], &mut c);
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&c));
    // Computed anew, equal as it is, it is not known to be the same at a glance.
    assert!(!m.same_evidence(&first, &m.observe(here, None, vec![LocationId(5)])));
    let moved = Point::new(10.5, 10.0);
    for other in [
        m.observe_after(Some(&first), moved, None, vec![LocationId(5)]),
        m.observe_after(Some(&first), here, Some(0), vec![LocationId(5)]),
        m.observe_after(Some(&first), here, None, vec![LocationId(6)]),
    ] {
        assert!(!m.same_evidence(&first, &other), "{:?}", other.position());
    }
}

#[test]
fn a_damaged_or_foreign_psi_cache_is_rebuilt_not_trusted() {
    let dir = tempfile::tempdir().unwrap();
    let first =
        ChainOfSight::build(floor(), START, CosParams::default(), Some(dir.path())).unwrap();
    assert_eq!(first.psi_source(), PsiSource::Built);
    let again =
        ChainOfSight::build(floor(), START, CosParams::default(), Some(dir.path())).unwrap();
    assert_eq!(again.psi_source(), PsiSource::Cached);
    assert_eq!(again.psi(), first.psi());
    let file = std::fs::read_dir(dir.path())
        .unwrap()
        .next()
        .unwrap()
        .unwrap()
        .path();
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    let rebuilt =
        ChainOfSight::build(floor(), START, CosParams::default(), Some(dir.path())).unwrap();
    assert_eq!(rebuilt.psi_source(), PsiSource::Built);
    assert_eq!(rebuilt.psi(), first.psi());
    let mut bad = bytes.clone();
    bad[100] ^= 1;
    std::fs::write(&file, &bad).unwrap();
    let rebuilt =
        ChainOfSight::build(floor(), START, CosParams::default(), Some(dir.path())).unwrap();
    assert_eq!(rebuilt.psi_source(), PsiSource::Built);
}

#[test]
fn a_start_in_a_wall_or_off_the_map_is_an_error() {
    let p = CosParams::default();
    assert!(ChainOfSight::build(floor(), Point::new(0.1, 0.1), p, None).is_err());
    assert!(ChainOfSight::build(floor(), Point::new(-3.0, 1.0), p, None).is_err());
}

/// Where the link margin costs a robot on the shipped floor: the paper's five goals need as
/// many robots with it as without, a goal at (21, 15) one more.
#[test]
fn the_margin_costs_a_robot_only_where_a_link_grazes_the_edge() {
    let m = model();
    let len = |goal: (f64, f64), margin: f64| {
        mrbp_cos::minimal_chain_with_margin(&m, &[Point::new(goal.0, goal.1)], margin)
            .map(|c| c.len())
    };
    for goal in [
        (13.0, 15.0),
        (13.0, 2.0),
        (21.0, 2.0),
        (25.0, 2.0),
        (38.5, 2.0),
    ] {
        assert_eq!(len(goal, 0.2), len(goal, 0.0), "goal {goal:?}");
    }
    assert_eq!(len((21.0, 15.0), 0.2), Some(3));
    assert_eq!(len((21.0, 15.0), 0.1), Some(2));
}

/// A robot stands at a location when it is within half a spacing of it.
#[test]
fn a_robot_stands_at_the_location_within_half_a_spacing() {
    let m = model();
    let id = m.lattice().nearest(Point::new(10.0, 10.0)).unwrap();
    let at = m.lattice().point(id);
    let near = m.observe(Point::new(at.x + 0.2, at.y), None, vec![]);
    let off = m.observe(Point::new(at.x + 0.3, at.y), None, vec![]);
    assert!(m.stands_at(&near, id.index()));
    assert!(!m.stands_at(&off, id.index()));
    assert!(!m.stands_at(&near, m.states()));
}
