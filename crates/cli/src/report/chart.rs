//! A grouped chart: categories along x, one bar or one strip of dots per series in each, drawn
//! with plotters on any backend, so that the SVG and the PNG of a plot are one drawing. Text
//! is set in DejaVu Sans, which the project ships (the PNG needs the font's outlines; the SVG
//! names the family and carries real text).
//!
//! The y axis is logarithmic when a strip's values span more than a decade and a half (the
//! messages until the chain run from about 1 to 1000), linear otherwise.

use std::ops::Range;
use std::path::Path;
use std::sync::Once;

use anyhow::Context as _;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};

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

/// The font family every chart's text is set in.
const FAMILY: &str = "sans-serif";
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
const AXIS: RGBColor = RGBColor(60, 60, 60);
const BAND: RGBColor = RGBColor(255, 236, 200);
/// Pixels per series in a category, and between categories.
const SLOT_W: u32 = 44;
const GAP_W: u32 = 36;

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

impl Chart {
    /// The picture's size in pixels: wide enough for every slot, at least 720 x 480.
    pub fn size(&self) -> (u32, u32) {
        let per_category = self.series.len().max(1) as u32 * SLOT_W + GAP_W;
        let plot_w = self.categories.len().max(1) as u32 * per_category;
        ((plot_w + 140).max(720), 480)
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> anyhow::Result<String> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, self.size()).into_drawing_area();
            self.draw(&root)
                .map_err(|e| anyhow::anyhow!("cannot draw `{}`: {e}", self.title))?;
            root.present()
                .map_err(|e| anyhow::anyhow!("cannot finish `{}`: {e}", self.title))?;
        }
        Ok(svg)
    }

    /// Writes the chart as a PNG file: drawn into an RGB buffer, then encoded.
    pub fn save_png(&self, path: &Path) -> anyhow::Result<()> {
        let (w, h) = self.size();
        let mut rgb = vec![0u8; w as usize * h as usize * 3];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            self.draw(&root)
                .map_err(|e| anyhow::anyhow!("cannot draw `{}`: {e}", self.title))?;
            root.present()
                .map_err(|e| anyhow::anyhow!("cannot finish `{}`: {e}", self.title))?;
        }
        image::save_buffer_with_format(
            path,
            &rgb,
            w,
            h,
            image::ExtendedColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .with_context(|| format!("cannot write {}", path.display()))
    }

    /// Draws the chart on `root`.
    pub fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        register_font_once();
        root.fill(&WHITE)?;
        match self.log_range() {
            Some(range) => self.draw_with(root, range.log_scale()),
            // Bars leave room above for their values and the legend.
            None if self.kind == Kind::Bars => self.draw_with(root, 0.0..1.5 * self.y_top()),
            None => self.draw_with(root, 0.0..self.y_top()),
        }
    }

    fn draw_with<DB, Y>(&self, root: &DrawingArea<DB, Shift>, y: Y) -> DrawResult<DB>
    where
        DB: DrawingBackend,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let n = self.categories.len().max(1);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, (FAMILY, 24))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(72)
            .build_cartesian_2d(0.0..n as f64, y)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_x_axis()
            .max_light_lines(1)
            .y_desc(&self.y_label)
            .label_style((FAMILY, 15))
            .axis_desc_style((FAMILY, 16))
            .y_label_formatter(&|v| tick_label(*v))
            .draw()?;
        let y_lo = chart.y_range().start;
        if let Some((lo, hi, label)) = &self.band {
            let band = Rectangle::new([(0.0, *lo), (n as f64, *hi)], BAND.filled());
            chart.draw_series([band])?;
            let style = TextStyle::from((FAMILY, 14).into_font())
                .color(&AXIS)
                .pos(Pos::new(HPos::Left, VPos::Top));
            // At the band's top left: the legend takes the top right.
            chart.draw_series([Text::new(label.clone(), (0.02, *hi), style)])?;
        }
        self.marks(&mut chart, y_lo)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font((FAMILY, 15))
            .background_style(WHITE.mix(0.85))
            .border_style(AXIS)
            .draw()?;
        // Category names under the axis, every other one a line lower so that long names
        // do not run into each other.
        let style =
            TextStyle::from((FAMILY, 14).into_font()).pos(Pos::new(HPos::Center, VPos::Top));
        for (c, label) in self.categories.iter().enumerate() {
            let (px, py) = chart.backend_coord(&(c as f64 + 0.5, y_lo));
            let py = py + 8 + if c % 2 == 1 { 18 } else { 0 };
            root.draw(&Text::new(label.clone(), (px, py), style.clone()))?;
        }
        Ok(())
    }

    /// Every series' marks: per category a bar with its value over it, or a dot per value and
    /// the median as a black bar across; each series named for the legend.
    fn marks<DB, CT>(&self, chart: &mut ChartContext<'_, DB, CT>, y_lo: f64) -> DrawResult<DB>
    where
        DB: DrawingBackend,
        CT: CoordTranslate<From = (f64, f64)>,
    {
        let slot = 1.0 - f64::from(GAP_W) / f64::from(self.series.len() as u32 * SLOT_W + GAP_W);
        let per_series = slot / self.series.len().max(1) as f64;
        let value_style = TextStyle::from((FAMILY, 13).into_font())
            .color(&AXIS)
            .pos(Pos::new(HPos::Center, VPos::Bottom));
        for (k, series) in self.series.iter().enumerate() {
            let fill = color(series.color);
            let (mut bars, mut labels, mut dots, mut medians) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for c in 0..self.categories.len() {
                let values = series.values.get(c).map(Vec::as_slice).unwrap_or(&[]);
                let x0 = c as f64 + (1.0 - slot) / 2.0 + k as f64 * per_series;
                let at = |f: f64| x0 + f * per_series;
                match self.kind {
                    Kind::Bars => {
                        if let Some(&v) = values.first() {
                            bars.push(Rectangle::new(
                                [(at(0.1), y_lo), (at(0.9), v)],
                                fill.filled(),
                            ));
                            let text = format!("{v:.2}");
                            labels.push(Text::new(text, (at(0.5), v), value_style.clone()));
                        }
                    }
                    Kind::Strip => {
                        for (i, &v) in values.iter().enumerate() {
                            // A fixed spread across the slot, so that equal values stay apart.
                            let spread = ((i * 7) % 11) as f64 / 10.0 - 0.5;
                            let point = (at(0.5 + 0.7 * spread), v.max(y_lo));
                            dots.push(Circle::new(point, 4, fill.filled()));
                        }
                        if let Some(m) = median(values) {
                            let line = vec![(at(0.08), m), (at(0.92), m)];
                            medians.push(PathElement::new(line, BLACK.stroke_width(3)));
                        }
                    }
                }
            }
            chart
                .draw_series(bars)?
                .label(series.name.clone())
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 12, y + 6)], fill.filled()));
            chart.draw_series(labels)?;
            chart.draw_series(dots)?;
            chart.draw_series(medians)?;
        }
        Ok(())
    }

    /// The y range of a log axis, when the chart wants one: strips whose positive values
    /// span more than a factor of 30.
    fn log_range(&self) -> Option<Range<f64>> {
        if self.kind != Kind::Strip || self.y_max.is_some() {
            return None;
        }
        let values = self.series.iter().flat_map(|s| s.values.iter().flatten());
        let (lo, hi) = values
            .copied()
            .chain(self.band.iter().flat_map(|b| [b.0, b.1]))
            .filter(|v| *v > 0.0)
            .fold((f64::INFINITY, 0.0_f64), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        (hi / lo > 30.0).then(|| 10f64.powf(lo.log10().floor())..10f64.powf(hi.log10().ceil()))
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
            .fold(0.0_f64, f64::max)
            // Headroom for the legend.
            * 1.2;
        let step = nice_step(data.max(1e-9) / 5.0);
        (data / step).ceil().max(1.0) * step
    }
}

fn color(c: Rgb) -> RGBColor {
    RGBColor(c.0[0], c.0[1], c.0[2])
}

/// Registers the shipped font under [`FAMILY`] before the first drawing.
fn register_font_once() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is the one compiled in; it parses.
        let _ = register_font(FAMILY, FontStyle::Normal, FONT);
    });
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

/// A tick's label: whole numbers without decimals, others with at most two.
fn tick_label(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{v:.0}")
    } else {
        let s = format!("{v:.2}");
        s.trim_end_matches('0').to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip(values: Vec<Vec<f64>>, band: Option<(f64, f64, String)>) -> Chart {
        Chart {
            title: "t".into(),
            y_label: "y".into(),
            categories: vec!["a".into(), "b".into()],
            series: vec![Series {
                name: "mrbp".into(),
                color: Rgb::GOAL,
                values,
            }],
            kind: Kind::Strip,
            y_max: None,
            band,
        }
    }

    #[test]
    fn nice_steps_are_one_two_or_five_and_ticks_read_plainly() {
        assert_eq!(nice_step(0.17), 0.2);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(40.0), 50.0);
        assert_eq!(tick_label(100.0), "100");
        assert_eq!(tick_label(0.25), "0.25");
        assert_eq!(tick_label(0.5), "0.5");
    }

    #[test]
    fn a_strip_chart_draws_a_dot_per_value_the_band_and_real_text() {
        let chart = strip(
            vec![vec![1.0, 2.0, 3.0], vec![5.0]],
            Some((1.5, 4.0, "paper".into())),
        );
        assert!(
            chart.log_range().is_none(),
            "values within a decade: linear"
        );
        let svg = chart.to_svg().unwrap();
        assert_eq!(svg.matches("<circle").count(), 4, "{svg}");
        // plotters writes each text on a line of its own.
        assert!(
            svg.contains("\npaper\n") && svg.contains("\nmrbp\n"),
            "{svg}"
        );
        assert!(svg.contains("font-family=\"sans-serif\""));
    }

    #[test]
    fn values_over_three_decades_get_a_log_axis_from_decade_to_decade() {
        let chart = strip(vec![vec![1.0, 40.0], vec![1154.0]], None);
        assert_eq!(chart.log_range(), Some(1.0..10_000.0));
        let svg = chart.to_svg().unwrap();
        for tick in ["\n1\n", "\n10\n", "\n100\n", "\n1000\n"] {
            assert!(svg.contains(tick), "no tick {tick}");
        }
    }

    #[test]
    fn the_png_is_the_size_the_chart_says() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.png");
        let chart = strip(vec![vec![1.0], vec![2.0]], None);
        chart.save_png(&path).unwrap();
        let img = image::open(&path).unwrap();
        assert_eq!((img.width(), img.height()), chart.size());
    }
}
