//! A run's output folder: every file a subcommand writes goes through here, so that errors
//! name the path and the layout stays in one place.

use std::path::{Path, PathBuf};

use anyhow::Context;
use mrbp_sim::trial::BeliefFrame;
use serde_json::{json, Value};

use crate::base64::base64;

/// An output folder that exists.
#[derive(Debug, Clone)]
pub struct RunDir {
    root: PathBuf,
}

impl RunDir {
    /// Creates the folder (and its parents) if needed.
    pub fn create(root: &Path) -> anyhow::Result<Self> {
        std::fs::create_dir_all(root)
            .with_context(|| format!("cannot create the output folder {}", root.display()))?;
        Ok(Self {
            root: root.to_owned(),
        })
    }

    /// The path of a file in the folder.
    pub fn path(&self, name: &str) -> PathBuf {
        self.root.join(name)
    }

    /// Writes a file whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> anyhow::Result<()> {
        let path = self.path(name);
        std::fs::write(&path, bytes).with_context(|| format!("cannot write {}", path.display()))
    }

    /// Writes a value as pretty JSON with a final newline.
    pub fn write_json<T: serde::Serialize>(&self, name: &str, value: &T) -> anyhow::Result<()> {
        let mut text = serde_json::to_string_pretty(value)?;
        text.push('\n');
        self.write(name, text.as_bytes())
    }

    /// Writes the files every run folder has: the resolved `scenario.toml`, `run` as
    /// `run.json`, `poses.csv`, `events.jsonl` (one JSON object a line) and `chain.csv` (each
    /// change of the chain of the positions) from `records`,
    /// and, with `picture`, `run.png`: the map, every robot's path, the chain when it first
    /// stood and at the end, and the times.
    pub fn write_run<R: serde::Serialize>(
        &self,
        scenario: &mrbp_sim::Scenario,
        run: &R,
        robots: &[mrbp_sim::trial::RobotReport],
        records: &mrbp_sim::trial::Records,
        picture: bool,
    ) -> anyhow::Result<()> {
        self.write("scenario.toml", scenario.to_toml().as_bytes())?;
        self.write_json("run.json", run)?;
        self.write("poses.csv", records.poses.as_csv().as_bytes())?;
        let mut lines = String::new();
        for e in &records.events {
            lines.push_str(&serde_json::to_string(e)?);
            lines.push('\n');
        }
        self.write("events.jsonl", lines.as_bytes())?;
        let chains = mrbp_sim::trial::ChainChange::csv(&records.chain_changes);
        self.write("chain.csv", chains.as_bytes())?;
        if !picture {
            return Ok(());
        }
        let alive: Vec<bool> = robots.iter().map(|r| r.alive).collect();
        let sites: Vec<mrbp_cos::Point> = scenario.sites.iter().map(|s| s.point()).collect();
        let picture = crate::render::RunPicture {
            start: scenario.start,
            goals: &scenario.goals,
            sites: &sites,
            trajectories: &records.trajectories,
            alive: &alive,
            end_chain: records.final_chain.as_deref(),
            end_s: records.end_s,
            formed: records.formed_chain.as_ref(),
        };
        crate::render::render_run(&scenario.map, &picture).save_png(&self.path("run.png"))
    }

    /// Writes what the viewer shows of the robots' minds: `locations.csv` (`index,x,y`, the
    /// lattice) and `beliefs.jsonl`, one [`belief_json`] line per sample.
    pub fn write_beliefs(
        &self,
        lattice: &mrbp_cos::Lattice,
        beliefs: &[BeliefFrame],
    ) -> anyhow::Result<()> {
        let mut csv = String::from("index,x,y\n");
        for (i, p) in lattice.points().iter().enumerate() {
            csv.push_str(&format!("{i},{:.4},{:.4}\n", p.x, p.y));
        }
        self.write("locations.csv", csv.as_bytes())?;
        let mut lines = String::new();
        for frame in beliefs {
            lines.push_str(&belief_json(frame).to_string());
            lines.push('\n');
        }
        self.write("beliefs.jsonl", lines.as_bytes())
    }

    /// Where `psi` is cached between runs: `MRBP_CACHE_DIR` if set, else `.psi-cache` beside
    /// the output folder, so that every run under `runs/` shares one cache.
    pub fn cache_dir(&self) -> PathBuf {
        match std::env::var_os("MRBP_CACHE_DIR") {
            Some(dir) => PathBuf::from(dir),
            None => self
                .root
                .parent()
                .unwrap_or(Path::new("."))
                .join(".psi-cache"),
        }
    }
}

/// One line of `beliefs.jsonl`: `t`, `robot`, and `belief`, `evidence` and each neighbour's
/// `advice` (an object by neighbour id) as base64 of one byte per location, in the order of
/// `locations.csv`, scaled so that each one's peak is 255.
pub fn belief_json(frame: &BeliefFrame) -> Value {
    let advice: serde_json::Map<String, Value> = frame
        .advice
        .iter()
        .map(|(j, heat)| (j.to_string(), Value::from(base64(heat.as_bytes()))))
        .collect();
    json!({
        "t": frame.t,
        "robot": frame.robot,
        "belief": base64(frame.belief.as_bytes()),
        "evidence": base64(frame.evidence.as_bytes()),
        "advice": advice,
    })
}
