//! Where a map lands on a canvas: the scale, the offset, and the flip from the map frame
//! (y up, row 0 of the grid at the bottom) to the image (row 0 at the top).

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::Rgb;
use super::shapes::Px;

/// The transform from map-frame metres to canvas pixels for one drawn map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapView {
    /// Pixels per grid cell.
    scale: f64,
    /// Canvas pixel of the map's top-left corner.
    left: f64,
    top: f64,
    /// The map's geometry, copied so the view outlives no borrow.
    origin: Point,
    resolution: f64,
    cells_w: usize,
    cells_h: usize,
}

impl MapView {
    /// The largest scale at which `map` fits in `max_w x max_h` pixels, its top-left corner
    /// at (`left`, `top`) of the canvas.
    pub fn fit(map: &GridMap, max_w: u32, max_h: u32, left: u32, top: u32) -> Self {
        let sx = max_w as f64 / map.width() as f64;
        let sy = max_h as f64 / map.height() as f64;
        Self {
            scale: sx.min(sy),
            left: left as f64,
            top: top as f64,
            origin: map.origin(),
            resolution: map.resolution(),
            cells_w: map.width(),
            cells_h: map.height(),
        }
    }

    /// Width of the drawn map in whole pixels, at least one.
    pub fn width_px(&self) -> u32 {
        ((self.cells_w as f64 * self.scale).round() as u32).max(1)
    }

    /// Height of the drawn map in whole pixels, at least one.
    pub fn height_px(&self) -> u32 {
        ((self.cells_h as f64 * self.scale).round() as u32).max(1)
    }

    /// Canvas column of the map's left edge.
    pub fn left_px(&self) -> u32 {
        self.left as u32
    }

    /// Canvas row of the map's top edge.
    pub fn top_px(&self) -> u32 {
        self.top as u32
    }

    /// Canvas pixels per metre of the map frame.
    pub fn px_per_m(&self) -> f64 {
        self.scale / self.resolution
    }

    /// The canvas position of a map-frame point (y flipped).
    pub fn px(&self, p: Point) -> Px {
        let cx = (p.x - self.origin.x) / self.resolution;
        let cy = (p.y - self.origin.y) / self.resolution;
        (
            self.left + cx * self.scale,
            self.top + (self.cells_h as f64 - cy) * self.scale,
        )
    }

    /// Paints `map`: free cells white, occupied cells dark grey. A pixel that covers several
    /// cells is a wall if any of them is, so thin walls survive downscaling.
    pub fn draw_map(&self, canvas: &mut Canvas, map: &GridMap) {
        self.paint_cells(canvas, map, Some(Rgb::WHITE), Some(Rgb::WALL));
    }

    /// Paints only the occupied cells of `map`, in `wall`; free pixels are left as they are.
    pub fn draw_walls(&self, canvas: &mut Canvas, map: &GridMap, wall: Rgb) {
        self.paint_cells(canvas, map, None, Some(wall));
    }

    /// Paints the pixels over free cells in `free` and over walls in `wall` (`None`: skip).
    /// Paints nothing if `map` is not the map this view was fitted to.
    fn paint_cells(
        &self,
        canvas: &mut Canvas,
        map: &GridMap,
        free: Option<Rgb>,
        wall: Option<Rgb>,
    ) {
        let (w, h) = (map.width(), map.height());
        if (w, h) != (self.cells_w, self.cells_h) {
            return;
        }
        let cells = map.cells();
        for row in 0..self.height_px() {
            // Image rows run down, grid rows up: the top pixel row covers the top grid rows.
            let (r0, r1) = self.cell_range(row, h);
            let (gy0, gy1) = (h - r1, h - r0);
            for col in 0..self.width_px() {
                let (gx0, gx1) = self.cell_range(col, w);
                let occupied =
                    (gy0..gy1).any(|gy| cells[gy * w + gx0..gy * w + gx1].iter().any(|&o| o));
                let color = if occupied { wall } else { free };
                if let Some(color) = color {
                    canvas.set_pixel(
                        self.left as i64 + col as i64,
                        self.top as i64 + row as i64,
                        color,
                    );
                }
            }
        }
    }

    /// The cells `[first, end)` along an axis of `n` cells that pixel `i` covers (at least one).
    fn cell_range(&self, i: u32, n: usize) -> (usize, usize) {
        let first = ((i as f64 / self.scale).floor() as usize).min(n - 1);
        let end = (((i + 1) as f64 / self.scale).ceil() as usize).clamp(first + 1, n);
        (first, end)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map_with_wall_at_top_left() -> GridMap {
        // 4 x 2 cells; row 1 (the top one) has its first cell occupied.
        let mut cells = vec![false; 8];
        cells[4] = true;
        GridMap::new(4, 2, 0.5, Point::new(10.0, 20.0), cells).expect("a valid grid")
    }

    #[test]
    fn the_top_row_of_the_grid_is_the_top_of_the_image() {
        let map = map_with_wall_at_top_left();
        let view = MapView::fit(&map, 40, 40, 0, 0);
        assert_eq!((view.width_px(), view.height_px()), (40, 20));
        let mut canvas = Canvas::new(40, 20, Rgb::BLACK);
        view.draw_map(&mut canvas, &map);
        assert_eq!(canvas.pixel(2, 2), Some(Rgb::WALL));
        assert_eq!(canvas.pixel(2, 17), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(15, 2), Some(Rgb::WHITE));
    }

    #[test]
    fn points_flip_y_and_honour_origin_and_offset() {
        let map = map_with_wall_at_top_left();
        let view = MapView::fit(&map, 40, 40, 5, 7);
        assert_eq!(view.px(Point::new(10.0, 20.0)), (5.0, 27.0));
        assert_eq!(view.px(Point::new(12.0, 21.0)), (45.0, 7.0));
    }

    #[test]
    fn a_thin_wall_survives_downscaling() {
        // 100 x 1 cells with one occupied cell, drawn 10 pixels wide.
        let mut cells = vec![false; 100];
        cells[55] = true;
        let map = GridMap::new(100, 1, 0.1, Point::default(), cells).expect("a valid grid");
        let view = MapView::fit(&map, 10, 10, 0, 0);
        let mut canvas = Canvas::new(10, 1, Rgb::BLACK);
        view.draw_map(&mut canvas, &map);
        assert_eq!(canvas.pixel(5, 0), Some(Rgb::WALL));
        assert_eq!(canvas.pixel(4, 0), Some(Rgb::WHITE));
    }
}
