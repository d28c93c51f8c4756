//! Scenario files written from text for a test, on the shipped floor: `FLOOR` in the text
//! stands for the floor's map file.

// Each test binary uses the helpers it needs.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use mrbp_sim::{Scenario, ScenarioError};

/// A scenario file in a temporary folder next to a copy of the shipped floor's path.
pub fn write_scenario(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let floor = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/floor.yaml");
    let text = text.replace("FLOOR", &floor.display().to_string());
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// The field a scenario's text is refused by, and why.
pub fn field_error(text: &str) -> (String, String) {
    let (_dir, path) = write_scenario(text);
    match Scenario::load(&path, None) {
        Err(ScenarioError::Field { field, reason, .. }) => (field, reason),
        other => panic!("expected a field error, got {other:?}"),
    }
}
