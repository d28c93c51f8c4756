//! MovingAI benchmark maps (`.map`): a header `type octile`, `height H`, `width W`, `map`, then
//! `H` lines of `W` characters, the first line the top row. `.` and `G` are free; `@`, `O`,
//! `T`, `S`, `W` and anything else are occupied. MovingAI maps have no metric scale: the caller
//! of [`parse_movingai`] gives one; [`load_movingai`] uses 1 m per cell and origin (0, 0).

use std::path::Path;

use crate::format::MapError;
use crate::{GridMap, Point};

/// Loads a MovingAI map at 1 m per cell, origin (0, 0).
pub fn load_movingai(path: &Path) -> Result<GridMap, MapError> {
    let text = std::fs::read_to_string(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        cause: source,
    })?;
    parse_movingai(path, &text, 1.0, Point::default())
}

/// Parses MovingAI map text; `path` only names the source in errors.
pub fn parse_movingai(
    path: &Path,
    text: &str,
    resolution: f64,
    origin: Point,
) -> Result<GridMap, MapError> {
    let err = |line: usize, message: String| MapError::Line {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim_end()));
    let mut header = |key: &str| -> Result<(usize, String), MapError> {
        let (n, l) = lines
            .next()
            .ok_or_else(|| err(0, format!("file ends before the `{key}` line")))?;
        let mut parts = l.split_whitespace();
        if parts.next() != Some(key) {
            return Err(err(n, format!("expected `{key} ...`, got `{l}`")));
        }
        Ok((n, parts.collect::<Vec<_>>().join(" ")))
    };
    let (n, kind) = header("type")?;
    if kind != "octile" {
        return Err(err(n, format!("type must be octile, got `{kind}`")));
    }
    let number = |(n, v): (usize, String), what: &str| -> Result<usize, MapError> {
        v.parse::<usize>()
            .ok()
            .filter(|&x| x > 0)
            .ok_or_else(|| err(n, format!("{what} must be a positive integer, got `{v}`")))
    };
    let height = number(header("height")?, "height")?;
    let width = number(header("width")?, "width")?;
    header("map")?;
    let mut rows: Vec<Vec<bool>> = Vec::new();
    let mut last = 4;
    for (n, l) in lines.by_ref().take(height) {
        last = n;
        if l.chars().count() != width {
            return Err(err(
                n,
                format!(
                    "row has {} cells, the header says {width}",
                    l.chars().count()
                ),
            ));
        }
        rows.push(l.chars().map(|c| !matches!(c, '.' | 'G')).collect());
    }
    if rows.len() != height {
        return Err(err(
            last,
            format!(
                "file ends after {} rows, the header says {height}",
                rows.len()
            ),
        ));
    }
    let cells: Vec<bool> = rows.into_iter().rev().flatten().collect();
    GridMap::new(width, height, resolution, origin, cells).map_err(|source| MapError::Grid {
        path: path.to_path_buf(),
        cause: source,
    })
}
