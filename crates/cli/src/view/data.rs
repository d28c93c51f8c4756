//! The one JSON document the page draws from (`/data`): the [`Scene`] (map, start, goals or
//! task sites, ranges, lattice, colours) and the run's frames, events and belief samples. A replay reads them
//! from a run folder; a live view sends the scene first and the rest in chunks of the same
//! shape as they happen.

use std::path::Path;

use anyhow::{bail, Context};
use mrbp_cos::Point;
use mrbp_sim::trial::Frame;
use mrbp_sim::Scenario;
use serde::Serialize;
use serde_json::{json, Value};

use crate::base64::base64;
use crate::render::robot_color;

/// What the page draws that does not change with time.
#[derive(Debug, Serialize)]
pub struct Scene {
    title: String,
    live: bool,
    map: MapLayer,
    start: [f64; 2],
    goals: Vec<[f64; 2]>,
    /// The task sites of a scenario that has them (then `goals` is empty and the frames'
    /// `chain` lists the robots staffing them).
    sites: Vec<SiteMark>,
    sight_range_m: f64,
    radio_range_m: Option<f64>,
    duration_s: f64,
    robots: usize,
    /// Each robot's colour, as in the pictures.
    colors: Vec<String>,
    /// The lattice, in the order of the belief samples' bytes.
    locations: Vec<[f64; 2]>,
}

/// A task site: where it is and how many robots it needs.
#[derive(Debug, Serialize)]
struct SiteMark {
    at: [f64; 2],
    robots: u32,
}

/// The occupancy grid: `occupied` is base64 of one byte a cell (1 occupied), rows from the
/// bottom.
#[derive(Debug, Serialize)]
struct MapLayer {
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 2],
    occupied: String,
}

/// The whole document: the scene and what happened, in time order.
#[derive(Debug, Serialize)]
pub struct Document {
    #[serde(flatten)]
    scene: Scene,
    frames: Vec<Value>,
    events: Vec<Value>,
    beliefs: Vec<Value>,
}

impl Scene {
    /// The scene of `scenario` on `locations`, titled.
    pub fn new(scenario: &Scenario, title: &str, locations: &[Point], live: bool) -> Self {
        let map = &scenario.map;
        let cells: Vec<u8> = map.cells().iter().map(|&o| u8::from(o)).collect();
        let o = map.origin();
        Self {
            title: title.to_owned(),
            live,
            map: MapLayer {
                width: map.width(),
                height: map.height(),
                resolution: map.resolution(),
                origin: [o.x, o.y],
                occupied: base64(&cells),
            },
            start: [scenario.start.x, scenario.start.y],
            goals: scenario.goals.iter().map(|g| [g.x, g.y]).collect(),
            sites: (scenario.sites.iter())
                .map(|s| SiteMark {
                    at: s.at,
                    robots: s.robots,
                })
                .collect(),
            sight_range_m: scenario.mrbp.sight_range,
            radio_range_m: scenario.radio.range_m,
            duration_s: scenario.duration_s,
            robots: scenario.poses.len(),
            colors: (0..scenario.poses.len())
                .map(|i| {
                    let [r, g, b] = robot_color(i).0;
                    format!("#{r:02x}{g:02x}{b:02x}")
                })
                .collect(),
            locations: locations.iter().map(|p| [round(p.x), round(p.y)]).collect(),
        }
    }

    /// The document of a run that has not begun: a live view's first answer.
    pub fn into_document(self) -> Document {
        Document {
            scene: self,
            frames: Vec::new(),
            events: Vec::new(),
            beliefs: Vec::new(),
        }
    }
}

/// One frame: `t`, every robot's `[x, y, theta]`, which are `alive`, and the `chain` of the
/// positions (robot ids, start to goal) or null.
pub fn frame(t: f64, poses: &[[f64; 3]], alive: &[bool], chain: Option<&[usize]>) -> Value {
    let poses: Vec<[f64; 3]> = poses
        .iter()
        .map(|p| [round(p[0]), round(p[1]), round(p[2])])
        .collect();
    json!({ "t": round(t), "poses": poses, "alive": alive, "chain": chain })
}

/// A simulator's animation frame as [`frame`].
pub fn sim_frame(f: &Frame) -> Value {
    let poses: Vec<[f64; 3]> = f.poses.iter().map(|(p, th)| [p.x, p.y, *th]).collect();
    frame(f.t, &poses, &f.alive, f.chain.as_deref())
}

/// To the precision of `poses.csv`: a tenth of a millimetre is finer than any sensor here,
/// and the document stays small.
fn round(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// The whole document of a finished run folder: its `scenario.toml` (whose map must still
/// be where it was), `poses.csv`, `events.jsonl`, and when present `chain.csv`,
/// `locations.csv` and `beliefs.jsonl`.
pub fn replay(dir: &Path) -> anyhow::Result<Document> {
    let scenario_path = dir.join("scenario.toml");
    if !scenario_path.exists() {
        bail!(
            "{} is not a run folder: it has no scenario.toml",
            dir.display()
        );
    }
    let scenario = Scenario::load(&scenario_path, None)
        .with_context(|| format!("cannot read the run's scenario {}", scenario_path.display()))?;
    let title = title_of(dir, &scenario);
    let locations = match read_optional(&dir.join("locations.csv"))? {
        Some(text) => parse_locations(&text, &dir.join("locations.csv"))?,
        None => Vec::new(),
    };
    let mut scene = Scene::new(&scenario, &title, &locations, false);
    let events = read_json_lines(&dir.join("events.jsonl"), true)?;
    let chains = match read_optional(&dir.join("chain.csv"))? {
        Some(text) => parse_chains(&text, &dir.join("chain.csv"))?,
        None => Vec::new(),
    };
    let poses_path = dir.join("poses.csv");
    let poses = std::fs::read_to_string(&poses_path)
        .with_context(|| format!("cannot read {}", poses_path.display()))?;
    let frames = parse_frames(&poses, &poses_path, scenario.poses.len(), &events, &chains)?;
    // The run may have been cut short of the scenario's duration.
    if let Some(last) = frames.last().and_then(|f| f["t"].as_f64()) {
        scene.duration_s = last;
    }
    Ok(Document {
        scene,
        frames,
        events,
        beliefs: read_json_lines(&dir.join("beliefs.jsonl"), false)?,
    })
}

/// "paper-3.toml, seed 0: success" from run.json, or the folder's name.
fn title_of(dir: &Path, scenario: &Scenario) -> String {
    let run: Option<Value> = std::fs::read_to_string(dir.join("run.json"))
        .ok()
        .and_then(|text| serde_json::from_str(&text).ok());
    match run {
        Some(run) => format!(
            "{}, seed {}, {}: {}",
            run["scenario"].as_str().unwrap_or("run"),
            scenario.seed,
            run["method"].as_str().unwrap_or("mrbp"),
            if run["success"] == true {
                "success"
            } else {
                "failure"
            }
        ),
        None => dir.display().to_string(),
    }
}

fn read_optional(path: &Path) -> anyhow::Result<Option<String>> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(Some(text)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(e).with_context(|| format!("cannot read {}", path.display())),
    }
}

/// Every line of a JSON-lines file as a value; a missing file is an error only if `required`.
fn read_json_lines(path: &Path, required: bool) -> anyhow::Result<Vec<Value>> {
    let text = match read_optional(path)? {
        Some(text) => text,
        None if required => bail!("the run folder has no {}", path.display()),
        None => return Ok(Vec::new()),
    };
    text.lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(i, line)| {
            serde_json::from_str(line)
                .with_context(|| format!("{}, line {}: not JSON", path.display(), i + 1))
        })
        .collect()
}

/// The CSV rows after the header, split by commas, each with its line number.
fn rows<'a>(
    text: &'a str,
    path: &'a Path,
    header: &'a str,
) -> anyhow::Result<impl Iterator<Item = (usize, Vec<&'a str>)> + 'a> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, first)) if first.trim() == header => {}
        _ => bail!("{}, line 1: the header is not `{header}`", path.display()),
    }
    Ok(lines
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(i, line)| (i + 1, line.split(',').collect())))
}

fn number(field: &str, path: &Path, line: usize, what: &str) -> anyhow::Result<f64> {
    field
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .with_context(|| {
            format!(
                "{}, line {line}: {what} `{field}` is not a number",
                path.display()
            )
        })
}

fn parse_locations(text: &str, path: &Path) -> anyhow::Result<Vec<Point>> {
    rows(text, path, "index,x,y")?
        .map(|(line, f)| {
            if f.len() != 3 {
                bail!("{}, line {line}: expected index,x,y", path.display());
            }
            Ok(Point::new(
                number(f[1], path, line, "x")?,
                number(f[2], path, line, "y")?,
            ))
        })
        .collect()
}

/// `(t, chain)` rows of chain.csv.
fn parse_chains(text: &str, path: &Path) -> anyhow::Result<Vec<(f64, Option<Vec<usize>>)>> {
    rows(text, path, "t,robots")?
        .map(|(line, f)| {
            if f.len() != 2 {
                bail!("{}, line {line}: expected t,robots", path.display());
            }
            let t = number(f[0], path, line, "t")?;
            let robots: Result<Vec<usize>, _> = f[1].split_whitespace().map(str::parse).collect();
            let robots = robots.with_context(|| {
                format!(
                    "{}, line {line}: robots `{}` are not ids",
                    path.display(),
                    f[1]
                )
            })?;
            Ok((t, (!robots.is_empty()).then_some(robots)))
        })
        .collect()
}

/// poses.csv's rows grouped by time into frames, each robot alive until its `killed` event,
/// the chain the last change of chain.csv at or before the frame.
fn parse_frames(
    text: &str,
    path: &Path,
    robots: usize,
    events: &[Value],
    chains: &[(f64, Option<Vec<usize>>)],
) -> anyhow::Result<Vec<Value>> {
    let killed_at: Vec<f64> = (0..robots)
        .map(|i| {
            events
                .iter()
                .filter(|e| e["event"] == "killed" && e["robot"] == i)
                .filter_map(|e| e["t"].as_f64())
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    let mut frames = Vec::new();
    let mut poses = vec![[f64::NAN; 3]; robots];
    let mut current: Option<f64> = None;
    let mut next_chain = 0;
    let mut chain: Option<&[usize]> = None;
    let mut flush = |t: f64, poses: &[[f64; 3]], frames: &mut Vec<Value>| {
        while next_chain < chains.len() && chains[next_chain].0 <= t + 1e-9 {
            chain = chains[next_chain].1.as_deref();
            next_chain += 1;
        }
        let alive: Vec<bool> = killed_at.iter().map(|&k| t < k).collect();
        frames.push(frame(t, poses, &alive, chain));
    };
    for (line, f) in rows(text, path, "t,robot,x,y,theta")? {
        if f.len() != 5 {
            bail!(
                "{}, line {line}: expected t,robot,x,y,theta",
                path.display()
            );
        }
        let t = number(f[0], path, line, "t")?;
        let robot: usize = f[1]
            .trim()
            .parse()
            .ok()
            .filter(|&r| r < robots)
            .with_context(|| {
                format!(
                    "{}, line {line}: robot `{}` is not one of the scenario's {robots}",
                    path.display(),
                    f[1]
                )
            })?;
        if let Some(previous) = current.filter(|&c| c != t) {
            flush(previous, &poses, &mut frames);
        }
        current = Some(t);
        poses[robot] = [
            number(f[2], path, line, "x")?,
            number(f[3], path, line, "y")?,
            number(f[4], path, line, "theta")?,
        ];
    }
    if let Some(t) = current {
        flush(t, &poses, &mut frames);
    }
    Ok(frames)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scene_carries_the_task_sites_of_a_scenario_that_has_them() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let sites = Scenario::load(&root.join("scenarios/sites/four-sites.toml"), None).unwrap();
        let scene = serde_json::to_value(Scene::new(&sites, "sites", &[], false)).unwrap();
        let expected: Vec<Value> = (sites.sites.iter())
            .map(|s| json!({ "at": s.at, "robots": s.robots }))
            .collect();
        assert_eq!(expected.len(), 4);
        assert_eq!(scene["sites"], Value::Array(expected));
        assert_eq!(scene["goals"], json!([]));
        let chain = Scenario::load(&root.join("scenarios/paper-1.toml"), None).unwrap();
        let scene = serde_json::to_value(Scene::new(&chain, "chain", &[], false)).unwrap();
        assert_eq!(scene["sites"], json!([]));
        assert_eq!(scene["goals"].as_array().map(Vec::len), Some(1));
    }

    #[test]
    fn poses_become_frames_with_the_chain_and_deaths_of_their_time() {
        let poses = "t,robot,x,y,theta\n0.10,0,1,2,0\n0.10,1,3,4,0\n0.20,0,1.5,2,0\n0.20,1,3,4,0\n";
        let events = vec![json!({ "t": 0.15, "robot": 1, "event": "killed" })];
        let chains = vec![(0.2, Some(vec![0]))];
        let frames = parse_frames(poses, Path::new("poses.csv"), 2, &events, &chains).unwrap();
        assert_eq!(frames.len(), 2);
        assert_eq!(frames[0]["poses"][1], json!([3.0, 4.0, 0.0]));
        assert_eq!(frames[0]["alive"], json!([true, true]));
        assert_eq!(frames[0]["chain"], Value::Null);
        assert_eq!(frames[1]["poses"][0][0], 1.5);
        assert_eq!(frames[1]["alive"], json!([true, false]));
        assert_eq!(frames[1]["chain"], json!([0]));
    }

    #[test]
    fn a_bad_row_is_named_by_file_and_line() {
        let path = Path::new("run/poses.csv");
        let bad_number = "t,robot,x,y,theta\n0.1,0,1,2,0\n0.1,1,x,2,0\n";
        let err = parse_frames(bad_number, path, 2, &[], &[]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "run/poses.csv, line 3: x `x` is not a number"
        );
        let stranger = "t,robot,x,y,theta\n0.1,7,1,2,0\n";
        let err = parse_frames(stranger, path, 2, &[], &[]).unwrap_err();
        assert!(err
            .to_string()
            .contains("line 2: robot `7` is not one of the scenario's 2"));
        let err = parse_frames("time,robot\n", path, 2, &[], &[]).unwrap_err();
        assert!(err.to_string().contains("line 1: the header is not"));
        let err = parse_chains("t,robots\n1.0,0 a\n", Path::new("chain.csv")).unwrap_err();
        assert!(err
            .to_string()
            .contains("chain.csv, line 2: robots `0 a` are not ids"));
    }

    #[test]
    fn a_folder_without_a_scenario_is_not_a_run() {
        let dir = tempfile::tempdir().unwrap();
        let err = replay(dir.path()).unwrap_err();
        assert!(err
            .to_string()
            .contains("is not a run folder: it has no scenario.toml"));
    }
}
