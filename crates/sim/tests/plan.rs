//! `plan`: MRBP on the initial positions of a shipped scenario, without motion.

use std::path::Path;
use std::sync::Arc;

use mrbp_cos::{chain, Point};
use mrbp_sim::{plan, PlanOptions, Scenario};

#[test]
fn a_plan_reports_allocations_whose_chain_check_it_can_back_up_and_repeats_itself() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-1.toml");
    let s = Scenario::load(&path, Some(2)).unwrap();
    let model = Arc::new(s.model(None).unwrap());
    let options = PlanOptions { rounds: 20 };
    let a = plan(&s, &model, options).unwrap();
    let r = &a.report;
    assert_eq!(r.allocations.len(), s.poses.len());
    assert_eq!(a.beliefs.len(), s.poses.len());
    assert!(r.messages > 0, "the robots talked");
    assert!((0.0..=1.0).contains(&r.held_fraction));
    if let Some(first) = &r.first_chain {
        assert!(first.messages <= r.messages);
    }
    let allocated: Vec<Point> = r
        .allocations
        .iter()
        .map(|p| Point::new(p.allocated[0], p.allocated[1]))
        .collect();
    let found = chain(&s.map, s.start, &s.goals, &allocated, s.mrbp.sight_range);
    assert_eq!(r.chain_valid, found.is_some());
    assert_eq!(
        r.chain,
        found
            .unwrap_or_default()
            .iter()
            .map(|&k| k as u32)
            .collect::<Vec<_>>()
    );
    for b in &a.beliefs {
        let total: f32 = b.belief.iter().sum();
        assert!(
            (total - 1.0).abs() < 1e-3,
            "robot {}'s belief sums to {total}",
            b.robot
        );
    }
    assert_eq!(
        plan(&s, &model, options).unwrap().report,
        a.report,
        "deterministic"
    );
}
