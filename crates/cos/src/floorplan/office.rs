//! Offices along a corridor: rooms of random widths on both sides, each entered by one door
//! at a random place; a cross corridor on wide floors; deep rooms split into an outer and an
//! inner room; some rooms joined by a second door, one (with clutter) sealed.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Door, Layout, Rect, WALL_M};
use crate::painter::Painter;

/// Floors at least this wide get a cross corridor.
const CROSS_CORRIDOR_FROM_M: f64 = 28.0;
/// Rooms are this wide or more (the last of a row may take what is left, if at least
/// [`MIN_ROOM_M`]).
const ROOM_WIDTH_M: std::ops::Range<f64> = 3.5..7.0;
const MIN_ROOM_M: f64 = 2.5;
/// Rooms deeper than this may be split into an outer and an inner room.
const SPLIT_DEPTH_M: f64 = 7.0;
/// Distance from a room's corner to the nearest edge of its door.
const DOOR_FROM_CORNER_M: f64 = 0.3;

pub(super) fn lay_out(
    p: &mut Painter,
    inside: Rect,
    clutter: bool,
    rng: &mut ChaCha8Rng,
) -> Layout {
    let mut layout = Layout::default();
    let corridor_width = if clutter {
        rng.random_range(1.3..2.2)
    } else {
        rng.random_range(1.6..2.4)
    };
    let centre = inside.y0 + inside.height() / 2.0 + rng.random_range(-0.1..0.1) * inside.height();
    let corridor = Rect {
        x0: inside.x0,
        y0: centre - corridor_width / 2.0,
        x1: inside.x1,
        y1: centre + corridor_width / 2.0,
    };
    p.wall(inside.x0, corridor.y0 - WALL_M, inside.x1, corridor.y0);
    p.wall(inside.x0, corridor.y1, inside.x1, corridor.y1 + WALL_M);
    layout.corridors.push(corridor);
    // Spans of the x axis the rooms fill, between the cross corridor if there is one.
    let mut spans = vec![(inside.x0, inside.x1)];
    if inside.width() >= CROSS_CORRIDOR_FROM_M {
        let w = rng.random_range(1.3..2.0);
        let x0 = inside.x0 + inside.width() * rng.random_range(0.35..0.6);
        let cross = Rect {
            x0,
            y0: inside.y0,
            x1: x0 + w,
            y1: inside.y1,
        };
        p.clear(
            cross.x0,
            corridor.y0 - WALL_M,
            cross.x1,
            corridor.y1 + WALL_M,
        );
        p.wall(cross.x0 - WALL_M, inside.y0, cross.x0, corridor.y0);
        p.wall(cross.x1, inside.y0, cross.x1 + WALL_M, corridor.y0);
        p.wall(cross.x0 - WALL_M, corridor.y1, cross.x0, inside.y1);
        p.wall(cross.x1, corridor.y1, cross.x1 + WALL_M, inside.y1);
        layout.corridors.push(cross);
        spans = vec![
            (inside.x0, cross.x0 - WALL_M),
            (cross.x1 + WALL_M, inside.x1),
        ];
    }
    let mut sealed = !clutter;
    for (band_y0, band_y1, door_y) in [
        (inside.y0, corridor.y0 - WALL_M, corridor.y0 - WALL_M),
        (corridor.y1 + WALL_M, inside.y1, corridor.y1),
    ] {
        for &(x0, x1) in &spans {
            let band = Rect {
                x0,
                y0: band_y0,
                x1,
                y1: band_y1,
            };
            row_of_rooms(p, band, door_y, clutter, &mut sealed, rng, &mut layout);
        }
    }
    layout
}

/// One row of rooms filling `band` (its x span, between its lower and upper walls), each with
/// a door in the corridor wall whose lower face is at `door_y`; at most one room of the
/// floor is sealed (`sealed` says whether one already is).
fn row_of_rooms(
    p: &mut Painter,
    band: Rect,
    door_y: f64,
    clutter: bool,
    sealed: &mut bool,
    rng: &mut ChaCha8Rng,
    layout: &mut Layout,
) {
    let Rect {
        x0,
        y0: band_y0,
        x1,
        y1: band_y1,
    } = band;
    let mut rooms = Vec::new();
    let mut x = x0;
    while x1 - x > 0.0 {
        let w = rng.random_range(ROOM_WIDTH_M);
        let end = if x1 - (x + w + WALL_M) < MIN_ROOM_M {
            x1
        } else {
            x + w
        };
        rooms.push((x, end));
        if end < x1 {
            p.wall(end, band_y0, end + WALL_M, band_y1);
        }
        x = end + WALL_M;
    }
    for (k, &(rx0, rx1)) in rooms.iter().enumerate() {
        let seal = !*sealed && rooms.len() > 2 && rng.random_bool(0.12);
        *sealed |= seal;
        if !seal {
            let door = door_in_wall(rx0, rx1, door_y, clutter, rng);
            cut_door(p, &door);
            layout.doors.push(door);
        }
        let room = Rect {
            x0: rx0,
            y0: band_y0,
            x1: rx1,
            y1: band_y1,
        };
        if room.height() > SPLIT_DEPTH_M && rng.random_bool(0.5) {
            // The partition runs parallel to the corridor; the inner room is entered
            // from the outer one.
            let outer_depth = room.height() * rng.random_range(0.4..0.6);
            let y = if door_y < band_y0 + 0.5 * room.height() {
                band_y1 - outer_depth
            } else {
                band_y0 + outer_depth
            };
            p.wall(rx0, y, rx1, y + WALL_M);
            let inner = door_in_wall(rx0, rx1, y, clutter, rng);
            cut_door(p, &inner);
            layout.doors.push(inner);
            layout.rooms.push(Rect { y1: y, ..room });
            layout.rooms.push(Rect {
                y0: y + WALL_M,
                ..room
            });
        } else {
            layout.rooms.push(room);
        }
        // A second door into the next room along the row, now and then.
        if k + 1 < rooms.len() && rng.random_bool(0.25) {
            let w = door_width(clutter, rng);
            let y = rng.random_range(band_y0 + 0.5 + w / 2.0..band_y1 - 0.5 - w / 2.0);
            let side = Door {
                x: rx1 + WALL_M / 2.0,
                y,
                horizontal_wall: false,
                width: w,
            };
            cut_door(p, &side);
            layout.doors.push(side);
        }
    }
}

/// Clears a door's opening through its wall.
fn cut_door(p: &mut Painter, door: &Door) {
    let (half_w, half_t) = (door.width / 2.0, WALL_M / 2.0);
    if door.horizontal_wall {
        p.clear(
            door.x - half_w,
            door.y - half_t,
            door.x + half_w,
            door.y + half_t,
        );
    } else {
        p.clear(
            door.x - half_t,
            door.y - half_w,
            door.x + half_t,
            door.y + half_w,
        );
    }
}

fn door_width(clutter: bool, rng: &mut ChaCha8Rng) -> f64 {
    if clutter {
        rng.random_range(0.8..1.2)
    } else {
        1.2
    }
}

/// A door somewhere along the wall from `x0` to `x1` whose lower face is at `y`.
fn door_in_wall(x0: f64, x1: f64, y: f64, clutter: bool, rng: &mut ChaCha8Rng) -> Door {
    let width = door_width(clutter, rng).min(x1 - x0 - 2.0 * DOOR_FROM_CORNER_M);
    let lo = x0 + DOOR_FROM_CORNER_M + width / 2.0;
    let hi = x1 - DOOR_FROM_CORNER_M - width / 2.0;
    let x = if hi > lo {
        rng.random_range(lo..hi)
    } else {
        (x0 + x1) / 2.0
    };
    Door {
        x,
        y: y + WALL_M / 2.0,
        horizontal_wall: true,
        width,
    }
}
