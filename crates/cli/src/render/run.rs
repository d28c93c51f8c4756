//! `run.png`: the map, each robot's trajectory in its own colour, where it ended, and the
//! final chain of sight.

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::{robot_color, Rgb};
use super::figure::{MapFigure, PNG_MAX_HEIGHT, PNG_MAX_WIDTH};
use super::legend::LegendItem;
use super::markers::{chain_points, draw_chain, draw_robot, draw_site};

/// Draws a run: `trajectories[i]` is robot `i`'s path (oldest first), `alive[i]` whether it
/// was alive at the end (missing entries count as alive); `chain` lists robot indices from
/// start to goal and is drawn through the robots' final positions.
pub fn render_run(
    map: &GridMap,
    start: Point,
    goal: Point,
    trajectories: &[Vec<Point>],
    alive: &[bool],
    chain: Option<&[usize]>,
) -> Canvas {
    let mut fig = MapFigure::new(map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true);
    let (view, style) = (fig.view, fig.style);
    for (i, path) in trajectories.iter().enumerate() {
        let color = robot_color(i);
        let points: Vec<_> = path.iter().map(|&p| view.px(p)).collect();
        fig.canvas.polyline(&points, style.thin_w + 1.0, color);
        if let Some(&first) = points.first() {
            fig.canvas
                .ring(first, style.robot_r / 2.0, style.thin_w, color);
        }
    }
    let finals: Vec<Point> = trajectories
        .iter()
        .map(|path| path.last().copied().unwrap_or(start))
        .collect();
    if let Some(chain) = chain {
        let points: Vec<_> = chain_points(start, goal, chain, &finals)
            .into_iter()
            .map(|p| view.px(p))
            .collect();
        draw_chain(&mut fig.canvas, &points, &style);
    }
    draw_site(&mut fig.canvas, view.px(start), Rgb::START, "S", &style);
    draw_site(&mut fig.canvas, view.px(goal), Rgb::GOAL, "G", &style);
    for (i, path) in trajectories.iter().enumerate() {
        if let Some(&last) = path.last() {
            let is_alive = alive.get(i).copied().unwrap_or(true);
            let color = robot_color(i);
            draw_robot(
                &mut fig.canvas,
                view.px(last),
                None,
                i,
                color,
                is_alive,
                &style,
            );
        }
    }
    let mut items = vec![
        LegendItem::Site(Rgb::START, "S", "start".into()),
        LegendItem::Site(Rgb::GOAL, "G", "goal".into()),
        LegendItem::Line(robot_color(0), style.thin_w + 1.0, "trajectory".into()),
        LegendItem::Robot(robot_color(0), "final pose".into()),
    ];
    if alive.iter().any(|a| !a) {
        items.push(LegendItem::Robot(Rgb::DEAD, "shut down".into()));
    }
    if chain.is_some() {
        items.push(LegendItem::Line(Rgb::CHAIN, style.chain_w, "chain".into()));
    }
    fig.legend(&items);
    fig.into_canvas()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectories_are_drawn_in_their_robots_colours_and_dead_robots_in_grey() {
        let map =
            GridMap::new(100, 50, 0.2, Point::default(), vec![false; 5000]).expect("a valid grid");
        let (start, goal) = (Point::new(1.0, 1.0), Point::new(19.0, 9.0));
        let paths = vec![
            vec![Point::new(2.0, 5.0), Point::new(10.0, 5.0)],
            vec![Point::new(2.0, 8.0), Point::new(16.0, 8.0)],
        ];
        let canvas = render_run(&map, start, goal, &paths, &[true, false], None);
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
}
