//! Plain bitmaps with a given resolution, as Stage worlds use them: dark pixels (below half
//! intensity) and transparent ones are occupied. Image row 0 is the top row of the map.

use std::path::Path;

use crate::format::ros::{classify, open_image};
use crate::format::MapError;
use crate::{GridMap, Point};

/// Loads a PNG or PGM bitmap as a map of `resolution` metres per pixel with its lower-left
/// corner at `origin`.
pub fn load_bitmap(path: &Path, resolution: f64, origin: Point) -> Result<GridMap, MapError> {
    let img = open_image(path)?;
    let occupied = classify(&img, |v, alpha| alpha == 0 || v < 127.5);
    GridMap::new(
        img.width() as usize,
        img.height() as usize,
        resolution,
        origin,
        occupied,
    )
    .map_err(|source| MapError::Grid {
        path: path.to_path_buf(),
        cause: source,
    })
}
