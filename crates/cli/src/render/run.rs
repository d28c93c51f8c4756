//! `run.png`: the map, each robot's trajectory in its own colour, where it ended, the chain
//! of sight when it first stood (through the positions then) and at the end, and both times.

use mrbp_cos::{GridMap, Point};
use mrbp_sim::trial::ChainAt;

use super::canvas::Canvas;
use super::color::{robot_color, Rgb};
use super::figure::{MapFigure, PNG_MAX_HEIGHT, PNG_MAX_WIDTH};
use super::legend::LegendItem;
use super::markers::{chain_paths, draw_chain, draw_robot, draw_site, draw_time, label_robot};
use super::shapes::Px;
use super::style::Style;

/// What the picture of a run shows.
#[derive(Debug, Clone, Copy)]
pub struct RunPicture<'a> {
    /// The start.
    pub start: Point,
    /// The goals.
    pub goals: &'a [Point],
    /// The task sites of a scenario that has them (drawn as `T` hexagons).
    pub sites: &'a [Point],
    /// `trajectories[i]` is robot `i`'s path, oldest first.
    pub trajectories: &'a [Vec<Point>],
    /// Whether each robot was alive at the end (missing entries count as alive).
    pub alive: &'a [bool],
    /// The chain at the end, robot indices from start to goal, drawn through the robots'
    /// final positions.
    pub end_chain: Option<&'a [usize]>,
    /// When the run ended, simulated seconds.
    pub end_s: f64,
    /// The chain when it first stood, with the positions then.
    pub formed: Option<&'a ChainAt>,
}

/// Draws the picture of a run on `map`.
pub fn render_run(map: &GridMap, run: &RunPicture<'_>) -> Canvas {
    let mut fig = MapFigure::new(map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true);
    let (view, style) = (fig.view, fig.style);
    let canvas = &mut fig.canvas;
    for (i, path) in run.trajectories.iter().enumerate() {
        let color = robot_color(i);
        let points: Vec<_> = path.iter().map(|&p| view.px(p)).collect();
        canvas.polyline(&points, style.thin_w + 1.0, color);
        if let Some(&first) = points.first() {
            canvas.ring(first, style.robot_r / 2.0, style.thin_w, color);
        }
    }
    let chain_px = |chain: &[usize], positions: &[Point]| -> Vec<Vec<Px>> {
        chain_paths(run.start, run.goals, chain, positions)
            .into_iter()
            .map(|line| line.into_iter().map(|p| view.px(p)).collect())
            .collect()
    };
    if let Some(formed) = run.formed {
        for points in chain_px(&formed.robots, &formed.positions) {
            canvas.polyline(&points, formed_width(&style), Rgb::FORMED);
            for p in &points[1..points.len() - 1] {
                canvas.ring(*p, style.robot_r, style.thin_w + 1.0, Rgb::FORMED);
            }
        }
    }
    let finals: Vec<Point> = run
        .trajectories
        .iter()
        .map(|path| path.last().copied().unwrap_or(run.start))
        .collect();
    if let Some(chain) = run.end_chain {
        for points in chain_px(chain, &finals) {
            draw_chain(canvas, &points, &style);
        }
    }
    draw_site(canvas, view.px(run.start), Rgb::START, "S", &style);
    for &goal in run.goals {
        draw_site(canvas, view.px(goal), Rgb::GOAL, "G", &style);
    }
    for &site in run.sites {
        draw_site(canvas, view.px(site), Rgb::GOAL, "T", &style);
    }
    for (i, path) in run.trajectories.iter().enumerate() {
        if let Some(&last) = path.last() {
            let is_alive = run.alive.get(i).copied().unwrap_or(true);
            let at = view.px(last);
            draw_robot(canvas, at, None, i, robot_color(i), is_alive, &style);
            if style.robot_r < 6.0 {
                // Too small to hold its number: written beside it.
                label_robot(canvas, at, i, &style);
            }
        }
    }
    draw_time(canvas, run.end_s, &style);
    fig.legend(&legend(run, &style));
    fig.into_canvas()
}

/// The width of the band of the chain when it first stood, under the chain at the end.
fn formed_width(style: &Style) -> f64 {
    style.chain_w + 2.0
}

/// The legend of a run's picture: what it draws, with the chains' times.
fn legend(run: &RunPicture<'_>, style: &Style) -> Vec<LegendItem> {
    let mut items = vec![
        LegendItem::Site(Rgb::START, "S", "start".into()),
        match run.sites {
            [] => LegendItem::Site(Rgb::GOAL, "G", "goal".into()),
            _ => LegendItem::Site(Rgb::GOAL, "T", "task site".into()),
        },
        LegendItem::Line(robot_color(0), style.thin_w + 1.0, "path".into()),
        LegendItem::Robot(robot_color(0), "final pose".into()),
    ];
    if run.alive.iter().any(|a| !a) {
        items.push(LegendItem::Robot(Rgb::DEAD, "shut down".into()));
    }
    // Task sites have no chain lines to name.
    if !run.sites.is_empty() {
        return items;
    }
    if let Some(formed) = run.formed {
        let what = format!("chain {:.1} s", formed.t_s);
        items.push(LegendItem::Line(Rgb::FORMED, formed_width(style), what));
    }
    if run.end_chain.is_some() {
        let what = format!("chain {:.1} s", run.end_s);
        items.push(LegendItem::Line(Rgb::CHAIN, style.chain_w, what));
    }
    items
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> GridMap {
        GridMap::new(100, 50, 0.2, Point::default(), vec![false; 5000]).expect("a valid grid")
    }

    #[test]
    fn trajectories_are_drawn_in_their_robots_colours_and_dead_robots_in_grey() {
        let map = map();
        let paths = vec![
            vec![Point::new(2.0, 5.0), Point::new(10.0, 5.0)],
            vec![Point::new(2.0, 8.0), Point::new(16.0, 8.0)],
        ];
        let run = RunPicture {
            start: Point::new(1.0, 1.0),
            goals: &[Point::new(19.0, 9.0)],
            sites: &[],
            trajectories: &paths,
            alive: &[true, false],
            end_chain: None,
            end_s: 300.0,
            formed: None,
        };
        let canvas = render_run(&map, &run);
        let view = MapFigure::new(&map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true).view;
        let at = |p: Point| {
            let (x, y) = view.px(p);
            canvas.pixel(x as u32, y as u32)
        };
        assert_eq!(at(Point::new(6.0, 5.0)), Some(robot_color(0)));
        assert_eq!(at(Point::new(6.0, 8.0)), Some(robot_color(1)));
        let (x, y) = view.px(Point::new(16.0, 8.0));
        assert_eq!(canvas.pixel(x as u32 + 3, y as u32 - 6), Some(Rgb::DEAD));
    }

    #[test]
    fn task_sites_are_drawn_as_hexagons_where_they_are() {
        let map = map();
        let paths = vec![vec![Point::new(2.0, 5.0), Point::new(10.0, 5.0)]];
        let site = Point::new(15.0, 7.0);
        let run = |sites: &'static [Point]| {
            render_run(
                &map,
                &RunPicture {
                    start: Point::new(1.0, 1.0),
                    goals: &[],
                    sites,
                    trajectories: &paths,
                    alive: &[true],
                    end_chain: Some(&[0]),
                    end_s: 60.0,
                    formed: None,
                },
            )
        };
        static SITES: [Point; 1] = [Point { x: 15.0, y: 7.0 }];
        let (with, without) = (run(&SITES), run(&[]));
        let view = MapFigure::new(&map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true).view;
        // Beside the hexagon's letter, in its fill.
        let (x, y) = view.px(site);
        let near = (x as u32 + 4, y as u32 + 4);
        assert_eq!(with.pixel(near.0, near.1), Some(Rgb::GOAL));
        assert_ne!(without.pixel(near.0, near.1), Some(Rgb::GOAL));
    }

    #[test]
    fn the_chain_at_formation_is_drawn_through_the_positions_then_and_the_time_is_written() {
        let map = map();
        // Robot 0 stood at (10, 2) when the chain formed and ends at (10, 8).
        let paths = vec![vec![Point::new(10.0, 2.0), Point::new(10.0, 8.0)]];
        let formed = ChainAt {
            t_s: 12.5,
            robots: vec![0],
            positions: vec![Point::new(10.0, 2.0)],
        };
        let (start, goal) = (Point::new(2.0, 2.0), Point::new(18.0, 2.0));
        let picture = |formed| {
            render_run(
                &map,
                &RunPicture {
                    start,
                    goals: &[goal],
                    sites: &[],
                    trajectories: &paths,
                    alive: &[true],
                    end_chain: Some(&[0]),
                    end_s: 60.0,
                    formed,
                },
            )
        };
        let (with, without) = (picture(Some(&formed)), picture(None));
        let view = MapFigure::new(&map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true).view;
        // On the formed chain's first edge, from the start to robot 0's place then.
        let (x, y) = view.px(Point::new(6.0, 2.0));
        assert_eq!(with.pixel(x as u32, y as u32), Some(Rgb::FORMED));
        assert_ne!(without.pixel(x as u32, y as u32), Some(Rgb::FORMED));
        // The time label in the top left corner differs from the map's background.
        let m = view_margin(&with);
        assert!((0..40).any(|dx| with.pixel(m + 8 + dx, m + 10) == Some(Rgb::BLACK)));
    }

    /// The picture's margin, from its style.
    fn view_margin(_canvas: &Canvas) -> u32 {
        MapFigure::new(&map(), PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true)
            .style
            .margin
    }
}
