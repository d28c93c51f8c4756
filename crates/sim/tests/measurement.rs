//! The measurement the simulator and the world server share, on a world whose robots stand
//! still where the minimal chain of paper-3 puts them: formation after the hold time, the
//! cut-vertex kill, the broken chain, and the records.

use std::path::Path;
use std::sync::Arc;

use mrbp_cos::minimal_chain;
use mrbp_sim::trial::{Counts, EventKind, Measurement, HOLD_S, SAMPLE_PERIOD_S};
use mrbp_sim::world::{VelocityCommand, World};
use mrbp_sim::{Fault, ScenarioSource};

#[test]
fn a_standing_chain_forms_after_the_hold_time_and_the_cut_vertex_kill_breaks_it() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-3.toml");
    let source = ScenarioSource::read(&path).unwrap();
    let mut scenario = source.resolve(source.file.clone()).unwrap();
    let model = Arc::new(scenario.model(None).unwrap());
    let chain = minimal_chain(&model, &scenario.goals).expect("paper-3 has a chain");
    assert!(chain.len() >= 2, "a chain with a cut vertex to kill");
    // The chain's robots at its locations, from the start side; one spare at the start.
    let mut file = source.file.clone();
    file.team.poses = chain
        .iter()
        .map(|&l| {
            let p = model.lattice().point(l);
            [p.x, p.y, 0.0]
        })
        .collect();
    file.team.robots = chain.len() + 1;
    scenario = source
        .resolve(file)
        .expect("robots on the chain's locations");
    scenario
        .replace_faults(&[Fault::KillCutVertex { after_chain_s: 2.0 }])
        .unwrap();
    let poses = scenario.poses.clone();
    let params = &scenario.mrbp;
    let mut world = World::new(scenario.map.clone(), params.world_config(), &poses).unwrap();
    let mut m = Measurement::new(&scenario, model.clone(), &world, None);
    let stop = vec![VelocityCommand::STOP; poses.len()];
    let mut killed = Vec::new();
    while world.time() < 15.0 {
        for victim in m.kills_due(&world) {
            world.kill(victim);
            m.killed(world.time(), victim);
            killed.push((victim, world.time()));
        }
        let report = world.step(&stop);
        m.after_step(&world, &report, 0);
        if world.time() < HOLD_S - 1e-6 {
            assert!(
                !m.formed(),
                "formed before the hold time, at {}",
                world.time()
            );
        }
    }
    assert!(m.formed());
    assert_eq!(killed.len(), 1, "one kill: {killed:?}");
    let (victim, at) = killed[0];
    assert!(
        victim < chain.len(),
        "the victim {victim} is one of the chain's robots"
    );
    // Formation is seen HOLD_S after the chain first stood (the first sample), and the kill
    // falls due 2 s after that.
    let first_sample = SAMPLE_PERIOD_S;
    assert!(
        (at - (first_sample + HOLD_S + 2.0)).abs() < 0.11,
        "killed at {at}"
    );
    assert!(m.chain().is_none(), "a cut vertex died: no chain stands");

    let (report, records) = m.finish(&scenario, &world, "test", 0, Counts::default());
    assert!(!report.success, "the chain never re-formed");
    assert_eq!(report.killed, Some(victim as u32));
    assert!(!report.chain_at_end);
    assert!((report.chain_formed_at_s.unwrap() - first_sample).abs() < 1e-9);
    assert_eq!(report.counts.collisions, 0, "nobody moved");
    let samples = (15.0 / SAMPLE_PERIOD_S).round() as usize;
    let pose_lines = records.poses.as_csv().lines().count() - 1;
    assert!(
        pose_lines.abs_diff(samples * poses.len()) <= poses.len(),
        "{pose_lines} lines"
    );
    let whats: Vec<&EventKind> = records.events.iter().map(|e| &e.what).collect();
    // The robot placed in sight of the goal sees it at once; then the chain forms.
    assert!(
        matches!(whats[0], EventKind::GoalSighted { goal: 0 }),
        "{whats:?}"
    );
    assert!(
        matches!(whats[1], EventKind::ChainFormed { .. }),
        "{whats:?}"
    );
    assert!(whats.contains(&&EventKind::Killed));
    assert!(
        records.events.windows(2).all(|w| w[0].t <= w[1].t),
        "events in time order"
    );
    assert!(records.final_chain.is_none());
}
