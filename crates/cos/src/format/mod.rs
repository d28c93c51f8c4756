//! Map files: ROS map_server YAML + image, plain bitmaps, MovingAI `.map`, and writing a map
//! back as ROS YAML + PGM.

mod bitmap;
mod error;
mod movingai;
mod ros;
mod write;

use std::path::Path;

pub use bitmap::load_bitmap;
pub use error::MapError;
pub use movingai::{load_movingai, parse_movingai};
pub use ros::{load_ros, parse_ros, MAX_IMAGE_SIDE};
pub use write::{save_ros, save_ros_as, RosImage};

use crate::GridMap;

/// Loads a map, choosing the format by extension: `.yaml`/`.yml` (ROS map_server) or `.map`
/// (MovingAI). Bitmaps (`.png`, `.pgm`) carry no resolution: use [`load_bitmap`].
pub fn load_map(path: &Path) -> Result<GridMap, MapError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("yaml") | Some("yml") => load_ros(path),
        Some("map") => load_movingai(path),
        Some("png") | Some("pgm") => Err(MapError::BitmapNeedsResolution {
            path: path.to_path_buf(),
        }),
        _ => Err(MapError::UnknownFormat {
            path: path.to_path_buf(),
        }),
    }
}
