//! The paper's Fig. 4 for one robot: its local evidence, each incoming message and its belief.

use std::path::Path;

use mrbp_cos::{ChainOfSight, Point};
use mrbp_sim::BeliefSnapshot;

use crate::render::render_beliefs;

/// Draws `snapshot` over the model's lattice, with the other robots (`others`) circled and
/// `when` (say `at 31.0 s`) in the caption, and saves it as a PNG.
pub fn save_beliefs(
    model: &ChainOfSight,
    snapshot: &BeliefSnapshot,
    when: &str,
    others: &[Point],
    path: &Path,
) -> anyhow::Result<()> {
    let lattice = model.lattice();
    let caption = format!("Robot {} {when}", snapshot.robot);
    render_beliefs(
        model.map(),
        lattice.points(),
        lattice.spacing_m(),
        &panels(snapshot),
        others,
        &caption,
    )
    .save_png(path)
}

/// The panels of `snapshot`, labelled: the evidence, each advice received, the belief.
fn panels(snapshot: &BeliefSnapshot) -> Vec<(String, Vec<f32>)> {
    let mut panels = vec![("local evidence".to_owned(), snapshot.local_evidence.clone())];
    for (from, message) in &snapshot.incoming {
        panels.push((format!("advice from robot {from}"), message.clone()));
    }
    panels.push((
        format!("belief of robot {}", snapshot.robot),
        snapshot.belief.clone(),
    ));
    panels
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;
    use std::path::PathBuf;
    use std::sync::Arc;

    use mrbp_sim::trial::{run_trial, BeliefPick, TrialOptions};
    use mrbp_sim::Scenario;

    use super::*;
    use crate::render::panel_views;

    /// The demo's Fig. 4 (`scenarios/paper-3.toml`, as `mrbp demo` runs it): a recruit of the
    /// formed chain, not its root, holding advice; every panel of the picture shows more
    /// than two colours (it was two black panels with one white pixel each, robot 0's
    /// evidence and belief on a linear scale).
    #[test]
    fn the_demo_picture_shows_a_recruit_with_advice_and_every_panel_has_a_shape() {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/paper-3.toml");
        let mut scenario = Scenario::load(&path, None).expect("the shipped scenario loads");
        scenario.duration_s = 90.0;
        let model = Arc::new(scenario.model(None).expect("its model builds"));
        let options = TrialOptions {
            belief_pick: BeliefPick::Recruit,
            ..TrialOptions::default()
        };
        let outcome = run_trial(&scenario, &model, &options, |_| {
            std::ops::ControlFlow::Continue(())
        })
        .expect("the trial runs");
        let snapshot = outcome.belief.as_ref().expect("a belief was kept");
        let t = outcome.belief_at_s;
        assert!(
            t < scenario.duration_s,
            "taken when the chain formed, not at the end"
        );
        let frame = (outcome.records.frames.iter())
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .expect("frames were recorded");
        let chain = frame.chain.as_ref().expect("the chain stands then");
        let member = chain.iter().position(|&i| i == snapshot.robot as usize);
        assert!(
            member.is_some_and(|k| k + 1 < chain.len()),
            "robot {} is a recruit of the chain {chain:?}, not its root",
            snapshot.robot
        );
        assert!(!snapshot.incoming.is_empty(), "the robot holds advice");
        let panels = panels(snapshot);
        assert!(panels.len() >= 3);

        let map = model.map();
        let lattice = model.lattice();
        let canvas = render_beliefs(map, lattice.points(), lattice.spacing_m(), &panels, &[], "");
        for (view, (label, _)) in panel_views(map, panels.len()).iter().zip(&panels) {
            let mut colours = BTreeSet::new();
            for y in view.top_px()..view.top_px() + view.height_px() {
                for x in view.left_px()..view.left_px() + view.width_px() {
                    colours.insert(canvas.pixel(x, y).expect("inside the canvas").0);
                }
            }
            assert!(colours.len() > 2, "{label}: {} colours", colours.len());
        }
    }
}
