//! A grouped chart: categories along x, one bar or one strip of dots per series in each,
//! drawn on any [`Surface`] so that the SVG and the PNG of a plot are the same picture.

use super::surface::{Anchor, Surface};
use crate::render::Rgb;

/// How a series shows its values in a category.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// One bar per series, the height of its first value (a rate, a count).
    Bars,
    /// Every value as a dot, with the median as a bar across.
    Strip,
}

/// One series: a method, say.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name in the legend.
    pub name: String,
    /// Its colour.
    pub color: Rgb,
    /// Its values per category (same order as the chart's categories).
    pub values: Vec<Vec<f64>>,
}

/// A chart, in data terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title at the top.
    pub title: String,
    /// What the y axis measures.
    pub y_label: String,
    /// Category labels along x.
    pub categories: Vec<String>,
    /// The series.
    pub series: Vec<Series>,
    /// Bars or strips.
    pub kind: Kind,
    /// The top of the y axis; `None` fits the data.
    pub y_max: Option<f64>,
    /// A shaded reference band `(low, high, label)`, e.g. the paper's range.
    pub band: Option<(f64, f64, String)>,
}

const LEFT: f64 = 64.0;
const RIGHT: f64 = 16.0;
const TOP: f64 = 56.0;
const BOTTOM: f64 = 56.0;
const PLOT_H: f64 = 240.0;
const SLOT_W: f64 = 34.0;
const GAP_W: f64 = 26.0;
const AXIS: Rgb = Rgb([60, 60, 60]);
const GRID: Rgb = Rgb([225, 225, 225]);
const BAND: Rgb = Rgb([255, 236, 200]);

impl Chart {
    /// The picture's size in pixels.
    pub fn size(&self) -> (u32, u32) {
        let per_category = self.series.len().max(1) as f64 * SLOT_W + GAP_W;
        let plot_w = (self.categories.len().max(1) as f64 * per_category).max(360.0);
        (
            (LEFT + plot_w + RIGHT).ceil() as u32,
            (TOP + PLOT_H + BOTTOM).ceil() as u32,
        )
    }

    /// Draws the chart on `s`, which is [`Chart::size`] big.
    pub fn draw(&self, s: &mut dyn Surface) {
        let (w, _) = self.size();
        let plot_w = w as f64 - LEFT - RIGHT;
        let top = self.y_top();
        let y_of = |v: f64| TOP + PLOT_H * (1.0 - (v / top).clamp(0.0, 1.0));

        s.text(LEFT, 16.0, &self.title, Anchor::Start, true, Rgb::BLACK);
        self.legend(s, w as f64 - RIGHT);
        if let Some((lo, hi, label)) = &self.band {
            s.rect(LEFT, y_of(*hi), plot_w, y_of(*lo) - y_of(*hi), BAND);
            s.text(
                LEFT + plot_w - 4.0,
                y_of(*hi) + 8.0,
                label,
                Anchor::End,
                false,
                AXIS,
            );
        }
        let step = nice_step(top / 5.0);
        let mut tick = 0.0;
        while tick <= top + 1e-9 {
            let y = y_of(tick);
            s.line((LEFT, y), (LEFT + plot_w, y), 1.0, GRID);
            s.text(
                LEFT - 6.0,
                y,
                &tick_label(tick, step),
                Anchor::End,
                false,
                AXIS,
            );
            tick += step;
        }
        s.text(8.0, TOP - 14.0, &self.y_label, Anchor::Start, false, AXIS);
        s.line((LEFT, TOP), (LEFT, TOP + PLOT_H), 1.5, AXIS);
        s.line(
            (LEFT, TOP + PLOT_H),
            (LEFT + plot_w, TOP + PLOT_H),
            1.5,
            AXIS,
        );

        let per_category = plot_w / self.categories.len().max(1) as f64;
        let slot = (per_category - GAP_W) / self.series.len().max(1) as f64;
        for (c, label) in self.categories.iter().enumerate() {
            let left = LEFT + c as f64 * per_category + GAP_W / 2.0;
            let y = TOP + PLOT_H + 14.0 + if c % 2 == 1 { 14.0 } else { 0.0 };
            s.text(
                left + (per_category - GAP_W) / 2.0,
                y,
                label,
                Anchor::Middle,
                false,
                Rgb::BLACK,
            );
            for (k, series) in self.series.iter().enumerate() {
                let values = series.values.get(c).map(Vec::as_slice).unwrap_or(&[]);
                let x0 = left + k as f64 * slot;
                match self.kind {
                    Kind::Bars => {
                        if let Some(&v) = values.first() {
                            let y = y_of(v);
                            s.rect(x0 + 3.0, y, slot - 6.0, TOP + PLOT_H - y, series.color);
                            s.text(
                                x0 + slot / 2.0,
                                y - 8.0,
                                &format!("{v:.2}"),
                                Anchor::Middle,
                                false,
                                AXIS,
                            );
                        }
                    }
                    Kind::Strip => strip(s, x0, slot, values, &y_of, series.color),
                }
            }
        }
    }

    fn legend(&self, s: &mut dyn Surface, right: f64) {
        let mut x = right;
        for series in self.series.iter().rev() {
            let w = series.name.chars().count() as f64 * 7.0 + 22.0;
            x -= w;
            s.rect(x, 34.0, 12.0, 12.0, series.color);
            s.text(
                x + 16.0,
                40.0,
                &series.name,
                Anchor::Start,
                false,
                Rgb::BLACK,
            );
        }
    }

    fn y_top(&self) -> f64 {
        if let Some(top) = self.y_max {
            return top;
        }
        let data = self
            .series
            .iter()
            .flat_map(|s| s.values.iter().flatten())
            .copied()
            .chain(self.band.iter().map(|b| b.1))
            .fold(0.0_f64, f64::max);
        let step = nice_step(data.max(1e-9) / 5.0);
        (data / step).ceil().max(1.0) * step
    }
}

/// Dots spread across the slot in a fixed pattern, and the median as a black bar.
fn strip(
    s: &mut dyn Surface,
    x0: f64,
    slot: f64,
    values: &[f64],
    y_of: &dyn Fn(f64) -> f64,
    color: Rgb,
) {
    let mid = x0 + slot / 2.0;
    for (i, &v) in values.iter().enumerate() {
        let spread = ((i * 7) % 11) as f64 / 10.0 - 0.5;
        s.dot((mid + spread * (slot - 10.0), y_of(v)), 3.0, color);
    }
    if let Some(m) = median(values) {
        s.line(
            (x0 + 4.0, y_of(m)),
            (x0 + slot - 4.0, y_of(m)),
            2.5,
            Rgb::BLACK,
        );
    }
}

fn median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some((v[n / 2 - 1] + v[n / 2]) / 2.0),
    }
}

/// 1, 2 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * p)
}

fn tick_label(v: f64, step: f64) -> String {
    if step >= 1.0 {
        format!("{v:.0}")
    } else if step >= 0.1 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::svg::SvgSurface;

    #[test]
    fn nice_steps_are_one_two_or_five() {
        assert_eq!(nice_step(0.17), 0.2);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(40.0), 50.0);
    }

    #[test]
    fn a_strip_chart_draws_a_dot_per_value_and_the_band() {
        let chart = Chart {
            title: "t".into(),
            y_label: "y".into(),
            categories: vec!["a".into(), "b".into()],
            series: vec![Series {
                name: "mrbp".into(),
                color: Rgb::GOAL,
                values: vec![vec![1.0, 2.0, 3.0], vec![5.0]],
            }],
            kind: Kind::Strip,
            y_max: None,
            band: Some((10.0, 80.0, "paper".into())),
        };
        let mut s = SvgSurface::new(chart.size().0, chart.size().1);
        chart.draw(&mut s);
        let doc = s.finish();
        assert_eq!(doc.matches("<circle").count(), 4);
        assert!(doc.contains(">paper<"));
    }
}
