//! A distribution over the location lattice drawn as grey levels, as in the paper's Fig. 4:
//! on a log scale of its own ([`LogScale`]), white its largest value and black its smallest
//! (at most [`MAX_DECADES`] decades below), walls tinted so they read as walls. A belief or an
//! advice is peaked over a few locations and falls off by many orders of magnitude, an
//! evidence may vary by less than one: a linear scale showed one white square, a log scale
//! normalised per panel shows the shape of each.

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::Rgb;
use super::view::MapView;

/// Most decades a heat map spans: values further below its maximum are black.
pub const MAX_DECADES: f32 = 12.0;
/// Fewest decades a heat map spans: a nearly flat distribution is not stretched further.
const MIN_DECADES: f32 = 0.01;

/// A panel's log scale: its largest value white, its smallest positive one black.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogScale {
    /// The largest value (white).
    pub max: f32,
    /// Decades from black to white, [`MIN_DECADES`] to [`MAX_DECADES`].
    pub decades: f32,
}

impl LogScale {
    /// The scale of `values` (negative and non-finite ones count as zero).
    pub fn of(values: &[f32]) -> Self {
        let positive = values.iter().copied().map(clean).filter(|&v| v > 0.0);
        let (min, max) = positive.fold((f32::INFINITY, 0.0f32), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
        let decades = if max > 0.0 { (max / min).log10() } else { 0.0 };
        Self {
            max,
            decades: decades.clamp(MIN_DECADES, MAX_DECADES),
        }
    }

    /// `v`'s grey level: 1 at the maximum, 0 at the scale's decades below it or lower (and
    /// for zero), in proportion to the decades between.
    pub fn level(self, v: f32) -> f32 {
        if !(self.max > 0.0 && v > 0.0) {
            return 0.0;
        }
        ((v / self.max).log10() / self.decades + 1.0).clamp(0.0, 1.0)
    }
}

/// Paints `values[k]` at `locations[k]` as a square `spacing_m` metres wide, on the values'
/// own [`LogScale`] (returned, for the panel's label); space not on the lattice stays black,
/// walls are [`Rgb::HEAT_WALL`].
/// Negative or non-finite values count as zero; extra values or locations are ignored.
pub fn draw_heat_map(
    canvas: &mut Canvas,
    view: &MapView,
    map: &GridMap,
    locations: &[Point],
    spacing_m: f64,
    values: &[f32],
) -> LogScale {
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
    let scale = LogScale::of(values);
    let side = (spacing_m * view.px_per_m()).max(1.0);
    for (&p, &v) in locations.iter().zip(values) {
        let level = scale.level(clean(v));
        let (x, y) = view.px(p);
        let x0 = (x - side / 2.0).round() as i64;
        let y0 = (y - side / 2.0).round() as i64;
        let x1 = (x + side / 2.0).round() as i64;
        let y1 = (y + side / 2.0).round() as i64;
        let grey = (level * 255.0).round() as u8;
        canvas.fill_rect(x0, y0, (x1 - x0).max(1), (y1 - y0).max(1), Rgb::grey(grey));
    }
    view.draw_walls(canvas, map, Rgb::HEAT_WALL);
    scale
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
        let _ = draw_heat_map(&mut canvas, &view, &map, &locations, 2.0, values);
        (canvas, view)
    }

    #[test]
    fn the_maximum_is_white_and_the_rest_falls_by_decades() {
        // The smallest value six decades below the maximum: three decades below is half white.
        let (canvas, view) = paint(&[1e-6, 1.0, 1e-3]);
        let at = |p: Point| {
            let (x, y) = view.px(p);
            canvas.pixel(x as u32, y as u32)
        };
        assert_eq!(at(Point::new(6.0, 6.0)), Some(Rgb::WHITE));
        let half = at(Point::new(2.0, 8.0)).expect("on the canvas");
        assert!(half == Rgb::grey(127) || half == Rgb::grey(128), "{half:?}");
        assert_eq!(at(Point::new(2.0, 2.0)), Some(Rgb::BLACK));
        let scale = LogScale::of(&[1e-6, 1.0, 1e-3]);
        assert!((scale.decades - 6.0).abs() < 1e-4);
        assert!((scale.level(0.1) - 5.0 / 6.0).abs() < 1e-4);
        assert_eq!(scale.level(1e-9), 0.0);
        // Off the lattice is black (no mass), the wall is tinted, nothing is left unpainted.
        assert_eq!(at(Point::new(8.5, 1.5)), Some(Rgb::BLACK));
        assert_eq!(at(Point::new(9.5, 9.5)), Some(Rgb::HEAT_WALL));
        assert!(canvas.pixels().chunks(3).all(|p| p != Rgb::GOAL.0));
    }

    #[test]
    fn the_scale_spans_the_values_within_its_bounds() {
        assert_eq!(LogScale::of(&[0.5, 1.0, 0.0]).decades, 2.0f32.log10());
        assert_eq!(LogScale::of(&[1e-30, 1.0]).decades, MAX_DECADES);
        assert_eq!(LogScale::of(&[1.0, 1.0]).decades, MIN_DECADES);
        assert_eq!(LogScale::of(&[0.0, f32::NAN]).level(1.0), 0.0);
    }

    #[test]
    fn an_all_zero_or_broken_distribution_is_black_not_a_panic() {
        let (canvas, view) = paint(&[0.0, f32::NAN, -1.0]);
        let (x, y) = view.px(Point::new(6.0, 6.0));
        assert_eq!(canvas.pixel(x as u32, y as u32), Some(Rgb::BLACK));
    }
}
