//! Anti-aliased shapes on a [`Canvas`], in pixel coordinates (f64, pixel centres at +0.5).
//!
//! Coverage is estimated from the distance to the shape's edge (discs, rings, strokes) or by
//! sampling 4 x 4 points per pixel (polygons), so edges stay smooth at any scale.

use super::canvas::Canvas;
use super::color::Rgb;

/// A point on a canvas, in pixels: x right, y down.
pub type Px = (f64, f64);

/// Samples per pixel side when estimating a polygon's coverage.
const POLYGON_SAMPLES: u32 = 4;

impl Canvas {
    /// Fills a disc of `radius` pixels around `center`.
    pub fn fill_disc(&mut self, center: Px, radius: f64, color: Rgb) {
        self.paint_by_distance(center, radius + 1.0, color, |d| radius + 0.5 - d);
    }

    /// Strokes a circle of `radius` pixels with a line `width` pixels wide.
    pub fn ring(&mut self, center: Px, radius: f64, width: f64, color: Rgb) {
        let half = width / 2.0;
        self.paint_by_distance(center, radius + half + 1.0, color, |d| {
            half + 0.5 - (d - radius).abs()
        });
    }

    /// Strokes the segment from `a` to `b` with round caps, `width` pixels wide.
    pub fn line(&mut self, a: Px, b: Px, width: f64, color: Rgb) {
        let half = width / 2.0;
        let reach = half + 1.0;
        let (x0, x1) = span(a.0.min(b.0) - reach, a.0.max(b.0) + reach);
        let (y0, y1) = span(a.1.min(b.1) - reach, a.1.max(b.1) + reach);
        for y in y0..y1 {
            for x in x0..x1 {
                let d = segment_distance((x as f64 + 0.5, y as f64 + 0.5), a, b);
                self.blend_pixel(x, y, color, coverage(half + 0.5 - d));
            }
        }
    }

    /// Strokes the segment from `a` to `b` as dashes of `dash` pixels with gaps as long.
    pub fn dashed_line(&mut self, a: Px, b: Px, width: f64, dash: f64, color: Rgb) {
        let length = (b.0 - a.0).hypot(b.1 - a.1);
        if length <= 0.0 || dash <= 0.0 {
            return;
        }
        let mut s = 0.0;
        while s < length {
            let e = (s + dash).min(length);
            let at = |t: f64| {
                (
                    a.0 + (b.0 - a.0) * t / length,
                    a.1 + (b.1 - a.1) * t / length,
                )
            };
            self.line(at(s), at(e), width, color);
            s += 2.0 * dash;
        }
    }

    /// Strokes consecutive segments through `points`.
    pub fn polyline(&mut self, points: &[Px], width: f64, color: Rgb) {
        for pair in points.windows(2) {
            self.line(pair[0], pair[1], width, color);
        }
    }

    /// Fills a polygon (even-odd rule) given by its vertices in order.
    pub fn fill_polygon(&mut self, vertices: &[Px], color: Rgb) {
        if vertices.len() < 3 {
            return;
        }
        let min = |f: fn(&Px) -> f64| vertices.iter().map(f).fold(f64::INFINITY, f64::min);
        let max = |f: fn(&Px) -> f64| vertices.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
        let (x0, x1) = span(min(|p| p.0), max(|p| p.0));
        let (y0, y1) = span(min(|p| p.1), max(|p| p.1));
        let n = POLYGON_SAMPLES;
        for y in y0..y1 {
            for x in x0..x1 {
                let inside = (0..n * n)
                    .filter(|k| {
                        let sx = x as f64 + ((k % n) as f64 + 0.5) / n as f64;
                        let sy = y as f64 + ((k / n) as f64 + 0.5) / n as f64;
                        contains(vertices, (sx, sy))
                    })
                    .count();
                self.blend_pixel(x, y, color, inside as f32 / (n * n) as f32);
            }
        }
    }

    /// Strokes the closed outline of a polygon.
    pub fn outline_polygon(&mut self, vertices: &[Px], width: f64, color: Rgb) {
        for (i, &a) in vertices.iter().enumerate() {
            let b = vertices[(i + 1) % vertices.len()];
            self.line(a, b, width, color);
        }
    }

    /// Paints the pixels within `reach` of `center` with coverage `edge(distance)`.
    fn paint_by_distance(&mut self, center: Px, reach: f64, color: Rgb, edge: impl Fn(f64) -> f64) {
        let (x0, x1) = span(center.0 - reach, center.0 + reach);
        let (y0, y1) = span(center.1 - reach, center.1 + reach);
        for y in y0..y1 {
            for x in x0..x1 {
                let d = (x as f64 + 0.5 - center.0).hypot(y as f64 + 0.5 - center.1);
                self.blend_pixel(x, y, color, coverage(edge(d)));
            }
        }
    }
}

/// The vertices of a regular hexagon of circumradius `radius`, a vertex pointing up.
pub fn hexagon(center: Px, radius: f64) -> [Px; 6] {
    std::array::from_fn(|k| {
        let angle = std::f64::consts::FRAC_PI_2 + k as f64 * std::f64::consts::FRAC_PI_3;
        (
            center.0 + radius * angle.cos(),
            center.1 - radius * angle.sin(),
        )
    })
}

/// Integer pixel range covering `[lo, hi]`; non-finite bounds give an empty range.
fn span(lo: f64, hi: f64) -> (i64, i64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0, 0);
    }
    // Clamped so that absurd coordinates cannot make the loops run for ever.
    let clamp = |v: f64| v.clamp(-1.0, 1.0e5) as i64;
    (clamp(lo.floor()), clamp(hi.ceil()) + 1)
}

/// Coverage of a pixel whose centre lies `inside` pixels within an edge.
fn coverage(inside: f64) -> f32 {
    inside.clamp(0.0, 1.0) as f32
}

/// Distance from `p` to the segment `a`-`b`.
fn segment_distance(p: Px, a: Px, b: Px) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

/// Whether `p` lies inside the polygon (even-odd rule).
fn contains(vertices: &[Px], p: Px) -> bool {
    let mut inside = false;
    let mut j = vertices.len() - 1;
    for (i, &a) in vertices.iter().enumerate() {
        let b = vertices[j];
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < (b.0 - a.0) * (p.1 - a.1) / (b.1 - a.1) + a.0 {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_colours_its_centre_and_not_beyond_its_radius() {
        let mut canvas = Canvas::new(20, 20, Rgb::WHITE);
        canvas.fill_disc((10.5, 10.5), 3.0, Rgb::GOAL);
        assert_eq!(canvas.pixel(10, 10), Some(Rgb::GOAL));
        assert_eq!(canvas.pixel(12, 10), Some(Rgb::GOAL));
        assert_eq!(canvas.pixel(15, 10), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(10, 5), Some(Rgb::WHITE));
    }

    #[test]
    fn a_ring_leaves_its_centre_untouched() {
        let mut canvas = Canvas::new(20, 20, Rgb::WHITE);
        canvas.ring((10.5, 10.5), 5.0, 2.0, Rgb::BLACK);
        assert_eq!(canvas.pixel(10, 10), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(15, 10), Some(Rgb::BLACK));
    }

    #[test]
    fn a_line_covers_its_middle_and_its_width_only() {
        let mut canvas = Canvas::new(20, 20, Rgb::WHITE);
        canvas.line((2.0, 10.5), (18.0, 10.5), 3.0, Rgb::BLACK);
        assert_eq!(canvas.pixel(10, 10), Some(Rgb::BLACK));
        assert_eq!(canvas.pixel(10, 9), Some(Rgb::BLACK));
        assert_eq!(canvas.pixel(10, 13), Some(Rgb::WHITE));
    }

    #[test]
    fn a_dashed_line_has_gaps() {
        let mut canvas = Canvas::new(40, 5, Rgb::WHITE);
        canvas.dashed_line((0.0, 2.5), (40.0, 2.5), 1.0, 5.0, Rgb::BLACK);
        assert_eq!(canvas.pixel(2, 2), Some(Rgb::BLACK));
        assert_eq!(canvas.pixel(7, 2), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(12, 2), Some(Rgb::BLACK));
    }

    #[test]
    fn a_hexagon_is_filled_inside_and_empty_outside() {
        let mut canvas = Canvas::new(30, 30, Rgb::WHITE);
        canvas.fill_polygon(&hexagon((15.0, 15.0), 10.0), Rgb::START);
        assert_eq!(canvas.pixel(15, 15), Some(Rgb::START));
        assert_eq!(canvas.pixel(15, 7), Some(Rgb::START));
        // The corner of the bounding box lies outside a hexagon.
        assert_eq!(canvas.pixel(7, 6), Some(Rgb::WHITE));
    }

    #[test]
    fn non_finite_coordinates_paint_nothing() {
        let mut canvas = Canvas::new(5, 5, Rgb::WHITE);
        canvas.fill_disc((f64::NAN, 2.0), 2.0, Rgb::BLACK);
        canvas.line((0.0, 0.0), (f64::INFINITY, 3.0), 1.0, Rgb::BLACK);
        assert!(canvas.pixels().iter().all(|&b| b == 255));
    }
}
