//! `beliefs-R.png`, the paper's Fig. 4: one robot's local evidence, each message it received
//! and its belief, as grey-level maps side by side, each on a log scale of its own (white its
//! largest value, black its smallest; [`super::heatmap`]), each labelled with the decades it
//! spans, with the other robots' positions circled in white and a caption under them that
//! says so.

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::Rgb;
use super::font::text_height;
use super::heatmap::{draw_heat_map, MAX_DECADES};
use super::style::Style;
use super::view::MapView;

/// Largest width of the whole figure in pixels.
const MAX_WIDTH: u32 = 1600;
/// Largest size of one panel's map in pixels.
const PANEL_MAX: u32 = 600;
/// Panels per row.
const MAX_COLUMNS: usize = 4;
/// Lines of the caption under the panels.
const CAPTION_LINES: u32 = 2;

/// Draws each `(label, values)` of `panels` as a heat map over the lattice `locations`
/// (`values[k]` belongs to `locations[k]`, squares `spacing_m` wide), in rows of up to four,
/// circles each of `marks` in white on every panel, and writes `caption` and the scale under
/// them.
pub fn render_beliefs(
    map: &GridMap,
    locations: &[Point],
    spacing_m: f64,
    panels: &[(String, Vec<f32>)],
    marks: &[Point],
    caption: &str,
) -> Canvas {
    let layout = Layout::new(map, panels.len());
    let style = layout.style;
    let mut canvas = Canvas::new(layout.width, layout.height, Rgb::WHITE);
    for ((label, values), view) in panels.iter().zip(&layout.views) {
        let (left, top) = (view.left_px() as i64, view.top_px() as i64);
        let scale = draw_heat_map(&mut canvas, view, map, locations, spacing_m, values);
        let label = format!("{label} (log, {:.1} decades)", scale.decades);
        canvas.text(
            left,
            top - layout.label_h as i64,
            &label,
            style.font,
            Rgb::BLACK,
        );
        for &mark in marks {
            let at = view.px(mark);
            canvas.ring(at, style.robot_r + 1.0, style.thin_w + 2.0, Rgb::GOAL);
            canvas.ring(at, style.robot_r + 1.0, style.thin_w + 0.5, Rgb::WHITE);
        }
    }
    if panels.is_empty() {
        let m = style.margin as i64;
        canvas.text(m, m, "no panels", style.font, Rgb::BLACK);
    }
    let lines = [
        format!("{caption}. Circles: the other robots."),
        format!("Grey levels: a log scale per panel, its smallest value black (at most {MAX_DECADES} decades below), its largest white."),
    ];
    for (k, line) in lines.iter().enumerate() {
        let y = layout.height - (CAPTION_LINES - k as u32) * layout.label_h;
        canvas.text(style.margin as i64, y as i64, line, style.font, Rgb::BLACK);
    }
    canvas
}

/// Where `render_beliefs` puts the maps of `panels` panels: one view each, row by row.
#[cfg(test)]
pub fn panel_views(map: &GridMap, panels: usize) -> Vec<MapView> {
    Layout::new(map, panels).views
}

/// Where the panels go: a grid of equal maps, each under its label line.
#[derive(Debug, Clone)]
struct Layout {
    width: u32,
    height: u32,
    style: Style,
    /// Height of the label line above each map.
    label_h: u32,
    /// One view per panel, row by row.
    views: Vec<MapView>,
}

impl Layout {
    fn new(map: &GridMap, panels: usize) -> Self {
        let cols = panels.clamp(1, MAX_COLUMNS);
        let rows = panels.div_ceil(cols).max(1);
        let margin = Style::for_width(MAX_WIDTH).margin;
        let budget = (MAX_WIDTH - (cols as u32 + 1) * margin) / cols as u32;
        let probe = MapView::fit(map, budget.min(PANEL_MAX), PANEL_MAX, 0, 0);
        let style = Style {
            margin,
            ..Style::for_width(probe.width_px() * cols as u32)
        };
        let label_h = text_height(style.font) + margin / 2;
        let (pw, ph) = (probe.width_px(), probe.height_px());
        let (cell_w, cell_h) = (pw + margin, ph + label_h + margin);
        let views = (0..panels)
            .map(|k| {
                let left = margin + (k % cols) as u32 * cell_w;
                let top = margin + (k / cols) as u32 * cell_h + label_h;
                MapView::fit(map, pw, ph, left, top)
            })
            .collect();
        Self {
            width: margin + cols as u32 * cell_w,
            // The caption's lines under the last row.
            height: margin + rows as u32 * cell_h + CAPTION_LINES * label_h,
            style,
            label_h,
            views,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lattice() -> (GridMap, Vec<Point>) {
        let map =
            GridMap::new(20, 10, 0.5, Point::default(), vec![false; 200]).expect("a valid grid");
        let locations = (0..10)
            .flat_map(|x| (0..5).map(move |y| Point::new(x as f64 + 0.5, y as f64 + 0.5)))
            .collect();
        (map, locations)
    }

    #[test]
    fn each_panel_has_its_maximum_white_at_its_own_location() {
        let (map, locations) = lattice();
        let peak = |k: usize| {
            let mut v = vec![0.01f32; locations.len()];
            v[k / 2] = 0.1;
            v[k] = 1.0;
            v
        };
        let panels = vec![("evidence".into(), peak(0)), ("belief".into(), peak(49))];
        let canvas = render_beliefs(&map, &locations, 1.0, &panels, &[], "test");
        let layout = Layout::new(&map, 2);
        assert_eq!(
            (canvas.width(), canvas.height()),
            (layout.width, layout.height)
        );
        let at = |panel: usize, k: usize| {
            let (x, y) = layout.views[panel].px(locations[k]);
            canvas.pixel(x as u32, y as u32)
        };
        // Each panel spans two decades: its smallest value black, one decade below the
        // maximum half of white.
        let smallest = Some(Rgb::BLACK);
        assert_eq!(at(0, 0), Some(Rgb::WHITE));
        assert_eq!(at(0, 49), smallest);
        assert_eq!(at(1, 49), Some(Rgb::WHITE));
        assert_eq!(at(1, 0), smallest);
        assert!(matches!(at(1, 24), Some(g) if g == Rgb::grey(127) || g == Rgb::grey(128)));
        // Side by side: the second panel is right of the first, on the same row.
        assert!(layout.views[1].left_px() > layout.views[0].left_px());
        assert_eq!(layout.views[1].top_px(), layout.views[0].top_px());
    }

    #[test]
    fn marks_are_circled_on_every_panel() {
        let (map, locations) = lattice();
        let flat = vec![0.0f32; locations.len()];
        let panels = vec![("a".to_string(), flat.clone()), ("b".to_string(), flat)];
        let with = render_beliefs(&map, &locations, 1.0, &panels, &[Point::new(5.0, 2.5)], "");
        let without = render_beliefs(&map, &locations, 1.0, &panels, &[], "");
        let white = |c: &Canvas| c.pixels().chunks(3).filter(|p| *p == [255; 3]).count();
        // All-zero panels are black; only the background margin and the rings are white.
        assert!(white(&with) > white(&without));
    }

    #[test]
    fn no_panels_is_a_small_labelled_canvas_not_a_panic() {
        let (map, locations) = lattice();
        let canvas = render_beliefs(&map, &locations, 1.0, &[], &[], "");
        assert!(canvas.width() > 0 && canvas.height() > 0);
    }
}
