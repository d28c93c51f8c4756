//! The JSON messages of `run.mcap` and the JSON Schemas they are written under.

use mrbp_cos::{GridMap, Lattice};
use mrbp_sim::trial::BeliefFrame;
use serde_json::{json, Value};

use super::RobotPose;
use crate::base64::base64;
use crate::render::robot_color;

/// Each topic's schema: the well-known name and a JSON Schema of the fields written.
pub struct Schemas;

impl Schemas {
    /// In the order of [`super::TOPICS`].
    pub const ALL: [(&'static str, &'static str); 4] = [
        ("foxglove.Grid", GRID),
        ("foxglove.SceneUpdate", SCENE_UPDATE),
        ("foxglove.SceneUpdate", SCENE_UPDATE),
        ("foxglove.Log", LOG),
    ];
}

const GRID: &str = concat!(
    r#"{"title":"foxglove.Grid","type":"object","properties":{"#,
    r#""timestamp":{"type":"object"},"frame_id":{"type":"string"},"pose":{"type":"object"},"#,
    r#""column_count":{"type":"integer"},"cell_size":{"type":"object"},"#,
    r#""row_stride":{"type":"integer"},"cell_stride":{"type":"integer"},"#,
    r#""fields":{"type":"array","items":{"type":"object","properties":{"name":{"type":"string"},"offset":{"type":"integer"},"type":{"type":"integer"}}}},"#,
    r#""data":{"type":"string","contentEncoding":"base64"}}}"#
);

const SCENE_UPDATE: &str = concat!(
    r#"{"title":"foxglove.SceneUpdate","type":"object","properties":{"#,
    r#""deletions":{"type":"array","items":{"type":"object"}},"#,
    r#""entities":{"type":"array","items":{"type":"object","properties":{"#,
    r#""timestamp":{"type":"object"},"frame_id":{"type":"string"},"id":{"type":"string"},"#,
    r#""lifetime":{"type":"object"},"frame_locked":{"type":"boolean"},"#,
    r#""metadata":{"type":"array"},"arrows":{"type":"array"},"cubes":{"type":"array"},"#,
    r#""spheres":{"type":"array"},"cylinders":{"type":"array"},"lines":{"type":"array"},"#,
    r#""triangles":{"type":"array"},"texts":{"type":"array"},"models":{"type":"array"}}}}}}"#
);

const LOG: &str = concat!(
    r#"{"title":"foxglove.Log","type":"object","properties":{"#,
    r#""timestamp":{"type":"object"},"level":{"type":"integer"},"message":{"type":"string"},"#,
    r#""name":{"type":"string"},"file":{"type":"string"},"line":{"type":"integer"}}}"#
);

/// Simulated seconds as a Foxglove time.
fn time(t: f64) -> Value {
    let nanos = (t.max(0.0) * 1e9).round() as u64;
    json!({ "sec": nanos / 1_000_000_000, "nsec": nanos % 1_000_000_000 })
}

fn position(x: f64, y: f64, z: f64) -> Value {
    json!({ "position": { "x": x, "y": y, "z": z }, "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 } })
}

fn color(index: usize, alpha: f64) -> Value {
    let [r, g, b] = robot_color(index).0;
    json!({ "r": f64::from(r) / 255.0, "g": f64::from(g) / 255.0, "b": f64::from(b) / 255.0, "a": alpha })
}

/// An entity with only the primitives given.
fn entity(t: f64, id: String, spheres: Vec<Value>, texts: Vec<Value>) -> Value {
    json!({
        "timestamp": time(t), "frame_id": "map", "id": id,
        "lifetime": { "sec": 0, "nsec": 0 }, "frame_locked": false, "metadata": [],
        "arrows": [], "cubes": [], "spheres": spheres, "cylinders": [], "lines": [],
        "triangles": [], "texts": texts, "models": [],
    })
}

/// The map as a grid of one `uint8` field (1 occupied, 0 free), rows from the bottom.
pub fn grid(map: &GridMap) -> String {
    let bytes: Vec<u8> = map.cells().iter().map(|&o| u8::from(o)).collect();
    let o = map.origin();
    json!({
        "timestamp": time(0.0), "frame_id": "map", "pose": position(o.x, o.y, 0.0),
        "column_count": map.width(),
        "cell_size": { "x": map.resolution(), "y": map.resolution() },
        "row_stride": map.width(), "cell_stride": 1,
        // Foxglove's numeric type 1 is UINT8.
        "fields": [{ "name": "occupied", "offset": 0, "type": 1 }],
        "data": base64(&bytes),
    })
    .to_string()
}

/// One robot's beliefs at one sample as a grid over the lattice's blocks (one cell per
/// location, the blocks off free space zero), one `uint8` field each: `belief`, `evidence`
/// and `advice_from_J` for each neighbour `J` heard, each scaled to its peak.
pub fn belief_grid(lattice: &Lattice, frame: &BeliefFrame) -> String {
    let (columns, rows) = lattice.coarse_size();
    let mut layers: Vec<(String, &[u8])> = vec![
        ("belief".into(), frame.belief.as_bytes()),
        ("evidence".into(), frame.evidence.as_bytes()),
    ];
    for (j, heat) in &frame.advice {
        layers.push((format!("advice_from_{j}"), heat.as_bytes()));
    }
    let stride = layers.len();
    let mut data = vec![0u8; columns * rows * stride];
    for id in lattice.ids() {
        let (i, j) = lattice.coarse_of(id);
        let cell = (j as usize * columns + i as usize) * stride;
        for (k, (_, values)) in layers.iter().enumerate() {
            data[cell + k] = values.get(id.index()).copied().unwrap_or(0);
        }
    }
    // The grid's corner: half a block before the first location's block.
    let spacing = lattice.spacing_m();
    let (x, y) = match lattice.ids().next() {
        Some(first) => {
            let p = lattice.point(first);
            let (i, j) = lattice.coarse_of(first);
            (
                p.x - (i as f64 + 0.5) * spacing,
                p.y - (j as f64 + 0.5) * spacing,
            )
        }
        None => (0.0, 0.0),
    };
    // Foxglove's numeric type 1 is UINT8.
    let fields: Vec<Value> = layers
        .iter()
        .enumerate()
        .map(|(k, (name, _))| json!({ "name": name, "offset": k, "type": 1 }))
        .collect();
    json!({
        "timestamp": time(frame.t), "frame_id": "map", "pose": position(x, y, 0.01),
        "column_count": columns,
        "cell_size": { "x": spacing, "y": spacing },
        "row_stride": columns * stride, "cell_stride": stride,
        "fields": fields,
        "data": base64(&data),
    })
    .to_string()
}

/// Every robot at one sample: a disc of its colour and its number above it.
pub fn robots_update(t: f64, poses: &[RobotPose]) -> String {
    let entities: Vec<Value> = poses
        .iter()
        .map(|&(i, x, y, theta)| {
            let half = theta / 2.0;
            let disc = json!({
                "pose": { "position": { "x": x, "y": y, "z": 0.0 },
                          "orientation": { "x": 0.0, "y": 0.0, "z": half.sin(), "w": half.cos() } },
                "size": { "x": 0.4, "y": 0.4, "z": 0.2 }, "color": color(i, 1.0),
            });
            let label = json!({
                "pose": position(x, y, 0.4), "billboard": true, "font_size": 14.0,
                "scale_invariant": true, "color": { "r": 0.0, "g": 0.0, "b": 0.0, "a": 1.0 },
                "text": i.to_string(),
            });
            entity(t, format!("robot-{i}"), vec![disc], vec![label])
        })
        .collect();
    json!({ "deletions": [], "entities": entities }).to_string()
}

/// Robot `robot`'s allocation moved to `to`: a flat translucent disc there.
pub fn allocation_update(t: f64, robot: usize, to: [f64; 2]) -> String {
    let ring = json!({
        "pose": position(to[0], to[1], 0.0),
        "size": { "x": 0.6, "y": 0.6, "z": 0.02 }, "color": color(robot, 0.4),
    });
    let e = entity(t, format!("allocation-{robot}"), vec![ring], vec![]);
    json!({ "deletions": [], "entities": [e] }).to_string()
}

/// An event as a log line (level 2: info) named after its robot, or "run".
pub fn log(t: f64, robot: Option<u32>, text: &str) -> String {
    let name = robot.map_or("run".to_owned(), |r| format!("robot {r}"));
    json!({ "timestamp": time(t), "level": 2, "message": text, "name": name, "file": "", "line": 0 })
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_schema_is_json_and_names_its_type() {
        for (name, schema) in Schemas::ALL {
            let v: Value = serde_json::from_str(schema).expect(name);
            assert_eq!(v["title"], name);
        }
    }
}
