//! Pictures of the chain-of-sight task: PNG figures and the animated GIF of a run.
//!
//! A [`Canvas`] is a plain RGB raster painted with anti-aliased shapes and a built-in 5 x 7
//! font; a [`MapView`] places a `GridMap` on it (metres to pixels, y flipped). The figures the
//! subcommands write are built by [`render_plan`], [`render_beliefs`] and [`render_run`]
//! from plain data, and [`GifRecorder`] animates a run frame by frame.

mod canvas;
mod color;
mod font;
mod heatmap;
mod shapes;
mod view;

pub use canvas::Canvas;
pub use color::{robot_color, Rgb};
pub use heatmap::draw_heat_map;
pub use view::MapView;
