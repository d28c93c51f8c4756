//! `mrbp infer`: loopy BP on a UAI model file.

use std::process::ExitCode;

/// Arguments of `mrbp infer`.
#[derive(Debug, clap::Args)]
pub struct InferArgs {
    /// The model, a UAI MARKOV file.
    pub model: std::path::PathBuf,
}

/// Runs `mrbp infer`.
pub fn run(_args: InferArgs) -> anyhow::Result<ExitCode> {
    anyhow::bail!("mrbp infer is being built")
}
