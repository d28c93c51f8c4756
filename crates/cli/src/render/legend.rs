//! A one-line legend under a figure: a sample of each kind of mark and its name.

use super::canvas::Canvas;
use super::color::Rgb;
use super::font::{text_height, text_width};
use super::markers::{draw_allocation, draw_robot, draw_site};
use super::style::Style;

/// One entry of a legend: the mark it shows and its text.
#[derive(Debug, Clone, PartialEq)]
pub enum LegendItem {
    /// A start or goal hexagon with its letter.
    Site(Rgb, &'static str, String),
    /// A robot disc.
    Robot(Rgb, String),
    /// An allocation ring.
    Allocation(Rgb, String),
    /// A line (chain edges, trajectories).
    Line(Rgb, f64, String),
}

/// Height in pixels of a legend line in `style`.
pub fn legend_height(style: &Style) -> u32 {
    (2.0 * style.site_r).ceil() as u32 + 4
}

/// Draws `items` left to right from (`x`, `y`), the top of the legend line.
pub fn draw_legend(canvas: &mut Canvas, x: i64, y: i64, items: &[LegendItem], style: &Style) {
    let h = legend_height(style) as f64;
    let mid = y as f64 + h / 2.0;
    let swatch = 2.0 * style.site_r + 4.0;
    let mut left = x as f64;
    for item in items {
        let at = (left + swatch / 2.0, mid);
        let text = match item {
            LegendItem::Site(color, letter, text) => {
                draw_site(canvas, at, *color, letter, style);
                text
            }
            LegendItem::Robot(color, text) => {
                draw_robot(canvas, at, None, usize::MAX, *color, true, style);
                text
            }
            LegendItem::Allocation(color, text) => {
                draw_allocation(canvas, at, *color, style);
                text
            }
            LegendItem::Line(color, width, text) => {
                let half = swatch / 2.0 - 2.0;
                canvas.line((at.0 - half, mid), (at.0 + half, mid), *width, *color);
                text
            }
        };
        let tx = (left + swatch + 8.0).round() as i64;
        let ty = (mid - text_height(style.font) as f64 / 2.0).round() as i64;
        canvas.text(tx, ty, text, style.font, Rgb::BLACK);
        left += swatch + 8.0 + text_width(text, style.font) as f64 + 3.0 * swatch / 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_leaves_its_mark_inside_the_legend_line() {
        let style = Style::for_width(600);
        let h = legend_height(&style);
        let mut canvas = Canvas::new(600, h + 20, Rgb::WHITE);
        let items = [
            LegendItem::Site(Rgb::START, "S", "start".into()),
            LegendItem::Line(Rgb::CHAIN, 2.0, "chain".into()),
        ];
        draw_legend(&mut canvas, 0, 10, &items, &style);
        let inked_rows: Vec<u32> = (0..canvas.height())
            .filter(|&y| (0..600).any(|x| canvas.pixel(x, y) != Some(Rgb::WHITE)))
            .collect();
        assert!(!inked_rows.is_empty());
        assert!(inked_rows.iter().all(|&y| (10..10 + h).contains(&y)));
        // The start swatch is drawn in its colour.
        let left_of_letter = (style.site_r / 2.0 + 2.0) as u32;
        assert_eq!(canvas.pixel(left_of_letter, 10 + h / 2), Some(Rgb::START));
    }
}
