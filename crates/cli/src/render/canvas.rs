//! A raster of RGB pixels, row 0 at the top, with pixel-space painting and PNG output.
//!
//! Shapes live in `shapes.rs`, text in `font.rs`; both paint through [`Canvas::blend_pixel`].

use std::path::Path;

use anyhow::Context;

use super::color::Rgb;

/// An RGB image being painted. Coordinates are pixels, x right and y down from the top-left.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    width: u32,
    height: u32,
    /// Row-major from the top row, three bytes per pixel.
    pixels: Vec<u8>,
}

impl Canvas {
    /// A canvas of `width x height` pixels filled with `background`.
    pub fn new(width: u32, height: u32, background: Rgb) -> Self {
        let count = width as usize * height as usize;
        let mut pixels = Vec::with_capacity(count * 3);
        for _ in 0..count {
            pixels.extend_from_slice(&background.0);
        }
        Self {
            width,
            height,
            pixels,
        }
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The pixel bytes, RGB, row-major from the top row.
    pub fn pixels(&self) -> &[u8] {
        &self.pixels
    }

    /// The colour at a pixel, or `None` off the canvas.
    #[cfg(test)]
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        let i = self.offset(x as i64, y as i64)?;
        Some(Rgb([
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
        ]))
    }

    /// Sets a pixel; pixels off the canvas are ignored.
    pub fn set_pixel(&mut self, x: i64, y: i64, color: Rgb) {
        if let Some(i) = self.offset(x, y) {
            self.pixels[i..i + 3].copy_from_slice(&color.0);
        }
    }

    /// Paints `color` over a pixel with coverage `alpha` in [0, 1]; off the canvas is ignored.
    pub fn blend_pixel(&mut self, x: i64, y: i64, color: Rgb, alpha: f32) {
        if alpha <= 0.0 {
            return;
        }
        if let Some(i) = self.offset(x, y) {
            let old = Rgb([self.pixels[i], self.pixels[i + 1], self.pixels[i + 2]]);
            self.pixels[i..i + 3].copy_from_slice(&old.blend(color, alpha).0);
        }
    }

    /// Fills the rectangle of `w x h` pixels whose top-left pixel is (`x`, `y`), clipped.
    pub fn fill_rect(&mut self, x: i64, y: i64, w: i64, h: i64, color: Rgb) {
        let x0 = x.clamp(0, self.width as i64);
        let x1 = (x + w).clamp(0, self.width as i64);
        let y0 = y.clamp(0, self.height as i64);
        let y1 = (y + h).clamp(0, self.height as i64);
        for row in y0..y1 {
            for col in x0..x1 {
                self.set_pixel(col, row, color);
            }
        }
    }

    /// Writes the canvas as a PNG file.
    pub fn save_png(&self, path: &Path) -> anyhow::Result<()> {
        image::save_buffer_with_format(
            path,
            &self.pixels,
            self.width,
            self.height,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .with_context(|| format!("cannot write the picture {}", path.display()))
    }

    /// Byte offset of a pixel, or `None` off the canvas.
    fn offset(&self, x: i64, y: i64) -> Option<usize> {
        if x < 0 || y < 0 || x >= self.width as i64 || y >= self.height as i64 {
            return None;
        }
        Some((y as usize * self.width as usize + x as usize) * 3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_off_the_canvas_are_ignored_not_wrapped() {
        let mut canvas = Canvas::new(4, 3, Rgb::WHITE);
        canvas.set_pixel(4, 0, Rgb::BLACK);
        canvas.set_pixel(-1, 1, Rgb::BLACK);
        canvas.fill_rect(-2, -2, 3, 3, Rgb::GOAL);
        assert_eq!(canvas.pixel(0, 0), Some(Rgb::GOAL));
        assert_eq!(canvas.pixel(1, 1), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(3, 0), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(0, 1), Some(Rgb::WHITE));
        assert_eq!(canvas.pixel(4, 0), None);
    }

    #[test]
    fn a_saved_png_decodes_with_its_size_and_pixels() {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("c.png");
        let mut canvas = Canvas::new(7, 5, Rgb::WHITE);
        canvas.set_pixel(6, 4, Rgb::GOAL);
        canvas.save_png(&path).expect("the PNG is written");
        let back = image::open(&path).expect("the PNG decodes").to_rgb8();
        assert_eq!(back.dimensions(), (7, 5));
        assert_eq!(back.get_pixel(6, 4).0, Rgb::GOAL.0);
        assert_eq!(back.as_raw(), canvas.pixels());
    }

    #[test]
    fn saving_into_a_missing_directory_names_the_path() {
        let err = Canvas::new(1, 1, Rgb::WHITE)
            .save_png(Path::new("no-such-dir/x.png"))
            .unwrap_err();
        assert!(format!("{err:#}").contains("no-such-dir/x.png"));
    }
}
