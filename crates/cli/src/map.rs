//! `mrbp map generate`: a realistic floor from a seed, written as ROS map_server YAML + PGM.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context as _;
use mrbp_cos::{generate_floor, save_ros_as, FloorKind, FloorSpec, RosImage};

/// Arguments of `mrbp map`.
#[derive(Debug, clap::Args)]
pub struct MapArgs {
    #[command(subcommand)]
    command: MapCommand,
}

#[derive(Debug, clap::Subcommand)]
enum MapCommand {
    /// A floor generated from a seed: offices along corridors or an open hall, with
    /// furniture, narrow and partly blocked doors, speckle, scan rays and sealed rooms.
    Generate(GenerateArgs),
}

#[derive(Debug, clap::Args)]
struct GenerateArgs {
    /// `office` or `hall`.
    #[arg(long, default_value = "office")]
    kind: FloorKind,
    /// The building's width, metres.
    #[arg(long, default_value_t = 36.0)]
    width: f64,
    /// The building's height, metres.
    #[arg(long, default_value_t = 22.0)]
    height: f64,
    /// Metres per cell.
    #[arg(long, default_value_t = 0.05)]
    resolution: f64,
    /// Clean walls and doors only: no furniture, speckle, scan rays or sealed rooms.
    #[arg(long)]
    clean: bool,
    /// The seed of every random choice.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Write the image as PGM (what map_saver writes) instead of PNG.
    #[arg(long)]
    pgm: bool,
    /// The YAML file to write; the image goes beside it with the same stem.
    #[arg(long)]
    out: PathBuf,
}

/// Runs `mrbp map`.
pub fn run(args: MapArgs) -> anyhow::Result<ExitCode> {
    let MapCommand::Generate(g) = args.command;
    let spec = FloorSpec {
        kind: g.kind,
        width_m: g.width,
        height_m: g.height,
        resolution: g.resolution,
        clutter: !g.clean,
        seed: g.seed,
    };
    let map = generate_floor(&spec).context("cannot generate the floor")?;
    if let Some(dir) = g.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let image = if g.pgm { RosImage::Pgm } else { RosImage::Png };
    save_ros_as(&map, &g.out, image)?;
    println!(
        "wrote {} ({} x {} cells at {} m)",
        g.out.display(),
        map.width(),
        map.height(),
        map.resolution()
    );
    Ok(ExitCode::SUCCESS)
}
