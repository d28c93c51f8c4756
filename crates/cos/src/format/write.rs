//! Writing a map as ROS map_server YAML + binary PGM (P5), as map_saver does, or + an 8-bit
//! grey PNG (map_server reads both; PNG is a hundred times smaller for generated floors): free
//! cells 254, occupied 0, thresholds 0.65 and 0.196, trinary.

use std::path::Path;

use image::ImageEncoder as _;

use crate::format::MapError;
use crate::GridMap;

/// The image a ROS map YAML names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RosImage {
    /// Binary PGM (P5), what map_saver writes.
    Pgm,
    /// 8-bit grey PNG.
    Png,
}

/// Writes `yaml_path` and a PGM beside it with the same stem; the YAML names the PGM by its
/// file name, so the pair can be moved together.
pub fn save_ros(map: &GridMap, yaml_path: &Path) -> Result<(), MapError> {
    save_ros_as(map, yaml_path, RosImage::Pgm)
}

/// [`save_ros`] with the image in the format `image`.
pub fn save_ros_as(map: &GridMap, yaml_path: &Path, image: RosImage) -> Result<(), MapError> {
    let extension = match image {
        RosImage::Pgm => "pgm",
        RosImage::Png => "png",
    };
    let pgm_path = yaml_path.with_extension(extension);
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
    let mut grey = Vec::with_capacity(w * h);
    for y in (0..h).rev() {
        for x in 0..w {
            grey.push(if map.cells()[y * w + x] { 0 } else { 254 });
        }
    }
    let pgm = match image {
        RosImage::Pgm => {
            let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
            bytes.extend_from_slice(&grey);
            bytes
        }
        RosImage::Png => {
            let mut bytes = Vec::new();
            image::codecs::png::PngEncoder::new(&mut bytes)
                .write_image(&grey, w as u32, h as u32, image::ExtendedColorType::L8)
                .map_err(|e| MapError::Field {
                    path: pgm_path.clone(),
                    field: "image",
                    message: format!("cannot encode the PNG: {e}"),
                })?;
            bytes
        }
    };
    let o = map.origin();
    let yaml = format!(
        "image: {pgm_name}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
        map.resolution(),
        fmt(o.x),
        fmt(o.y)
    );
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| MapError::Io {
            path,
            cause: source,
        }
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
