//! What can go wrong reading or writing a map file; every variant names the file.

use std::io;
use std::path::PathBuf;

use thiserror::Error;

use crate::GridError;

/// A map file could not be read or written.
///
/// A variant that says its cause in its message holds it as `cause`, not as a `source()`:
/// printed with its chain of sources, the cause would be said twice.
#[derive(Debug, Error)]
pub enum MapError {
    /// The file could not be read or written.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What failed.
        cause: io::Error,
    },
    /// The extension names no map format this crate reads.
    #[error("{path}: unknown map format (expected .yaml, .yml or .map)")]
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// A bitmap was given where its resolution is unknown.
    #[error("{path}: a bitmap needs a resolution; load it with load_bitmap")]
    BitmapNeedsResolution {
        /// The file.
        path: PathBuf,
    },
    /// The YAML is not well formed or lacks a required field.
    #[error("{path}: {message}")]
    Yaml {
        /// The file.
        path: PathBuf,
        /// The parser's message (it names the field and line).
        message: String,
    },
    /// A field has a value this crate cannot use.
    #[error("{path}: field `{field}`: {message}")]
    Field {
        /// The file.
        path: PathBuf,
        /// The field.
        field: &'static str,
        /// Why the value is wrong.
        message: String,
    },
    /// The image could not be decoded (missing, truncated, not an image).
    #[error("{path}: cannot read the image: {message}")]
    Image {
        /// The image file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// A line of a text map is wrong.
    #[error("{path}:{line}: {message}")]
    Line {
        /// The file.
        path: PathBuf,
        /// One-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The cells do not form a valid grid.
    #[error("{path}: {cause}")]
    Grid {
        /// The file.
        path: PathBuf,
        /// Why.
        cause: GridError,
    },
}
