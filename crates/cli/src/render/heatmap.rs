//! A distribution over the location lattice drawn as grey levels, as in the paper's Fig. 4:
//! black is low, white is the distribution's maximum, walls are tinted so they read as walls.

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::Rgb;
use super::view::MapView;

/// Paints `values[k]` at `locations[k]` as a square `spacing_m` metres wide, normalised to the
/// largest value (white); space not on the lattice stays black, walls are [`Rgb::HEAT_WALL`].
/// Negative or non-finite values count as zero; extra values or locations are ignored.
pub fn draw_heat_map(
    canvas: &mut Canvas,
    view: &MapView,
    map: &GridMap,
    locations: &[Point],
    spacing_m: f64,
    values: &[f32],
) {
    let (left, top) = view.px(Point::new(
        map.origin().x,
        map.origin().y + map_height_m(map),
    ));
    canvas.fill_rect(
        left.round() as i64,
        top.round() as i64,
        view.width_px() as i64,
        view.height_px() as i64,
        Rgb::BLACK,
    );
    let max = values.iter().copied().map(clean).fold(0.0f32, f32::max);
    let side = (spacing_m * view.px_per_m()).max(1.0);
    for (&p, &v) in locations.iter().zip(values) {
        let level = if max > 0.0 { clean(v) / max } else { 0.0 };
        let (x, y) = view.px(p);
        let x0 = (x - side / 2.0).round() as i64;
        let y0 = (y - side / 2.0).round() as i64;
        let x1 = (x + side / 2.0).round() as i64;
        let y1 = (y + side / 2.0).round() as i64;
        let grey = (level * 255.0).round() as u8;
        canvas.fill_rect(x0, y0, (x1 - x0).max(1), (y1 - y0).max(1), Rgb::grey(grey));
    }
    view.draw_walls(canvas, map, Rgb::HEAT_WALL);
}

/// A value as a probability mass: non-finite and negative values are zero.
fn clean(v: f32) -> f32 {
    if v.is_finite() && v > 0.0 {
        v
    } else {
        0.0
    }
}

/// The map's height in metres.
fn map_height_m(map: &GridMap) -> f64 {
    map.height() as f64 * map.resolution()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open_map() -> GridMap {
        let mut cells = vec![false; 100];
        cells[99] = true; // the top-right cell is a wall
        GridMap::new(10, 10, 1.0, Point::default(), cells).expect("a valid grid")
    }

    fn paint(values: &[f32]) -> (Canvas, MapView) {
        let map = open_map();
        let view = MapView::fit(&map, 100, 100, 0, 0);
        let mut canvas = Canvas::new(100, 100, Rgb::GOAL);
        let locations = [
            Point::new(2.0, 2.0),
            Point::new(6.0, 6.0),
            Point::new(2.0, 8.0),
        ];
        draw_heat_map(&mut canvas, &view, &map, &locations, 2.0, values);
        (canvas, view)
    }

    #[test]
    fn the_maximum_is_white_and_the_rest_scales_to_it() {
        let (canvas, view) = paint(&[0.2, 0.8, 0.4]);
        let at = |p: Point| {
            let (x, y) = view.px(p);
            canvas.pixel(x as u32, y as u32)
        };
        assert_eq!(at(Point::new(6.0, 6.0)), Some(Rgb::WHITE));
        assert_eq!(at(Point::new(2.0, 8.0)), Some(Rgb::grey(128)));
        assert_eq!(at(Point::new(2.0, 2.0)), Some(Rgb::grey(64)));
        // Off the lattice is black (no mass), the wall is tinted, nothing is left unpainted.
        assert_eq!(at(Point::new(8.5, 1.5)), Some(Rgb::BLACK));
        assert_eq!(at(Point::new(9.5, 9.5)), Some(Rgb::HEAT_WALL));
        assert!(canvas.pixels().chunks(3).all(|p| p != Rgb::GOAL.0));
    }

    #[test]
    fn an_all_zero_or_broken_distribution_is_black_not_a_panic() {
        let (canvas, view) = paint(&[0.0, f32::NAN, -1.0]);
        let (x, y) = view.px(Point::new(6.0, 6.0));
        assert_eq!(canvas.pixel(x as u32, y as u32), Some(Rgb::BLACK));
    }
}
