//! The paper's Fig. 4 for one robot: its local evidence, each incoming message and its belief.

use std::path::Path;

use mrbp_cos::{ChainOfSight, Point};
use mrbp_sim::BeliefSnapshot;

use crate::render::render_beliefs;

/// Draws `snapshot` over the model's lattice, with the other robots (`others`) circled, and
/// saves it as a PNG.
pub fn save_beliefs(
    model: &ChainOfSight,
    snapshot: &BeliefSnapshot,
    others: &[Point],
    path: &Path,
) -> anyhow::Result<()> {
    let mut panels = vec![("local evidence".to_owned(), snapshot.local_evidence.clone())];
    for (from, message) in &snapshot.incoming {
        panels.push((format!("message from robot {from}"), message.clone()));
    }
    panels.push((
        format!("belief of robot {}", snapshot.robot),
        snapshot.belief.clone(),
    ));
    let lattice = model.lattice();
    render_beliefs(
        model.map(),
        lattice.points(),
        lattice.spacing_m(),
        &panels,
        others,
    )
    .save_png(path)
}
