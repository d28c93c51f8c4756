//! The trials of a suite: every scenario x grid point x method x seed, then the fault trials,
//! each with a stable id, and how one trial's scenario is made from the loaded base scenario.

use std::path::{Path, PathBuf};

use super::suite::{Suite, SuiteFault};
use super::ExperimentError;
use crate::trial::Method;
use crate::{FaultFile, MrbpParams, Scenario, ScenarioFile, ScenarioSource};

/// The value that removes a key from a scenario, so that it takes its default.
pub const UNLIMITED: &str = "unlimited";

/// Dotted scenario keys and the values they are set to.
type Overrides = Vec<(String, toml::Value)>;

/// One trial of a suite, before it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSpec {
    /// Unique in the suite and stable across runs: the name of its run folder and the key
    /// by which an interrupted suite resumes.
    pub id: String,
    /// `base`, a grid's name, or `fault`.
    pub group: String,
    /// The scenario file.
    pub scenario: PathBuf,
    /// Who allocates the robots.
    pub method: Method,
    /// The run's seed.
    pub seed: u64,
    /// Dotted scenario keys and their values, in key order.
    pub overrides: Vec<(String, toml::Value)>,
    /// The fault injected, if any.
    pub fault: Option<FaultFile>,
    /// The suite's time limit, if it overrides the scenario's.
    pub duration_s: Option<f64>,
}

impl TrialSpec {
    /// The overrides as `key=value` joined by `;` (empty without any).
    pub fn overrides_label(&self) -> String {
        self.overrides
            .iter()
            .map(|(k, v)| format!("{k}={}", value_label(v)))
            .collect::<Vec<_>>()
            .join(";")
    }

    /// This trial's scenario: `base` (loaded from [`TrialSpec::scenario`]) with the seed,
    /// time limit, overrides and fault applied, re-checked against the map.
    pub fn resolve(&self, base: &ScenarioSource) -> Result<Scenario, ExperimentError> {
        let mut file = base.file.clone();
        file.seed = self.seed;
        if let Some(d) = self.duration_s {
            file.duration_s = d;
        }
        if let Some(f) = &self.fault {
            file.faults.push(f.clone());
        }
        let file = apply_overrides(file, &self.overrides).map_err(|(field, reason)| {
            ExperimentError::Trial {
                id: self.id.clone(),
                reason: format!("field `{field}`: {reason}"),
            }
        })?;
        base.resolve(file).map_err(|e| ExperimentError::Trial {
            id: self.id.clone(),
            reason: e.to_string(),
        })
    }
}

/// Every trial of `suite`, in a fixed order: grid points (or the base), scenarios, methods,
/// seeds; then the fault trials.
pub fn expand(suite: &Suite) -> Vec<TrialSpec> {
    let f = &suite.file;
    let mut specs = Vec::new();
    let mut points: Vec<(String, Vec<Method>, Overrides)> = Vec::new();
    if f.grids.is_empty() {
        points.push(("base".into(), f.methods.clone(), Vec::new()));
    }
    for grid in &f.grids {
        let methods = grid.methods.clone().unwrap_or_else(|| f.methods.clone());
        for combo in combinations(grid.values.iter().collect()) {
            points.push((grid.name.clone(), methods.clone(), combo));
        }
    }
    for (group, methods, overrides) in &points {
        for scenario in &f.scenarios {
            for &method in methods {
                for &seed in &f.seeds {
                    specs.push(spec(
                        group,
                        scenario,
                        method,
                        seed,
                        overrides,
                        None,
                        f.duration_s,
                    ));
                }
            }
        }
    }
    for fault in &f.faults {
        let seeds = fault.seeds.as_ref().unwrap_or(&f.seeds);
        let members: Vec<Option<u32>> = match &fault.members {
            Some(m) => m.iter().copied().map(Some).collect(),
            None => vec![None],
        };
        for overrides in combinations(fault.values.iter().collect()) {
            for scenario in fault.scenarios.as_ref().unwrap_or(&f.scenarios) {
                for &method in &fault.methods {
                    for &seed in seeds {
                        for &member in &members {
                            let fault = Some(fault_file(fault, member));
                            specs.push(spec(
                                "fault",
                                scenario,
                                method,
                                seed,
                                &overrides,
                                fault,
                                f.duration_s,
                            ));
                        }
                    }
                }
            }
        }
    }
    specs
}

fn spec(
    group: &str,
    scenario: &Path,
    method: Method,
    seed: u64,
    overrides: &[(String, toml::Value)],
    fault: Option<FaultFile>,
    duration_s: Option<f64>,
) -> TrialSpec {
    let stem = scenario
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut id = format!("{stem}-{method}-s{seed}");
    for (k, v) in overrides {
        id.push_str(&format!("-{k}={}", value_label(v)));
    }
    if let Some(f) = &fault {
        id.push_str(&format!("-kill-{}", kill_label(f)));
    }
    TrialSpec {
        id,
        group: group.to_owned(),
        scenario: scenario.to_owned(),
        method,
        seed,
        overrides: overrides.to_vec(),
        fault,
        duration_s,
    }
}

fn fault_file(f: &SuiteFault, member: Option<u32>) -> FaultFile {
    FaultFile {
        kill: f.kill,
        at_s: f.at_s,
        after_chain_s: f.after_chain_s,
        member,
    }
}

/// `cut-vertex` or the robot's id.
pub fn kill_label(f: &FaultFile) -> String {
    match f.kill {
        crate::KillTarget::Robot(id) => format!("robot{id}"),
        crate::KillTarget::Named(crate::CutVertex::CutVertex) => "cut-vertex".into(),
        crate::KillTarget::Named(crate::CutVertex::ChainMember) => {
            format!("member{}", f.member.unwrap_or(0))
        }
    }
}

/// Every combination of one value per key, keys in their (sorted) order.
fn combinations(axes: Vec<(&String, &Vec<toml::Value>)>) -> Vec<Overrides> {
    let mut out: Vec<Overrides> = vec![Vec::new()];
    for (key, values) in axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut next = prefix.clone();
                    next.push((key.clone(), v.clone()));
                    next
                })
            })
            .collect();
    }
    out
}

/// A value as it appears in ids and labels: numbers and strings without quotes.
pub fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Sets each dotted key of a scenario file through its TOML form, so that the scenario's own
/// parser checks the key and the value's type. Errors give the key and the reason.
fn apply_overrides(
    file: ScenarioFile,
    overrides: &[(String, toml::Value)],
) -> Result<ScenarioFile, (String, String)> {
    if overrides.is_empty() {
        return Ok(file);
    }
    let mut root = toml::Value::try_from(&file).map_err(|e| (String::new(), e.to_string()))?;
    if overrides.iter().any(|(key, _)| key == "mrbp.variant") {
        forget_variant_defaults(&mut root, &file)?;
    }
    for (key, value) in overrides {
        let parts: Vec<&str> = key.split('.').collect();
        let (last, parents) = parts
            .split_last()
            .ok_or_else(|| (key.clone(), "empty key".to_owned()))?;
        let mut table = root
            .as_table_mut()
            .ok_or_else(|| (key.clone(), "the scenario is not a table".to_owned()))?;
        for p in parents {
            table = table
                .entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(Default::default()))
                .as_table_mut()
                .ok_or_else(|| (key.clone(), format!("`{p}` is not a table")))?;
        }
        if value.as_str() == Some(UNLIMITED) {
            table.remove(*last);
        } else {
            table.insert(last.to_string(), value.clone());
        }
    }
    root.try_into::<ScenarioFile>().map_err(|e| {
        let keys: Vec<&str> = overrides.iter().map(|(k, _)| k.as_str()).collect();
        (keys.join(", "), e.message().to_owned())
    })
}

/// Drops from `root`'s `[mrbp]` table every value that is only the default of the file's
/// variant, so that overriding `mrbp.variant` brings the new variant's defaults, and only
/// the values the scenario set on purpose survive. (The parsed scenario holds every value
/// explicitly, so without this a variant override would change nothing but its name.)
fn forget_variant_defaults(
    root: &mut toml::Value,
    file: &ScenarioFile,
) -> Result<(), (String, String)> {
    let defaults = toml::Value::try_from(MrbpParams::of(file.mrbp.variant))
        .map_err(|e| ("mrbp".to_owned(), e.to_string()))?;
    let (Some(defaults), Some(mrbp)) = (
        defaults.as_table(),
        root.get_mut("mrbp").and_then(|m| m.as_table_mut()),
    ) else {
        return Ok(());
    };
    mrbp.retain(|key, value| defaults.get(key) != Some(value));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn suite(extra: &str) -> Suite {
        let text =
            format!("name = \"t\"\nscenarios = [\"a.toml\", \"b.toml\"]\nseeds = [0, 1]\n{extra}");
        Suite::parse(Path::new("s.toml"), &text).expect("a valid suite")
    }

    /// A scenario file as parsed from `[mrbp]` keys.
    fn file_with(mrbp: &str) -> ScenarioFile {
        toml::from_str(&format!(
            "map = \"m.yaml\"\nstart = [0.0, 0.0]\ngoal = [1.0, 1.0]\n[team]\nrobots = 2\n[mrbp]\n{mrbp}"
        ))
        .unwrap()
    }

    #[test]
    fn a_variant_override_brings_that_variants_defaults_and_keeps_values_set_on_purpose() {
        let file = file_with("sight_range = 6.0");
        let paper = toml::Value::String("paper".into());
        let out = apply_overrides(file, &[("mrbp.variant".into(), paper)]).unwrap();
        assert_eq!(
            out.mrbp,
            MrbpParams {
                sight_range: 6.0,
                ..MrbpParams::paper()
            }
        );
    }

    #[test]
    fn ids_are_unique_across_grids_methods_and_faults() {
        let s = suite(
            "methods = [\"mrbp\", \"greedy\"]\n[[grid]]\nname = \"g\"\nvalues = { \"radio.loss\" = [0.0, 0.5], \"team.robots\" = [3, 5] }\n[[fault]]\nkill = \"cut-vertex\"\nafter_chain_s = 5\nseeds = [0]\n",
        );
        let specs = expand(&s);
        // 4 grid points x 2 scenarios x 2 methods x 2 seeds, then 2 scenarios x 1 seed.
        assert_eq!(specs.len(), 4 * 2 * 2 * 2 + 2);
        let mut ids: Vec<&str> = specs.iter().map(|s| s.id.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), specs.len());
        assert_eq!(specs[0].id, "a-mrbp-s0-radio.loss=0.0-team.robots=3");
        assert_eq!(
            specs.last().map(|s| s.id.as_str()),
            Some("b-mrbp-s0-kill-cut-vertex")
        );
    }

    #[test]
    fn fault_trials_run_at_every_combination_of_their_values() {
        let s = suite(
            "[[fault]]\nkill = \"cut-vertex\"\nafter_chain_s = 5\nseeds = [0]\nvalues = { \"mrbp.inference\" = [\"sum-product\", \"max-product\"] }\n",
        );
        let faults: Vec<TrialSpec> = expand(&s)
            .into_iter()
            .filter(|t| t.fault.is_some())
            .collect();
        assert_eq!(faults.len(), 2 * 2, "2 values x 2 scenarios");
        assert_eq!(
            faults[0].id,
            "a-mrbp-s0-mrbp.inference=sum-product-kill-cut-vertex"
        );
        assert_eq!(
            faults[3].id,
            "b-mrbp-s0-mrbp.inference=max-product-kill-cut-vertex"
        );
        assert_eq!(faults[0].overrides.len(), 1);
    }

    #[test]
    fn overrides_reach_the_scenario_file_and_unlimited_removes_a_key() {
        let file: ScenarioFile = toml::from_str(
            "map = \"m.yaml\"\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\n[team]\nrobots = 5\n[radio]\nrange_m = 20.0\n",
        )
        .expect("a scenario file");
        let set = vec![
            ("team.robots".to_owned(), toml::Value::Integer(10)),
            (
                "radio.range_m".to_owned(),
                toml::Value::String(UNLIMITED.into()),
            ),
            ("mrbp.sight_range".to_owned(), toml::Value::Float(6.0)),
        ];
        let out = apply_overrides(file, &set).expect("valid overrides");
        assert_eq!(out.team.robots, 10);
        assert_eq!(out.radio.range_m, None);
        assert_eq!(out.mrbp.sight_range, 6.0);
    }

    #[test]
    fn an_unknown_override_key_is_named() {
        let file: ScenarioFile = toml::from_str(
            "map = \"m\"\nstart = [1.0, 1.0]\ngoal = [2.0, 2.0]\n[team]\nrobots = 5\n",
        )
        .expect("a scenario file");
        let set = vec![("radio.los".to_owned(), toml::Value::Float(0.1))];
        let (key, reason) = apply_overrides(file, &set).unwrap_err();
        assert_eq!(key, "radio.los");
        assert!(reason.contains("los"), "{reason}");
    }
}
