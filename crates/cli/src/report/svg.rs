//! A [`Surface`] that writes SVG text by hand: rectangles, lines, circles and text.

use std::fmt::Write;

use super::surface::{Anchor, Surface};
use crate::render::Rgb;

/// An SVG document being drawn.
#[derive(Debug, Clone)]
pub struct SvgSurface {
    width: u32,
    height: u32,
    body: String,
}

impl SvgSurface {
    /// An empty white document of `width x height` pixels.
    pub fn new(width: u32, height: u32) -> Self {
        let mut s = Self {
            width,
            height,
            body: String::new(),
        };
        s.rect(0.0, 0.0, width as f64, height as f64, Rgb::WHITE);
        s
    }

    /// The whole document.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">\n{}</svg>\n",
            self.body,
            w = self.width,
            h = self.height
        )
    }
}

fn hex(c: Rgb) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0[0], c.0[1], c.0[2])
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

// Writing to a String cannot fail: the results of write! are ignored below.
impl Surface for SvgSurface {
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, color: Rgb) {
        let _ = writeln!(
            self.body,
            "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{h:.1}\" fill=\"{}\"/>",
            hex(color)
        );
    }

    fn line(&mut self, a: (f64, f64), b: (f64, f64), width: f64, color: Rgb) {
        let _ = writeln!(
            self.body,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{}\" stroke-width=\"{width:.1}\" stroke-linecap=\"round\"/>",
            a.0,
            a.1,
            b.0,
            b.1,
            hex(color)
        );
    }

    fn dot(&mut self, center: (f64, f64), radius: f64, color: Rgb) {
        let _ = writeln!(
            self.body,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{radius:.1}\" fill=\"{}\" fill-opacity=\"0.75\"/>",
            center.0,
            center.1,
            hex(color)
        );
    }

    fn text(&mut self, x: f64, y: f64, text: &str, anchor: Anchor, big: bool, color: Rgb) {
        let anchor = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let size = if big { 16 } else { 11 };
        let _ = writeln!(
            self.body,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" font-size=\"{size}\" text-anchor=\"{anchor}\" dominant-baseline=\"middle\" fill=\"{}\">{}</text>",
            hex(color),
            escape(text)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped_and_the_document_is_closed() {
        let mut s = SvgSurface::new(10, 10);
        s.text(1.0, 1.0, "a<b & \"c\"", Anchor::Middle, false, Rgb::BLACK);
        let doc = s.finish();
        assert!(doc.contains("a&lt;b &amp; &quot;c&quot;"), "{doc}");
        assert!(doc.starts_with("<svg ") && doc.trim_end().ends_with("</svg>"));
    }
}
