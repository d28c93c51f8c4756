//! Suite files: one TOML file names the scenarios, seeds, methods, parameter grids and fault
//! trials of an experiment.
//!
//! ```toml
//! name = "paper"
//! scenarios = ["../scenarios/paper-1.toml"]   # relative to this file
//! seeds = [0, 1, 2]
//! methods = ["mrbp", "optimal", "greedy"]     # default: ["mrbp"]
//! duration_s = 300                            # optional: overrides every scenario's
//!
//! [[grid]]                                    # optional; without one, the scenarios as written
//! name = "loss"
//! values = { "radio.loss" = [0.0, 0.1, 0.3] } # every combination of the listed values
//!
//! [[fault]]                                   # extra trials with a fault injected
//! kill = "cut-vertex"
//! after_chain_s = 5
//! seeds = [0, 1]                              # default: the suite's seeds
//! methods = ["mrbp"]                          # default: ["mrbp"]
//! values = { "mrbp.inference" = ["sum-product", "max-product"] }  # optional, as a grid's
//! ```
//!
//! A grid key is a dotted path into the scenario file (`radio.loss`, `radio.range_m`,
//! `team.robots`, `mrbp.sight_range`, `duration_s`, ...); the string `"unlimited"` removes
//! the key so that it takes its default (for `radio.range_m`: no range limit). The values are
//! checked when each trial's scenario is resolved.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::ExperimentError;
use crate::trial::Method;
use crate::KillTarget;

/// A suite's keys as written.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuiteFile {
    /// The suite's name, for the report's title.
    pub name: String,
    /// Scenario files, relative to the suite file.
    pub scenarios: Vec<PathBuf>,
    /// Seeds: each gives every scenario its random poses and every random stream of a run.
    pub seeds: Vec<u64>,
    /// Methods run on every scenario and seed.
    #[serde(default = "default_methods")]
    pub methods: Vec<Method>,
    /// Overrides every scenario's simulated time limit, seconds.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// Parameter grids.
    #[serde(default, rename = "grid")]
    pub grids: Vec<GridFile>,
    /// Fault trials.
    #[serde(default, rename = "fault")]
    pub faults: Vec<SuiteFault>,
}

fn default_methods() -> Vec<Method> {
    vec![Method::Mrbp]
}

/// One `[[grid]]` table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridFile {
    /// The grid's name: the `group` column of its trials.
    pub name: String,
    /// Per dotted scenario key, the values to try; every combination runs.
    pub values: BTreeMap<String, Vec<toml::Value>>,
    /// Methods of this grid; default: the suite's.
    #[serde(default)]
    pub methods: Option<Vec<Method>>,
}

/// One `[[fault]]` table of a suite.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuiteFault {
    /// Which robot to kill, as in a scenario's `[[fault]]`.
    pub kill: KillTarget,
    /// For a robot id: the simulated time of the kill, seconds.
    #[serde(default)]
    pub at_s: Option<f64>,
    /// For `"cut-vertex"` and `"chain-member"`: seconds after the chain first stands.
    #[serde(default)]
    pub after_chain_s: Option<f64>,
    /// For `"chain-member"`: the places in the standing chain (from the start side, from
    /// 0) to kill, one trial each.
    #[serde(default)]
    pub members: Option<Vec<u32>>,
    /// Seeds of the fault trials of each scenario; default: the suite's seeds.
    #[serde(default)]
    pub seeds: Option<Vec<u64>>,
    /// Scenarios of the fault trials, relative to the suite file; default: the suite's.
    /// A fault trial needs a team that can span a chain without the robot it kills.
    #[serde(default)]
    pub scenarios: Option<Vec<PathBuf>>,
    /// Methods of the fault trials; default: MRBP only.
    #[serde(default = "default_methods")]
    pub methods: Vec<Method>,
    /// Per dotted scenario key, the values to try, as a `[[grid]]`'s: the fault trials run
    /// at every combination (once, as the scenario has it, without any).
    #[serde(default)]
    pub values: BTreeMap<String, Vec<toml::Value>>,
}

/// A checked suite: scenario paths resolved against the suite's folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Suite {
    /// The suite file.
    pub path: PathBuf,
    /// Its keys, with `scenarios` made relative to the working directory.
    pub file: SuiteFile,
}

impl Suite {
    /// Reads and checks a suite file; errors name the file and the line or field.
    pub fn load(path: &Path) -> Result<Self, ExperimentError> {
        let text = std::fs::read_to_string(path).map_err(|source| ExperimentError::Read {
            file: path.to_owned(),
            cause: source,
        })?;
        Self::parse(path, &text)
    }

    /// Parses and checks a suite's text; `path` names it in errors and anchors the scenarios.
    pub fn parse(path: &Path, text: &str) -> Result<Self, ExperimentError> {
        let mut file: SuiteFile = toml::from_str(text).map_err(|e| ExperimentError::Syntax {
            file: path.to_owned(),
            message: located(text, &e),
        })?;
        let field = |field: String, reason: &str| ExperimentError::Field {
            file: path.to_owned(),
            field,
            reason: reason.to_owned(),
        };
        if file.scenarios.is_empty() {
            return Err(field("scenarios".into(), "name at least one scenario"));
        }
        if file.seeds.is_empty() {
            return Err(field("seeds".into(), "name at least one seed"));
        }
        if file.methods.is_empty() {
            return Err(field("methods".into(), "name at least one method"));
        }
        if let Some(d) = file.duration_s {
            if !(d.is_finite() && d > 0.0) {
                return Err(field(
                    "duration_s".into(),
                    "must be a positive number of seconds",
                ));
            }
        }
        for (i, grid) in file.grids.iter().enumerate() {
            if grid.values.is_empty() {
                return Err(field(format!("grid[{i}].values"), "name at least one key"));
            }
            for (key, values) in &grid.values {
                if values.is_empty() {
                    return Err(field(
                        format!("grid[{i}].values.{key}"),
                        "list at least one value",
                    ));
                }
            }
            if grid.methods.as_ref().is_some_and(Vec::is_empty) {
                return Err(field(
                    format!("grid[{i}].methods"),
                    "name at least one method",
                ));
            }
            if grid.name.is_empty() || grid.name.contains(['/', '\\', ',']) {
                return Err(field(
                    format!("grid[{i}].name"),
                    "must be non-empty without `/`, `\\` or `,`",
                ));
            }
        }
        let base = path.parent().unwrap_or(Path::new("."));
        for s in &mut file.scenarios {
            *s = base.join(&*s);
        }
        for (i, fault) in file.faults.iter_mut().enumerate() {
            if let Some(scenarios) = &mut fault.scenarios {
                if scenarios.is_empty() {
                    return Err(field(
                        format!("fault[{i}].scenarios"),
                        "name at least one scenario, or leave the key out",
                    ));
                }
                for s in scenarios.iter_mut() {
                    *s = base.join(&*s);
                }
            }
        }
        Ok(Self {
            path: path.to_owned(),
            file,
        })
    }
}

/// The parser's message prefixed with the line of the error, when it knows it.
fn located(text: &str, err: &toml::de::Error) -> String {
    match err.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {}", err.message())
        }
        None => err.message().to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Suite, ExperimentError> {
        Suite::parse(Path::new("suites/s.toml"), text)
    }

    #[test]
    fn a_minimal_suite_defaults_to_mrbp_and_anchors_scenarios_at_its_folder() {
        let s = parse("name = \"t\"\nscenarios = [\"a.toml\"]\nseeds = [1]\n").expect("valid");
        assert_eq!(s.file.methods, vec![Method::Mrbp]);
        assert_eq!(s.file.scenarios, vec![PathBuf::from("suites/a.toml")]);
    }

    #[test]
    fn an_unknown_key_is_named_with_its_line() {
        let err = parse("name = \"t\"\nscenarios = [\"a.toml\"]\nseeds = [1]\nseed = 3\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 4") && err.contains("seed"), "{err}");
    }

    #[test]
    fn an_unknown_method_is_rejected() {
        let err = parse("name = \"t\"\nscenarios = [\"a\"]\nseeds = [1]\nmethods = [\"best\"]\n")
            .unwrap_err()
            .to_string();
        assert!(err.contains("line 4"), "{err}");
    }

    #[test]
    fn an_empty_grid_value_list_names_the_key() {
        let text = "name = \"t\"\nscenarios = [\"a\"]\nseeds = [1]\n[[grid]]\nname = \"g\"\nvalues = { \"radio.loss\" = [] }\n";
        let err = parse(text).unwrap_err().to_string();
        assert!(err.contains("grid[0].values.radio.loss"), "{err}");
    }
}
