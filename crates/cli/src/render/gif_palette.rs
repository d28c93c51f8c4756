//! The one palette every GIF frame shares: a transparent entry, a grey ramp, the named
//! colours, and each robot and site colour with its tints towards white and black (the edges
//! of anti-aliased marks). With a fixed palette no frame needs its own quantisation: a pixel
//! is mapped through a table indexed by its colour at 5 bits per channel.

use super::color::{Rgb, ROBOT_COLORS};

/// Palette index used for "unchanged since the previous frame".
pub const TRANSPARENT: u8 = 0;

/// Grey levels in the ramp.
const GREYS: u32 = 32;
/// Entries in the bin table: 5 bits per channel.
const BINS: usize = 1 << 15;

/// The fixed palette and a lookup from any colour to the nearest entry.
#[derive(Debug, Clone)]
pub struct Quantizer {
    /// The palette's colours; entry [`TRANSPARENT`] is never the nearest colour of anything.
    colors: Vec<Rgb>,
    /// For each 15-bit colour bin, the palette index to paint it with.
    table: Vec<u8>,
}

impl Quantizer {
    /// The project's fixed palette.
    pub fn new() -> Self {
        let colors = palette();
        let mut table = vec![TRANSPARENT; BINS];
        for (bin, slot) in table.iter_mut().enumerate() {
            *slot = nearest(&colors, bin_centre(bin));
        }
        // A palette colour is painted with itself, not with a neighbour nearer its bin's centre.
        for (i, c) in colors.iter().enumerate().skip(1) {
            table[bin_of(*c)] = i as u8;
        }
        Self { colors, table }
    }

    /// The palette as GIF wants it: `r, g, b` per entry.
    pub fn rgb_bytes(&self) -> Vec<u8> {
        self.colors.iter().flat_map(|c| c.0).collect()
    }

    /// The palette entry painting `color`.
    pub fn index(&self, color: Rgb) -> u8 {
        self.table[bin_of(color)]
    }

    /// The colour of a palette entry.
    #[cfg(test)]
    pub fn color(&self, index: u8) -> Option<Rgb> {
        self.colors.get(index as usize).copied()
    }
}

/// The palette's colours, at most 256, colours sharing a bin kept once.
fn palette() -> Vec<Rgb> {
    let mut colors = vec![Rgb([255, 0, 255])];
    let push = |c: Rgb, colors: &mut Vec<Rgb>| {
        if colors.len() < 256 && colors.iter().skip(1).all(|d| bin_of(*d) != bin_of(c)) {
            colors.push(c);
        }
    };
    let named = [
        Rgb::WHITE,
        Rgb::BLACK,
        Rgb::WALL,
        Rgb::CHAIN,
        Rgb::DEAD,
        Rgb::HEAT_WALL,
    ];
    for c in named {
        push(c, &mut colors);
    }
    let marks = ROBOT_COLORS.iter().chain(&[Rgb::START, Rgb::GOAL]);
    for &c in marks {
        for alpha in [0.0, 0.25, 0.5, 0.75] {
            push(c.blend(Rgb::WHITE, alpha), &mut colors);
        }
        push(c.blend(Rgb::CHAIN, 0.5), &mut colors);
        push(c.blend(Rgb::WALL, 0.5), &mut colors);
    }
    for k in 0..GREYS {
        push(Rgb::grey((k * 255 / (GREYS - 1)) as u8), &mut colors);
    }
    colors
}

/// The 15-bit bin of a colour.
fn bin_of(c: Rgb) -> usize {
    let [r, g, b] = c.0.map(|v| (v >> 3) as usize);
    (r << 10) | (g << 5) | b
}

/// The colour at the centre of a bin.
fn bin_centre(bin: usize) -> Rgb {
    let channel = |shift: usize| ((((bin >> shift) & 31) << 3) + 4) as u8;
    Rgb([channel(10), channel(5), channel(0)])
}

/// The opaque palette entry nearest to `c` (squared RGB distance; the first on ties).
fn nearest(colors: &[Rgb], c: Rgb) -> u8 {
    let distance = |d: &Rgb| {
        (0..3)
            .map(|k| (d.0[k] as i32 - c.0[k] as i32).pow(2))
            .sum::<i32>()
    };
    let best = colors
        .iter()
        .enumerate()
        .skip(1)
        .min_by_key(|(_, d)| distance(d))
        .map(|(i, _)| i);
    // The palette always holds opaque colours after the transparent entry.
    best.unwrap_or(1) as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_palette_fits_a_gif_and_keeps_the_named_colours_exactly() {
        let q = Quantizer::new();
        assert!(q.colors.len() <= 256);
        for c in [
            Rgb::WHITE,
            Rgb::BLACK,
            Rgb::WALL,
            Rgb::CHAIN,
            Rgb::START,
            Rgb::GOAL,
        ] {
            assert_eq!(q.color(q.index(c)), Some(c), "{c:?}");
        }
        for &c in &ROBOT_COLORS {
            assert_eq!(q.color(q.index(c)), Some(c), "{c:?}");
        }
    }

    #[test]
    fn anti_aliased_edges_map_to_a_near_opaque_entry() {
        let q = Quantizer::new();
        for &c in &ROBOT_COLORS {
            for k in 0..=10 {
                let alpha = k as f32 / 10.0;
                for edge in [c.blend(Rgb::WHITE, alpha), c.blend(Rgb::CHAIN, alpha)] {
                    let i = q.index(edge);
                    assert_ne!(i, TRANSPARENT);
                    let got = q.color(i).expect("an entry of the palette");
                    let far = (0..3).map(|k| (got.0[k] as i32 - edge.0[k] as i32).abs());
                    assert!(far.max() < Some(48), "{edge:?} painted as {got:?}");
                }
            }
        }
    }
}
