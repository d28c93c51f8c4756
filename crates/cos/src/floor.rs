//! The building floor the project ships (`maps/floor.yaml`): 40 x 20 m at 0.05 m per cell.
//!
//! Like the paper's Fig. 1: a corridor along the middle (y 8.2 to 11.8 m, x 0 to 30 m) with
//! five offices below and four above it, each entered by one 1.2 m door at a different place,
//! and a hall of 10 x 20 m on the right with three pillars, entered from the corridor's end
//! through a 2 m opening. The lower middle office is split by a partition, so its back half is
//! reached around a corner. Walls are 0.2 m thick. Doors and corners keep sight lines short,
//! so chains of two to five robots are needed depending on the goal.

use crate::painter::Painter;
use crate::GridMap;

/// Columns of the floor.
pub const FLOOR_WIDTH: usize = 800;
/// Rows of the floor.
pub const FLOOR_HEIGHT: usize = 400;
/// Metres per cell.
pub const FLOOR_RESOLUTION: f64 = 0.05;

/// The shipped floor, generated (deterministic: the same cells every call).
pub fn floor() -> GridMap {
    let mut f = Painter::new(FLOOR_WIDTH, FLOOR_HEIGHT, FLOOR_RESOLUTION, false);
    // Outer walls.
    f.wall(0.0, 0.0, 40.0, 0.2);
    f.wall(0.0, 19.8, 40.0, 20.0);
    f.wall(0.0, 0.0, 0.2, 20.0);
    f.wall(39.8, 0.0, 40.0, 20.0);
    // Corridor walls, the hall's wall with its opening.
    f.wall(0.0, 8.0, 30.0, 8.2);
    f.wall(0.0, 11.8, 30.0, 12.0);
    f.wall(30.0, 0.0, 30.2, 8.9);
    f.wall(30.0, 11.1, 30.2, 20.0);
    // Lower offices, 6 m wide, and their doors into the corridor.
    for x in [6.0, 12.0, 18.0, 24.0] {
        f.wall(x, 0.0, x + 0.2, 8.2);
    }
    for x in [4.2, 7.0, 15.4, 19.0, 27.6] {
        f.clear(x, 8.0, x + 1.2, 8.2);
    }
    // The middle lower office's partition: its back half is around a corner.
    f.wall(12.0, 4.0, 16.6, 4.2);
    // Upper offices, 7.5 m wide, and their doors.
    for x in [7.5, 15.0, 22.5] {
        f.wall(x, 11.8, x + 0.2, 20.0);
    }
    for x in [1.0, 12.6, 16.0, 28.2] {
        f.clear(x, 11.8, x + 1.2, 12.0);
    }
    // Pillars in the hall.
    f.wall(33.7, 4.7, 34.3, 5.3);
    f.wall(33.7, 14.7, 34.3, 15.3);
    f.wall(36.7, 9.7, 37.3, 10.3);
    f.into_map()
}
