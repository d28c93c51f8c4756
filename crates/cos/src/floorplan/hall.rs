//! An open hall: pillars on a grid, a row of rooms along its upper side, each with a door
//! into the hall.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Door, Layout, Rect, WALL_M};
use crate::painter::Painter;

/// Pillars stand on a grid of this pitch, metres.
const PILLAR_PITCH_M: std::ops::Range<f64> = 5.0..8.0;
/// No pillar nearer a wall than this, metres.
const PILLAR_FROM_WALL_M: f64 = 2.0;

pub(super) fn lay_out(
    p: &mut Painter,
    inside: Rect,
    clutter: bool,
    rng: &mut ChaCha8Rng,
) -> Layout {
    let mut layout = Layout::default();
    let depth = rng.random_range(4.0..6.0);
    let row_y0 = inside.y1 - depth;
    p.wall(inside.x0, row_y0 - WALL_M, inside.x1, row_y0);
    let hall = Rect {
        y1: row_y0 - WALL_M,
        ..inside
    };
    let mut x = inside.x0;
    while inside.x1 - x > 0.0 {
        let w = rng.random_range(4.0..8.0);
        let end = if inside.x1 - (x + w + WALL_M) < 3.0 {
            inside.x1
        } else {
            x + w
        };
        if end < inside.x1 {
            p.wall(end, row_y0, end + WALL_M, inside.y1);
        }
        let width = if clutter {
            rng.random_range(0.8..1.2)
        } else {
            1.2
        };
        let door_x = rng.random_range(x + 0.3 + width / 2.0..end - 0.3 - width / 2.0);
        p.clear(
            door_x - width / 2.0,
            row_y0 - WALL_M,
            door_x + width / 2.0,
            row_y0,
        );
        layout.doors.push(Door {
            x: door_x,
            y: row_y0 - WALL_M / 2.0,
            horizontal_wall: true,
            width,
        });
        layout.rooms.push(Rect {
            x0: x,
            y0: row_y0,
            x1: end,
            y1: inside.y1,
        });
        x = end + WALL_M;
    }
    let pitch = rng.random_range(PILLAR_PITCH_M);
    let side = if clutter {
        rng.random_range(0.4..0.8)
    } else {
        0.6
    };
    let mut py = hall.y0 + PILLAR_FROM_WALL_M + rng.random_range(0.0..pitch / 2.0);
    while py < hall.y1 - PILLAR_FROM_WALL_M {
        let mut px = hall.x0 + PILLAR_FROM_WALL_M + rng.random_range(0.0..pitch / 2.0);
        while px < hall.x1 - PILLAR_FROM_WALL_M {
            p.wall(
                px - side / 2.0,
                py - side / 2.0,
                px + side / 2.0,
                py + side / 2.0,
            );
            px += pitch;
        }
        py += pitch;
    }
    layout.corridors.push(hall);
    layout
}
