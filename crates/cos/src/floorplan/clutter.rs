//! What real laser-built maps have: furniture (desks, shelves along walls, round tables,
//! cabinets in corridors), doors partly blocked by a box beside the frame, speckle (single
//! cells the laser saw as occupied), and scan rays that leaked through windows into the
//! unknown space around the building (free cells no robot can reach).

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::{Door, Layout, Rect, OUTSIDE_M, WALL_M};
use crate::painter::Painter;

/// No furniture nearer a door's centre than this, metres, so that every door stays usable.
const DOOR_CLEAR_M: f64 = 1.3;
/// Speckle cells per square metre of the building.
const SPECKLE_PER_M2: f64 = 0.01;
/// Scan rays per metre of outer wall.
const RAYS_PER_M: f64 = 0.15;

pub(super) fn furnish(p: &mut Painter, layout: &Layout, rng: &mut ChaCha8Rng) {
    for room in &layout.rooms {
        let pieces = rng.random_range(1..=4);
        for _ in 0..pieces {
            place_piece(p, room, &layout.doors, rng);
        }
    }
    for c in &layout.corridors {
        if c.width() > 6.0 && c.height() > 6.0 {
            // A hall: tables with chairs around them.
            let tables = (c.width() * c.height() / 40.0) as usize;
            for _ in 0..tables {
                let (x, y) = inset_point(c, 1.5, rng);
                if near_door(x, y, &layout.doors, DOOR_CLEAR_M + 0.6) {
                    continue;
                }
                p.disc(x, y, rng.random_range(0.4..0.6));
                for k in 0..4 {
                    let a = k as f64 * std::f64::consts::FRAC_PI_2 + rng.random_range(-0.4..0.4);
                    p.disc(x + 0.85 * a.cos(), y + 0.85 * a.sin(), 0.18);
                }
            }
        } else {
            // A corridor: now and then a cabinet against one of its long walls.
            let long = c.width().max(c.height());
            let cabinets = (long / 12.0) as usize;
            for _ in 0..cabinets {
                let along = rng.random_range(1.0..long - 1.0);
                let low_side = rng.random_bool(0.5);
                let (x0, y0, x1, y1) = if c.width() >= c.height() {
                    let y = if low_side { c.y0 } else { c.y1 - 0.35 };
                    (c.x0 + along, y, c.x0 + along + 0.6, y + 0.35)
                } else {
                    let x = if low_side { c.x0 } else { c.x1 - 0.35 };
                    (x, c.y0 + along, x + 0.35, c.y0 + along + 0.6)
                };
                if !near_door(
                    (x0 + x1) / 2.0,
                    (y0 + y1) / 2.0,
                    &layout.doors,
                    DOOR_CLEAR_M,
                ) {
                    p.wall(x0, y0, x1, y1);
                }
            }
        }
    }
    for door in &layout.doors {
        if door.width >= 0.95 && rng.random_bool(0.2) {
            box_beside(p, door, rng);
        }
    }
}

/// One desk, shelf, table or cabinet somewhere in `room`, away from its doors.
fn place_piece(p: &mut Painter, room: &Rect, doors: &[Door], rng: &mut ChaCha8Rng) {
    for _attempt in 0..8 {
        match rng.random_range(0..4) {
            0 => {
                // A desk.
                let (w, d): (f64, f64) = (rng.random_range(1.2..1.6), rng.random_range(0.6..0.8));
                let (w, d) = if rng.random_bool(0.5) { (w, d) } else { (d, w) };
                let (x, y) = inset_point(room, 0.3 + w.max(d) / 2.0, rng);
                if fits(x, y, w.max(d) / 2.0, room, doors) {
                    p.wall(x - w / 2.0, y - d / 2.0, x + w / 2.0, y + d / 2.0);
                    return;
                }
            }
            1 => {
                // A shelf along one wall.
                let (len, depth) = (rng.random_range(1.0..2.5), rng.random_range(0.35..0.45));
                let (x0, y0, x1, y1) = match rng.random_range(0..4) {
                    0 => {
                        let x = rng.random_range(room.x0..(room.x1 - len).max(room.x0 + 0.01));
                        (x, room.y0, x + len, room.y0 + depth)
                    }
                    1 => {
                        let x = rng.random_range(room.x0..(room.x1 - len).max(room.x0 + 0.01));
                        (x, room.y1 - depth, x + len, room.y1)
                    }
                    2 => {
                        let y = rng.random_range(room.y0..(room.y1 - len).max(room.y0 + 0.01));
                        (room.x0, y, room.x0 + depth, y + len)
                    }
                    _ => {
                        let y = rng.random_range(room.y0..(room.y1 - len).max(room.y0 + 0.01));
                        (room.x1 - depth, y, room.x1, y + len)
                    }
                };
                let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
                if !near_door(cx, cy, doors, DOOR_CLEAR_M + len / 2.0) {
                    p.wall(x0, y0, x1, y1);
                    return;
                }
            }
            2 => {
                // A round table.
                let r = rng.random_range(0.35..0.55);
                let (x, y) = inset_point(room, 0.5 + r, rng);
                if fits(x, y, r, room, doors) {
                    p.disc(x, y, r);
                    return;
                }
            }
            _ => {
                // A cabinet.
                let s = rng.random_range(0.4..0.6);
                let (x, y) = inset_point(room, 0.2 + s / 2.0, rng);
                if fits(x, y, s / 2.0, room, doors) {
                    p.wall(x - s / 2.0, y - s / 2.0, x + s / 2.0, y + s / 2.0);
                    return;
                }
            }
        }
    }
}

/// A box of 0.3 m just inside or outside the door, beside one jamb, narrowing the way
/// through by up to 0.2 m.
fn box_beside(p: &mut Painter, door: &Door, rng: &mut ChaCha8Rng) {
    let overlap = rng.random_range(0.05..0.2);
    let jamb = if rng.random_bool(0.5) { -1.0 } else { 1.0 };
    let side = if rng.random_bool(0.5) { -1.0 } else { 1.0 };
    let along = jamb * (door.width / 2.0 - overlap + 0.15);
    let across = side * (WALL_M / 2.0 + 0.05 + 0.15);
    let (cx, cy) = if door.horizontal_wall {
        (door.x + along, door.y + across)
    } else {
        (door.x + across, door.y + along)
    };
    p.wall(cx - 0.15, cy - 0.15, cx + 0.15, cy + 0.15);
}

fn inset_point(r: &Rect, inset: f64, rng: &mut ChaCha8Rng) -> (f64, f64) {
    let mut range = |lo: f64, hi: f64| {
        if hi > lo {
            rng.random_range(lo..hi)
        } else {
            (lo + hi) / 2.0
        }
    };
    let x = range(r.x0 + inset, r.x1 - inset);
    let y = range(r.y0 + inset, r.y1 - inset);
    (x, y)
}

fn near_door(x: f64, y: f64, doors: &[Door], clear: f64) -> bool {
    doors.iter().any(|d| (d.x - x).hypot(d.y - y) < clear)
}

/// Whether a piece of radius `r` at `(x, y)` leaves the room's doors clear and keeps a
/// passage of 0.9 m to every wall or touches it.
fn fits(x: f64, y: f64, r: f64, room: &Rect, doors: &[Door]) -> bool {
    let gap = |d: f64| !(0.05..=0.9).contains(&d);
    !near_door(x, y, doors, DOOR_CLEAR_M + r)
        && gap(x - r - room.x0)
        && gap(room.x1 - x - r)
        && gap(y - r - room.y0)
        && gap(room.y1 - y - r)
}

/// Rays of free cells from the outer walls' outside faces into the unknown space around the
/// building, as a laser leaves through windows. They never touch the inside.
pub(super) fn scan_rays(p: &mut Painter, inside: Rect, rng: &mut ChaCha8Rng) {
    let perimeter = 2.0 * (inside.width() + inside.height());
    let rays = (perimeter * RAYS_PER_M) as usize;
    let outer = Rect {
        x0: inside.x0 - WALL_M,
        y0: inside.y0 - WALL_M,
        x1: inside.x1 + WALL_M,
        y1: inside.y1 + WALL_M,
    };
    for _ in 0..rays {
        let (x, y, normal) = match rng.random_range(0..4) {
            0 => (
                rng.random_range(outer.x0..outer.x1),
                outer.y0,
                -std::f64::consts::FRAC_PI_2,
            ),
            1 => (
                rng.random_range(outer.x0..outer.x1),
                outer.y1,
                std::f64::consts::FRAC_PI_2,
            ),
            2 => (
                outer.x0,
                rng.random_range(outer.y0..outer.y1),
                std::f64::consts::PI,
            ),
            _ => (outer.x1, rng.random_range(outer.y0..outer.y1), 0.0),
        };
        let a = normal + rng.random_range(-1.0..1.0);
        let len = rng.random_range(0.5..OUTSIDE_M * 2.0);
        let step = 0.02;
        // Start a little outside the wall so the ray never opens it.
        let mut t = 0.08;
        while t < len {
            let (px, py) = (x + t * a.cos(), y + t * a.sin());
            let inside_wall = px >= outer.x0 && px < outer.x1 && py >= outer.y0 && py < outer.y1;
            if inside_wall {
                break;
            }
            p.point(px, py, false);
            t += step;
        }
    }
}

/// Single occupied cells scattered over free space inside the building.
pub(super) fn speckle(p: &mut Painter, inside: Rect, rng: &mut ChaCha8Rng) {
    let count = (inside.width() * inside.height() * SPECKLE_PER_M2).ceil() as usize;
    for _ in 0..count {
        let x = rng.random_range(inside.x0..inside.x1);
        let y = rng.random_range(inside.y0..inside.y1);
        if !p.occupied_at(x, y) {
            p.point(x, y, true);
        }
    }
}
