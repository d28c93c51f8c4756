//! A [`Surface`] that paints a [`Canvas`] (anti-aliased shapes, the 5 x 7 font) for PNG files.

use super::surface::{Anchor, Surface};
use crate::render::{Canvas, Rgb};

/// Width of one character of the canvas font at scale 1, spacing column included.
const CHAR_W: f64 = 6.0;
/// Height of the canvas font at scale 1.
const CHAR_H: f64 = 7.0;

/// A canvas being drawn.
#[derive(Debug, Clone)]
pub struct PngSurface {
    canvas: Canvas,
}

impl PngSurface {
    /// A white canvas of `width x height` pixels.
    pub fn new(width: u32, height: u32) -> Self {
        Self {
            canvas: Canvas::new(width, height, Rgb::WHITE),
        }
    }

    /// The painted canvas.
    pub fn finish(self) -> Canvas {
        self.canvas
    }
}

impl Surface for PngSurface {
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, color: Rgb) {
        self.canvas.fill_rect(
            x.round() as i64,
            y.round() as i64,
            w.round() as i64,
            h.round() as i64,
            color,
        );
    }

    fn line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, color: Rgb) {
        self.canvas.line(a, b, width, color);
    }

    fn dot(&mut self, center: (f64, f64), radius: f64, color: Rgb) {
        self.canvas.fill_disc(center, radius, color);
    }

    fn text(&mut self, x: f64, y: f64, text: &str, anchor: Anchor, big: bool, color: Rgb) {
        let scale = if big { 2.0 } else { 1.0 };
        let w = (text.chars().count() as f64 * CHAR_W - 1.0).max(0.0) * scale;
        let left = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - w / 2.0,
            Anchor::End => x - w,
        };
        let top = y - CHAR_H * scale / 2.0;
        self.canvas.text(
            left.round() as i64,
            top.round() as i64,
            text,
            scale as u32,
            color,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn right_anchored_text_ends_at_its_anchor() {
        let mut s = PngSurface::new(40, 10);
        s.text(30.0, 5.0, "II", Anchor::End, false, Rgb::BLACK);
        let c = s.finish();
        let inked: Vec<u32> = (0..40)
            .filter(|&x| (0..10).any(|y| c.pixel(x, y) != Some(Rgb::WHITE)))
            .collect();
        assert!(inked.iter().all(|&x| x < 30), "{inked:?}");
        assert!(inked.iter().any(|&x| x >= 26), "{inked:?}");
    }
}
