//! What a chart is drawn on: the few primitives the charts use, implemented once for SVG
//! ([`SvgSurface`](super::svg::SvgSurface)) and once for PNG ([`PngSurface`](super::png::PngSurface)),
//! so that both files of a plot come from one drawing.

use crate::render::Rgb;

/// Where a text's anchor point sits on it, horizontally.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// The anchor is the text's left end.
    Start,
    /// The anchor is the text's middle.
    Middle,
    /// The anchor is the text's right end.
    End,
}

/// A drawing surface in pixels, x right and y down from the top-left.
pub trait Surface {
    /// Fills a rectangle whose top-left corner is (`x`, `y`).
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, color: Rgb);
    /// Strokes a segment `width` pixels wide.
    fn line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, color: Rgb);
    /// Fills a disc.
    fn dot(&mut self, center: (f64, f64), radius: f64, color: Rgb);
    /// Writes one line of text whose baseline-ish middle is at `y`; `big` for titles.
    fn text(&mut self, x: f64, y: f64, text: &str, anchor: Anchor, big: bool, color: Rgb);
}
