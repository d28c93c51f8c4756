//! A run's output folder: every file a subcommand writes goes through here, so that errors
//! name the path and the layout stays in one place.

use std::path::{Path, PathBuf};

use anyhow::Context;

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
    /// `run.json`, `poses.csv` and `events.jsonl` (one JSON object a line) from `records`,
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
        if !picture {
            return Ok(());
        }
        let alive: Vec<bool> = robots.iter().map(|r| r.alive).collect();
        let picture = crate::render::RunPicture {
            start: scenario.start,
            goal: scenario.goal,
            trajectories: &records.trajectories,
            alive: &alive,
            end_chain: records.final_chain.as_deref(),
            end_s: records.end_s,
            formed: records.formed_chain.as_ref(),
        };
        crate::render::render_run(&scenario.map, &picture).save_png(&self.path("run.png"))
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
