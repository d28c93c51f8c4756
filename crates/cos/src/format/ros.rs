//! ROS map_server maps: a YAML file naming an image, with Nav2's semantics.
//!
//! `image` is relative to the YAML file; `origin` is `[x, y, yaw]` of the lower-left pixel and
//! a non-zero yaw is refused (the grid is axis-aligned); a pixel's occupancy is
//! `p = (255 - v) / 255` (or `v / 255` with `negate`), averaged over colour channels; in
//! `trinary` and `scale` mode `p > occupied_thresh` is occupied, `p < free_thresh` free, and
//! anything between unknown, which counts as occupied (`scale`'s graded costs too: a robot
//! must not plan through them). A transparent pixel is unknown. In `raw` mode the pixel value
//! is the occupancy in percent (0..=100; above is unknown) and the thresholds apply to it.
//! Image row 0 is the top row of the map.

use std::path::{Path, PathBuf};

use image::DynamicImage;
use serde::Deserialize;

use crate::format::MapError;
use crate::{GridMap, Point};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RosYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default)]
    negate: Negate,
    occupied_thresh: f64,
    free_thresh: f64,
    #[serde(default)]
    mode: Option<String>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(untagged)]
enum Negate {
    #[default]
    No,
    Int(i64),
    Bool(bool),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Trinary,
    Scale,
    Raw,
}

/// Loads a ROS map_server YAML map and its image.
pub fn load_ros(path: &Path) -> Result<GridMap, MapError> {
    let text = std::fs::read_to_string(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        cause: source,
    })?;
    parse_ros(path, &text, |image| {
        std::fs::read(image).map_err(|source| MapError::Io {
            path: image.to_path_buf(),
            cause: source,
        })
    })
}

/// A ROS map from its YAML `text` (read from `path`, which errors name and the image path is
/// relative to) and the image's bytes, which `read_image` gets for the image's path.
pub fn parse_ros(
    path: &Path,
    text: &str,
    read_image: impl FnOnce(&Path) -> Result<Vec<u8>, MapError>,
) -> Result<GridMap, MapError> {
    let yaml: RosYaml = serde_yaml_ng::from_str(text).map_err(|e| MapError::Yaml {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let (negate, mode) = check(&yaml, path)?;
    let image_path = resolve(path, &yaml.image);
    let img = decode_image(&image_path, &read_image(&image_path)?)?;
    let origin = Point::new(yaml.origin[0], yaml.origin[1]);
    let occupied = classify(&img, |v, alpha| {
        if alpha == 0 && mode != Mode::Raw {
            return true;
        }
        let p = match mode {
            Mode::Raw => {
                if v > 100.0 {
                    return true;
                }
                v / 100.0
            }
            _ if negate => v / 255.0,
            _ => (255.0 - v) / 255.0,
        };
        // Free only below free_thresh: above occupied_thresh is occupied, between is unknown,
        // and unknown counts as occupied.
        p >= yaml.free_thresh
    });
    let (w, h) = (img.width() as usize, img.height() as usize);
    GridMap::new(w, h, yaml.resolution, origin, occupied).map_err(|source| MapError::Grid {
        path: image_path,
        cause: source,
    })
}

/// The YAML's fields checked: whether the image is negated, and how its pixels read.
fn check(yaml: &RosYaml, path: &Path) -> Result<(bool, Mode), MapError> {
    let field = |field: &'static str, message: String| MapError::Field {
        path: path.to_path_buf(),
        field,
        message,
    };
    if yaml.origin.len() != 3 {
        return Err(field(
            "origin",
            format!("needs three numbers [x, y, yaw], got {}", yaml.origin.len()),
        ));
    }
    if yaml.origin[2] != 0.0 {
        return Err(field(
            "origin",
            format!("a rotated map (yaw {}) is not supported", yaml.origin[2]),
        ));
    }
    if !(yaml.resolution.is_finite() && yaml.resolution > 0.0) {
        return Err(field(
            "resolution",
            format!("must be positive, got {}", yaml.resolution),
        ));
    }
    for (name, v) in [
        ("occupied_thresh", yaml.occupied_thresh),
        ("free_thresh", yaml.free_thresh),
    ] {
        if !(0.0..=1.0).contains(&v) {
            return Err(field(name, format!("must be within [0, 1], got {v}")));
        }
    }
    if yaml.free_thresh > yaml.occupied_thresh {
        return Err(field(
            "free_thresh",
            format!(
                "{} is above occupied_thresh {}",
                yaml.free_thresh, yaml.occupied_thresh
            ),
        ));
    }
    let negate = match yaml.negate {
        Negate::No | Negate::Int(0) | Negate::Bool(false) => false,
        Negate::Int(1) | Negate::Bool(true) => true,
        Negate::Int(n) => return Err(field("negate", format!("must be 0 or 1, got {n}"))),
    };
    let mode = match yaml.mode.as_deref() {
        None | Some("trinary") => Mode::Trinary,
        Some("scale") => Mode::Scale,
        Some("raw") => Mode::Raw,
        Some(other) => {
            return Err(field(
                "mode",
                format!("must be trinary, scale or raw, got `{other}`"),
            ))
        }
    };
    Ok((negate, mode))
}

/// The image path relative to the YAML file (absolute paths stay as they are).
fn resolve(yaml: &Path, image: &str) -> PathBuf {
    let p = Path::new(image);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        yaml.parent().unwrap_or(Path::new("")).join(p)
    }
}

/// Decodes an image file, naming it in any error.
pub(crate) fn open_image(path: &Path) -> Result<DynamicImage, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        cause: source,
    })?;
    decode_image(path, &bytes)
}

/// The largest map image side, pixels: 16384 x 16384 cells is 820 x 820 m at 5 cm.
pub const MAX_IMAGE_SIDE: u32 = 16_384;

/// Decodes a map image, refusing one larger than [`MAX_IMAGE_SIDE`] on a side before it is
/// allocated (a few bytes of header can claim gigapixels).
pub(crate) fn decode_image(path: &Path, bytes: &[u8]) -> Result<DynamicImage, MapError> {
    let image_error = |message: String| MapError::Image {
        path: path.to_path_buf(),
        message,
    };
    let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| image_error(e.to_string()))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_IMAGE_SIDE);
    limits.max_image_height = Some(MAX_IMAGE_SIDE);
    limits.max_alloc = Some(1 << 30);
    reader.limits(limits);
    reader.decode().map_err(|e| image_error(e.to_string()))
}

/// Occupancy of every cell, row-major from the bottom row (the image's last row), from a
/// predicate on the pixel's mean channel value (0..=255) and its alpha.
pub(crate) fn classify(img: &DynamicImage, occupied: impl Fn(f64, u8) -> bool) -> Vec<bool> {
    let rgba = img.to_rgba8();
    let gray = img.color().channel_count() <= 2;
    let (w, h) = (rgba.width(), rgba.height());
    let mut out = Vec::with_capacity(w as usize * h as usize);
    for y in (0..h).rev() {
        for x in 0..w {
            let px = rgba.get_pixel(x, y).0;
            let v = if gray {
                px[0] as f64
            } else {
                (px[0] as f64 + px[1] as f64 + px[2] as f64) / 3.0
            };
            out.push(occupied(v, px[3]));
        }
    }
    out
}
