//! Writing a map as ROS map_server YAML + binary PGM (P5), as map_saver does: free cells 254,
//! occupied 0, thresholds 0.65 and 0.196, trinary.

use std::path::Path;

use crate::format::MapError;
use crate::GridMap;

/// Writes `yaml_path` and a PGM beside it with the same stem; the YAML names the PGM by its
/// file name, so the pair can be moved together.
pub fn save_ros(map: &GridMap, yaml_path: &Path) -> Result<(), MapError> {
    let pgm_path = yaml_path.with_extension("pgm");
    let pgm_name = pgm_path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| MapError::Field {
            path: yaml_path.to_path_buf(),
            field: "image",
            message: "the file name is not valid UTF-8".into(),
        })?
        .to_string();
    let (w, h) = (map.width(), map.height());
    let mut pgm = format!("P5\n{w} {h}\n255\n").into_bytes();
    for y in (0..h).rev() {
        for x in 0..w {
            pgm.push(if map.cells()[y * w + x] { 0 } else { 254 });
        }
    }
    let o = map.origin();
    let yaml = format!(
        "image: {pgm_name}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        map.resolution(),
        fmt(o.x),
        fmt(o.y)
    );
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| MapError::Io { path, source }
    };
    std::fs::write(&pgm_path, pgm).map_err(io(&pgm_path))?;
    std::fs::write(yaml_path, yaml).map_err(io(yaml_path))
}

/// A float as YAML reads it back exactly (always with a decimal point).
fn fmt(v: f64) -> String {
    let s = format!("{v:?}");
    if s.contains('.') || s.contains('e') {
        s
    } else {
        format!("{s}.0")
    }
}
