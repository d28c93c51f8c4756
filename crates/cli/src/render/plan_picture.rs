//! `plan.png`: the map, the start and goals, the robots, where each is allocated, and the chain.

use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::{robot_color, Rgb};
use super::figure::{MapFigure, PNG_MAX_HEIGHT, PNG_MAX_WIDTH};
use super::legend::LegendItem;
use super::markers::{chain_paths, draw_allocation, draw_chain, draw_robot, draw_site};

/// Draws a plan: robot `i` stands at `robots[i]` and is allocated to `allocations[i]` (a dashed
/// line joins them); `chain` lists robot indices from start to goal and is drawn through the
/// allocations (through a robot's position where it has no allocation).
pub fn render_plan(
    map: &GridMap,
    start: Point,
    goals: &[Point],
    robots: &[Point],
    allocations: &[Point],
    chain: Option<&[usize]>,
) -> Canvas {
    let mut fig = MapFigure::new(map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true);
    let (view, style) = (fig.view, fig.style);
    let targets: Vec<Point> = (0..robots.len())
        .map(|i| allocations.get(i).copied().unwrap_or(robots[i]))
        .collect();
    if let Some(chain) = chain {
        for line in chain_paths(start, goals, chain, &targets) {
            let points: Vec<_> = line.into_iter().map(|p| view.px(p)).collect();
            draw_chain(&mut fig.canvas, &points, &style);
        }
    }
    for (i, (&robot, &target)) in robots.iter().zip(allocations).enumerate() {
        let color = robot_color(i);
        let dash = 2.0 * style.thin_w + 3.0;
        let (a, b) = (view.px(robot), view.px(target));
        fig.canvas.dashed_line(a, b, style.thin_w, dash, color);
        draw_allocation(&mut fig.canvas, b, color, &style);
    }
    draw_site(&mut fig.canvas, view.px(start), Rgb::START, "S", &style);
    for &goal in goals {
        draw_site(&mut fig.canvas, view.px(goal), Rgb::GOAL, "G", &style);
    }
    for (i, &robot) in robots.iter().enumerate() {
        draw_robot(
            &mut fig.canvas,
            view.px(robot),
            None,
            i,
            robot_color(i),
            true,
            &style,
        );
    }
    fig.legend(&[
        LegendItem::Site(Rgb::START, "S", "start".into()),
        LegendItem::Site(Rgb::GOAL, "G", "goal".into()),
        LegendItem::Robot(robot_color(0), "robot".into()),
        LegendItem::Allocation(robot_color(0), "allocation".into()),
        LegendItem::Line(Rgb::CHAIN, style.chain_w, "chain of sight".into()),
    ]);
    fig.into_canvas()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn robots_allocations_and_sites_land_where_the_view_puts_them() {
        let map =
            GridMap::new(100, 50, 0.2, Point::default(), vec![false; 5000]).expect("a valid grid");
        let (start, goal) = (Point::new(1.0, 1.0), Point::new(19.0, 9.0));
        let robots = [Point::new(5.0, 5.0), Point::new(15.0, 2.0)];
        let allocations = [Point::new(8.0, 6.0), Point::new(12.0, 7.0)];
        let canvas = render_plan(&map, start, &[goal], &robots, &allocations, Some(&[0, 1]));
        let view = MapFigure::new(&map, PNG_MAX_WIDTH, PNG_MAX_HEIGHT, true).view;
        let at = |p: Point| {
            let (x, y) = view.px(p);
            canvas.pixel(x as u32 + 3, y as u32 + 3)
        };
        assert_eq!(at(robots[1]), Some(robot_color(1)));
        assert_eq!(at(start), Some(Rgb::START));
        assert_eq!(at(goal), Some(Rgb::GOAL));
        // Halfway between the two allocations lies a chain edge.
        let mid = Point::new(10.0, 6.5);
        let (x, y) = view.px(mid);
        assert_eq!(canvas.pixel(x as u32, y as u32), Some(Rgb::CHAIN));
    }

    #[test]
    fn the_same_plan_gives_the_same_bytes() {
        let map =
            GridMap::new(30, 30, 0.1, Point::default(), vec![false; 900]).expect("a valid grid");
        let p = Point::new(1.5, 1.5);
        let draw = || render_plan(&map, p, &[p], &[p], &[p], None);
        assert_eq!(draw().pixels(), draw().pixels());
    }
}
