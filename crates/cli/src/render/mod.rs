//! Pictures of the chain-of-sight task: PNG figures and the animated GIF of a run.
//!
//! A `Canvas` (canvas.rs) is a plain RGB raster painted with anti-aliased shapes and a built-in 5 x 7
//! font; a `MapView` (view.rs) places a `GridMap` on it (metres to pixels, y flipped). The figures the
//! subcommands write are built by [`render_plan`], [`render_beliefs`] and [`render_run`]
//! from plain data, and [`GifRecorder`] animates a run frame by frame.

mod beliefs;
mod canvas;
mod color;
mod figure;
mod font;
mod gif;
mod gif_palette;
mod heatmap;
mod legend;
mod markers;
mod plan_picture;
mod run;
mod shapes;
mod style;
mod view;

#[cfg(test)]
pub use beliefs::panel_views;
pub use beliefs::render_beliefs;
pub use color::{robot_color, Rgb};
pub use gif::GifRecorder;
pub use plan_picture::render_plan;
pub use run::{render_run, RunPicture};
