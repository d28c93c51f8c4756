//! Realistic floors generated from a seed: offices along corridors and open halls, with what
//! laser-built maps of real buildings have and the shipped floor lacks: furniture, narrow and
//! partly blocked doors, speckle, scan rays leaking through windows, sealed rooms.
//!
//! The same [`FloorSpec`] gives the same cells on every machine: every random choice draws
//! from one `ChaCha8` generator seeded with the spec's seed, in a fixed order.

mod clutter;
mod hall;
mod office;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

use crate::painter::Painter;
use crate::GridMap;

/// Metres of unknown space (occupied cells) around the building, where scan rays leak.
const OUTSIDE_M: f64 = 1.5;
/// Thickness of every wall, metres.
const WALL_M: f64 = 0.15;

/// What kind of building.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FloorKind {
    /// Offices on both sides of a corridor (and of a cross corridor on wide floors), some
    /// split into an outer and an inner room.
    Office,
    /// One open hall with pillars and tables, a row of rooms along one side.
    Hall,
}

impl std::str::FromStr for FloorKind {
    type Err = FloorSpecError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "office" => Ok(FloorKind::Office),
            "hall" => Ok(FloorKind::Hall),
            other => Err(FloorSpecError::UnknownKind(other.to_string())),
        }
    }
}

/// Everything a generated floor depends on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorSpec {
    /// The kind of building.
    pub kind: FloorKind,
    /// The building's width, metres (the map adds unknown space around it).
    pub width_m: f64,
    /// The building's height, metres.
    pub height_m: f64,
    /// Metres per cell.
    pub resolution: f64,
    /// Furniture, narrow and blocked doors, speckle, scan rays and sealed rooms when true;
    /// clean walls and doors only when false.
    pub clutter: bool,
    /// The seed of every random choice.
    pub seed: u64,
}

impl FloorSpec {
    /// An office floor of `width_m` x `height_m` at 0.05 m per cell, cluttered.
    pub fn office(width_m: f64, height_m: f64, seed: u64) -> Self {
        Self {
            kind: FloorKind::Office,
            width_m,
            height_m,
            resolution: 0.05,
            clutter: true,
            seed,
        }
    }
}

/// Why a floor cannot be generated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FloorSpecError {
    /// Not `office` or `hall`.
    #[error("unknown floor kind `{0}` (expected `office` or `hall`)")]
    UnknownKind(String),
    /// Too small to hold a corridor and rooms, or too large to be sensible.
    #[error("a {kind:?} floor must be {min} to {max} m on each side, not {width} x {height} m")]
    Size {
        /// The kind asked for.
        kind: FloorKind,
        /// Width asked for.
        width: f64,
        /// Height asked for.
        height: f64,
        /// Smallest side.
        min: f64,
        /// Largest side.
        max: f64,
    },
    /// The resolution is not between 0.01 and 0.2 m.
    #[error("resolution {0} m is outside 0.01 to 0.2 m")]
    Resolution(f64),
}

/// The building's outline on the canvas: `[x0, x1) x [y0, y1)` metres, inside the outer walls.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl Rect {
    pub(crate) fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    pub(crate) fn height(&self) -> f64 {
        self.y1 - self.y0
    }
}

/// A door: the centre of its opening and whether its wall runs along x (horizontal).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Door {
    pub x: f64,
    pub y: f64,
    pub horizontal_wall: bool,
    pub width: f64,
}

/// What a layout leaves for the clutter pass: the rooms' interiors and the doors.
#[derive(Debug, Default)]
pub(crate) struct Layout {
    /// Room interiors, furnished with desks, shelves, tables and cabinets.
    pub rooms: Vec<Rect>,
    /// Passages: corridors (a cabinet now and then) and halls (tables with chairs).
    pub corridors: Vec<Rect>,
    /// Every door, kept clear of furniture.
    pub doors: Vec<Door>,
}

/// The floor `spec` describes, origin at (0, 0), building inset by 1.5 m of unknown space.
///
/// ```
/// use mrbp_cos::{generate_floor, FloorSpec};
///
/// let map = generate_floor(&FloorSpec::office(30.0, 20.0, 7))?;
/// assert_eq!((map.width(), map.height()), (660, 460));
/// assert_eq!(map, generate_floor(&FloorSpec::office(30.0, 20.0, 7))?);
/// # Ok::<(), mrbp_cos::FloorSpecError>(())
/// ```
pub fn generate_floor(spec: &FloorSpec) -> Result<GridMap, FloorSpecError> {
    let (min, max) = match spec.kind {
        FloorKind::Office => (14.0, 200.0),
        FloorKind::Hall => (16.0, 200.0),
    };
    let ok = |v: f64| v.is_finite() && (min..=max).contains(&v);
    if !ok(spec.width_m) || !ok(spec.height_m) {
        return Err(FloorSpecError::Size {
            kind: spec.kind,
            width: spec.width_m,
            height: spec.height_m,
            min,
            max,
        });
    }
    if !(spec.resolution.is_finite() && (0.01..=0.2).contains(&spec.resolution)) {
        return Err(FloorSpecError::Resolution(spec.resolution));
    }
    let cells = |m: f64| ((m + 2.0 * OUTSIDE_M) / spec.resolution).round() as usize;
    let mut p = Painter::new(
        cells(spec.width_m),
        cells(spec.height_m),
        spec.resolution,
        true,
    );
    let inside = Rect {
        x0: OUTSIDE_M + WALL_M,
        y0: OUTSIDE_M + WALL_M,
        x1: OUTSIDE_M + spec.width_m - WALL_M,
        y1: OUTSIDE_M + spec.height_m - WALL_M,
    };
    p.clear(inside.x0, inside.y0, inside.x1, inside.y1);
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let layout = match spec.kind {
        FloorKind::Office => office::lay_out(&mut p, inside, spec.clutter, &mut rng),
        FloorKind::Hall => hall::lay_out(&mut p, inside, spec.clutter, &mut rng),
    };
    if spec.clutter {
        clutter::furnish(&mut p, &layout, &mut rng);
        clutter::scan_rays(&mut p, inside, &mut rng);
        clutter::speckle(&mut p, inside, &mut rng);
    }
    Ok(p.into_map())
}
