//! The layout shared by the map figures: a margin, the map, and a legend line under it.

use mrbp_cos::GridMap;

use super::canvas::Canvas;
use super::color::Rgb;
use super::legend::{draw_legend, legend_height, LegendItem};
use super::style::Style;
use super::view::MapView;

/// Largest width of a PNG figure in pixels.
pub const PNG_MAX_WIDTH: u32 = 1200;
/// Largest height of a PNG figure's map in pixels (tall maps are scaled down to fit).
pub const PNG_MAX_HEIGHT: u32 = 1000;

/// A canvas with a map drawn on it, ready for marks, and room for a legend below.
#[derive(Debug, Clone)]
pub struct MapFigure {
    /// The picture.
    pub canvas: Canvas,
    /// Where the map is on the canvas.
    pub view: MapView,
    /// Sizes of marks and text.
    pub style: Style,
}

impl MapFigure {
    /// A figure at most `max_w` pixels wide whose map fits in `max_w x max_h` minus margins,
    /// with a legend line under the map when `with_legend` is set.
    pub fn new(map: &GridMap, max_w: u32, max_h: u32, with_legend: bool) -> Self {
        let margin = Style::for_width(max_w).margin;
        let view = MapView::fit(
            map,
            max_w.saturating_sub(2 * margin),
            max_h.saturating_sub(2 * margin),
            margin,
            margin,
        );
        let style = Style {
            margin,
            ..Style::for_width(view.width_px())
        };
        let legend = if with_legend {
            legend_height(&style) + margin
        } else {
            0
        };
        let mut canvas = Canvas::new(
            view.width_px() + 2 * margin,
            view.height_px() + 2 * margin + legend,
            Rgb::WHITE,
        );
        view.draw_map(&mut canvas, map);
        frame(&mut canvas, &view);
        Self {
            canvas,
            view,
            style,
        }
    }

    /// Draws the legend line under the map.
    pub fn legend(&mut self, items: &[LegendItem]) {
        let m = self.style.margin as i64;
        let y = m * 2 + self.view.height_px() as i64;
        draw_legend(&mut self.canvas, m, y, items, &self.style);
    }

    /// The finished picture.
    pub fn into_canvas(self) -> Canvas {
        self.canvas
    }
}

/// A one-pixel dark frame around the map, so that free space at its border reads as map.
fn frame(canvas: &mut Canvas, view: &MapView) {
    let (w, h) = (view.width_px() as i64, view.height_px() as i64);
    let (x, y) = (view.left_px() as i64, view.top_px() as i64);
    canvas.fill_rect(x - 1, y - 1, w + 2, 1, Rgb::WALL);
    canvas.fill_rect(x - 1, y + h, w + 2, 1, Rgb::WALL);
    canvas.fill_rect(x - 1, y, 1, h, Rgb::WALL);
    canvas.fill_rect(x + w, y, 1, h, Rgb::WALL);
}

#[cfg(test)]
mod tests {
    use super::*;
    use mrbp_cos::Point;

    #[test]
    fn a_wide_map_fills_the_width_and_leaves_room_for_the_legend() {
        let map = GridMap::new(200, 50, 0.1, Point::default(), vec![false; 10_000])
            .expect("a valid grid");
        let figure = MapFigure::new(&map, 1200, 1000, true);
        let m = figure.style.margin;
        assert_eq!(figure.canvas.width(), 1200);
        assert_eq!(figure.view.width_px(), 1200 - 2 * m);
        assert!(figure.canvas.height() > figure.view.height_px() + 2 * m);
        assert_eq!(figure.canvas.pixel(m - 1, m), Some(Rgb::WALL));
        assert_eq!(figure.canvas.pixel(m + 5, m + 5), Some(Rgb::WHITE));
    }
}
