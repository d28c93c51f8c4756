//! Colours of the pictures: an RGB triple, blending, and the fixed palette every figure and
//! animation draws from (so a robot has the same colour in `plan.png`, `run.png` and `run.gif`).

/// An opaque colour, 8 bits per channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub [u8; 3]);

impl Rgb {
    /// Pure white: free space and high probability.
    pub const WHITE: Rgb = Rgb([255, 255, 255]);
    /// Pure black: text and low probability.
    pub const BLACK: Rgb = Rgb([0, 0, 0]);
    /// Occupied cells of a map.
    pub const WALL: Rgb = Rgb([64, 64, 64]);
    /// Walls in a heat map, tinted so they do not read as "probability zero".
    pub const HEAT_WALL: Rgb = Rgb([40, 48, 112]);
    /// The start location's hexagon.
    pub const START: Rgb = Rgb([40, 140, 60]);
    /// The goal's hexagon.
    pub const GOAL: Rgb = Rgb([200, 40, 40]);
    /// Edges of a chain of sight.
    pub const CHAIN: Rgb = Rgb([20, 20, 20]);
    /// A robot that was shut down.
    pub const DEAD: Rgb = Rgb([150, 150, 150]);
    /// The chain as it first stood, a wide band under the chain at the end: a pale yellow
    /// that no robot of the palette has.
    pub const FORMED: Rgb = Rgb([255, 214, 64]);

    /// A grey level: 0 is black, 255 is white.
    pub const fn grey(level: u8) -> Rgb {
        Rgb([level, level, level])
    }

    /// This colour moved towards `other` by `alpha` (0: unchanged, 1: `other`).
    pub fn blend(self, other: Rgb, alpha: f32) -> Rgb {
        let a = alpha.clamp(0.0, 1.0);
        let mix = |s: u8, o: u8| (s as f32 + (o as f32 - s as f32) * a).round() as u8;
        Rgb([
            mix(self.0[0], other.0[0]),
            mix(self.0[1], other.0[1]),
            mix(self.0[2], other.0[2]),
        ])
    }
}

/// Robot colours, a qualitative palette (Tableau 10) that stays distinct on white and grey.
pub const ROBOT_COLORS: [Rgb; 10] = [
    Rgb([31, 119, 180]),
    Rgb([255, 127, 14]),
    Rgb([44, 160, 44]),
    Rgb([214, 39, 40]),
    Rgb([148, 103, 189]),
    Rgb([140, 86, 75]),
    Rgb([227, 119, 194]),
    Rgb([127, 127, 127]),
    Rgb([188, 189, 34]),
    Rgb([23, 190, 207]),
];

/// The colour of robot `index`; the palette repeats after ten robots.
pub fn robot_color(index: usize) -> Rgb {
    ROBOT_COLORS[index % ROBOT_COLORS.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blend_reaches_both_ends_and_the_middle() {
        assert_eq!(Rgb::BLACK.blend(Rgb::WHITE, 0.0), Rgb::BLACK);
        assert_eq!(Rgb::BLACK.blend(Rgb::WHITE, 1.0), Rgb::WHITE);
        assert_eq!(Rgb::BLACK.blend(Rgb::WHITE, 0.5), Rgb::grey(128));
        assert_eq!(Rgb::BLACK.blend(Rgb::WHITE, 7.0), Rgb::WHITE);
    }

    #[test]
    fn robot_colours_repeat_after_the_palette() {
        assert_eq!(robot_color(0), robot_color(ROBOT_COLORS.len()));
        assert_ne!(robot_color(0), robot_color(1));
    }
}
