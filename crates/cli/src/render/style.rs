//! Sizes of marks and text for a picture of a given width, so that a 1200-pixel figure and a
//! 640-pixel animation frame look alike.

/// Pixel sizes used by the markers, the legend and the labels of one picture.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    /// Radius of a robot's disc.
    pub robot_r: f64,
    /// Circumradius of the start and goal hexagons.
    pub site_r: f64,
    /// Width of chain edges.
    pub chain_w: f64,
    /// Width of trajectories, outlines and thin strokes.
    pub thin_w: f64,
    /// Font scale (font pixels to canvas pixels).
    pub font: u32,
    /// Margin around the map and between blocks.
    pub margin: u32,
}

impl Style {
    /// The style for a map drawn `map_width_px` pixels wide.
    pub fn for_width(map_width_px: u32) -> Self {
        let w = map_width_px as f64;
        Self {
            robot_r: (w / 110.0).clamp(4.0, 12.0),
            site_r: (w / 80.0).clamp(5.0, 15.0),
            chain_w: (w / 400.0).clamp(1.5, 4.0),
            thin_w: (w / 800.0).clamp(1.0, 2.0),
            font: if map_width_px >= 900 { 2 } else { 1 },
            margin: if map_width_px >= 900 { 16 } else { 8 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_grow_with_the_picture_and_stay_bounded() {
        let small = Style::for_width(320);
        let big = Style::for_width(1200);
        assert!(small.robot_r < big.robot_r && big.robot_r <= 12.0);
        assert!(small.font < big.font);
        assert_eq!(Style::for_width(100_000).site_r, 15.0);
    }
}
