//! Experiments: a suite of trials over scenarios, seeds, methods, parameter grids and faults,
//! and what is measured of them.
//!
//! A [`Suite`] (TOML) is expanded into [`TrialSpec`]s with stable ids; each spec makes its
//! scenario from the loaded base scenario ([`TrialSpec::resolve`]); a finished trial becomes
//! a [`ResultRow`], a line of `results.csv` ([`csv`]); the rows give the [`Summary`]. Running
//! the trials (threads, clocks, terminals) is the binary's job.
//!
//! ```
//! use std::path::Path;
//! use mrbp_sim::experiment::{expand, Suite};
//!
//! let suite = Suite::parse(
//!     Path::new("suite.toml"),
//!     "name = \"t\"\nscenarios = [\"paper-1.toml\"]\nseeds = [0, 1]\nmethods = [\"mrbp\", \"optimal\"]\n",
//! )?;
//! let ids: Vec<String> = expand(&suite).into_iter().map(|s| s.id).collect();
//! assert_eq!(ids, ["paper-1-mrbp-s0", "paper-1-mrbp-s1", "paper-1-optimal-s0", "paper-1-optimal-s1"]);
//! # Ok::<(), mrbp_sim::experiment::ExperimentError>(())
//! ```

pub mod csv;
mod row;
mod shard;
mod spec;
mod suite;
mod summary;

use std::path::PathBuf;

use thiserror::Error;

pub use row::{ResultRow, Status};
pub use shard::{merge_rows, MergeConflict, Shard};
pub use spec::{expand, kill_label, value_label, TrialSpec, UNLIMITED};
pub use suite::{GridFile, Suite, SuiteFault, SuiteFile};
pub use summary::{Figures, GroupFigures, OursFigures, PaperFigures, Stats, Summary, PAPER};

/// A suite, a trial's scenario or a results file is not usable.
///
/// A variant that says its cause in its message holds it as `cause`, not as a `source()`:
/// printed with its chain of sources, the cause would be said twice.
#[derive(Debug, Error)]
pub enum ExperimentError {
    /// A file could not be read.
    #[error("{file}: {cause}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why it could not be read.
        cause: std::io::Error,
    },
    /// The suite is not valid TOML or has keys a suite does not have.
    #[error("{file}: {message}")]
    Syntax {
        /// The suite file.
        file: PathBuf,
        /// The parser's message, with the line.
        message: String,
    },
    /// A field of the suite has a value that cannot work.
    #[error("{file}: field `{field}`: {reason}")]
    Field {
        /// The suite file.
        file: PathBuf,
        /// The key, e.g. `grid[1].values.radio.loss`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
    /// One trial's scenario does not resolve (an override the scenario rejects).
    #[error("trial {id}: {reason}")]
    Trial {
        /// The trial's id.
        id: String,
        /// Why.
        reason: String,
    },
    /// A line of a results file is malformed.
    #[error("{file}: line {line}: {reason}")]
    Csv {
        /// The results file.
        file: String,
        /// The line, from 1 (the header).
        line: usize,
        /// What is wrong with it.
        reason: String,
    },
}
