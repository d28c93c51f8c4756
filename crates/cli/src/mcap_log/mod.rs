//! `run.mcap`: a run folder's record as an MCAP log that Foxglove and Lichtblick open without
//! a plugin: JSON messages under Foxglove's well-known schema names.
//!
//! | topic | schema | messages |
//! |---|---|---|
//! | `/map` | `foxglove.Grid` | one, at 0 s: the occupancy grid (1 occupied, 0 free) |
//! | `/robots` | `foxglove.SceneUpdate` | one per pose sample: a disc and the number of each robot |
//! | `/allocations` | `foxglove.SceneUpdate` | one per allocation change: a ring at the robot's new place |
//! | `/events` | `foxglove.Log` | one per event of `events.jsonl`, the event as its text |
//! | `/robot_N/belief` | `foxglove.Grid` | one per belief sample of robot N (`beliefs.jsonl`): fields `belief`, `evidence`, `advice_from_J` over the lattice |
//!
//! Each schema is a JSON Schema of the fields written (this project's own text, naming the
//! well-known type Foxglove reads by its name). Messages are written in time order.

mod messages;

use std::io::BufWriter;
use std::path::Path;

use anyhow::Context as _;
use mrbp_cos::Lattice;
use mrbp_sim::trial::{BeliefFrame, EventKind, Records};
use mrbp_sim::Scenario;

use messages::{allocation_update, belief_grid, grid, log, robots_update, Schemas};

/// The topics of `run.mcap`, in the order of the table above.
pub const TOPICS: [&str; 4] = ["/map", "/robots", "/allocations", "/events"];

/// The robots' beliefs for `run.mcap`: the lattice they are over, and the samples.
pub type Beliefs<'a> = (&'a Lattice, &'a [BeliefFrame]);

/// Writes `path` from a run's scenario and records, and the beliefs when there are any.
pub fn write_mcap(
    path: &Path,
    scenario: &Scenario,
    records: &Records,
    beliefs: Option<Beliefs<'_>>,
) -> anyhow::Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    let options = mcap::WriteOptions::new().compression(None);
    let mut out = mcap::Writer::with_options(BufWriter::new(file), options)
        .with_context(|| format!("cannot start {}", path.display()))?;
    let mut channels = Vec::new();
    for (topic, (name, schema)) in TOPICS.iter().zip(Schemas::ALL) {
        let schema_id = out.add_schema(name, "jsonschema", schema.as_bytes())?;
        channels.push(out.add_channel(schema_id, topic, "json", &Default::default())?);
    }
    let grid_schema = out.add_schema(
        Schemas::ALL[0].0,
        "jsonschema",
        Schemas::ALL[0].1.as_bytes(),
    )?;
    for robot in 0..scenario.poses.len() {
        let topic = format!("/robot_{robot}/belief");
        channels.push(out.add_channel(grid_schema, &topic, "json", &Default::default())?);
    }
    // (time, topic index, message), sorted by time: the log reads in order.
    let mut queue: Vec<(f64, usize, String)> = vec![(0.0, 0, grid(&scenario.map))];
    for (t, poses) in pose_samples(records.poses.as_csv()) {
        queue.push((t, 1, robots_update(t, &poses)));
    }
    for e in &records.events {
        if let (EventKind::Allocation { to }, Some(robot)) = (&e.what, e.robot) {
            queue.push((e.t, 2, allocation_update(e.t, robot as usize, *to)));
        }
        let text = serde_json::to_string(e)?;
        queue.push((e.t, 3, log(e.t, e.robot, &text)));
    }
    if let Some((lattice, frames)) = beliefs {
        for frame in frames {
            let topic = TOPICS.len() + frame.robot as usize;
            queue.push((frame.t, topic, belief_grid(lattice, frame)));
        }
    }
    queue.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut sequence = vec![0u32; channels.len()];
    for (t, topic, message) in queue {
        let nanos = (t.max(0.0) * 1e9).round() as u64;
        sequence[topic] += 1;
        let header = mcap::records::MessageHeader {
            channel_id: channels[topic],
            sequence: sequence[topic],
            log_time: nanos,
            publish_time: nanos,
        };
        out.write_to_known_channel(&header, message.as_bytes())?;
    }
    out.finish()
        .with_context(|| format!("cannot finish {}", path.display()))?;
    Ok(())
}

/// One robot's pose in a sample: `(robot, x, y, theta)`.
pub type RobotPose = (usize, f64, f64, f64);

/// The poses of `poses.csv` grouped by sample time.
fn pose_samples(csv: &str) -> Vec<(f64, Vec<RobotPose>)> {
    let mut samples: Vec<(f64, Vec<RobotPose>)> = Vec::new();
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let parsed = (|| {
            Some((
                f.first()?.parse::<f64>().ok()?,
                f.get(1)?.parse::<usize>().ok()?,
                f.get(2)?.parse::<f64>().ok()?,
                f.get(3)?.parse::<f64>().ok()?,
                f.get(4)?.parse::<f64>().ok()?,
            ))
        })();
        // The log is written by this program; a line it cannot read is skipped.
        let Some((t, robot, x, y, theta)) = parsed else {
            continue;
        };
        match samples.last_mut() {
            Some((last, poses)) if *last == t => poses.push((robot, x, y, theta)),
            _ => samples.push((t, vec![(robot, x, y, theta)])),
        }
    }
    samples
}
