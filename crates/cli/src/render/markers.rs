//! The marks of the chain-of-sight pictures: start and goal hexagons (as in the paper's
//! Fig. 1), robots as numbered discs with an optional heading, allocations as rings, and the
//! chain's edges from the start through its robots to the goal.

use mrbp_cos::Point;

use super::canvas::Canvas;
use super::color::Rgb;
use super::font::{text_height, text_width};
use super::shapes::{hexagon, Px};
use super::style::Style;

/// Draws the start or goal as a filled hexagon with a dark outline and a letter inside.
pub fn draw_site(canvas: &mut Canvas, at: Px, color: Rgb, letter: &str, style: &Style) {
    let corners = hexagon(at, style.site_r);
    canvas.fill_polygon(&corners, color);
    canvas.outline_polygon(&corners, style.thin_w, Rgb::CHAIN);
    centred_text(canvas, at, letter, 1, Rgb::WHITE);
}

/// Draws robot `index` as a disc in `color` with its number; `heading` (radians, map frame,
/// counter-clockwise from x) adds a tick from the centre to the rim. A dead robot is grey
/// and crossed out.
pub fn draw_robot(
    canvas: &mut Canvas,
    at: Px,
    heading: Option<f64>,
    index: usize,
    color: Rgb,
    alive: bool,
    style: &Style,
) {
    let r = style.robot_r;
    let fill = if alive { color } else { Rgb::DEAD };
    canvas.fill_disc(at, r, fill);
    canvas.ring(at, r, style.thin_w, Rgb::CHAIN);
    if let Some(theta) = heading.filter(|t| t.is_finite()) {
        // The image's y axis points down, so a counter-clockwise angle has a negated sine.
        let tip = (at.0 + r * theta.cos(), at.1 - r * theta.sin());
        canvas.line(at, tip, style.thin_w + 1.0, Rgb::CHAIN);
    } else if r >= 6.0 && index < 100 {
        centred_text(canvas, at, &index.to_string(), 1, Rgb::WHITE);
    }
    if !alive {
        let d = r * 0.6;
        canvas.line(
            (at.0 - d, at.1 - d),
            (at.0 + d, at.1 + d),
            style.thin_w + 1.0,
            Rgb::CHAIN,
        );
        canvas.line(
            (at.0 - d, at.1 + d),
            (at.0 + d, at.1 - d),
            style.thin_w + 1.0,
            Rgb::CHAIN,
        );
    }
}

/// Draws the place a robot is allocated to: a ring in its colour, a little wider than a robot.
pub fn draw_allocation(canvas: &mut Canvas, at: Px, color: Rgb, style: &Style) {
    canvas.ring(at, style.robot_r + 2.0, style.thin_w + 1.0, color);
}

/// Draws the chain's edges through `points` (start, the chain's robots, goal).
pub fn draw_chain(canvas: &mut Canvas, points: &[Px], style: &Style) {
    canvas.polyline(points, style.chain_w, Rgb::CHAIN);
}

/// Writes the simulated time `t_s` in the picture's top left corner.
pub fn draw_time(canvas: &mut Canvas, t_s: f64, style: &Style) {
    let m = style.margin as i64;
    let text = if t_s.is_finite() {
        format!("t = {t_s:.1} s")
    } else {
        "t = ?".to_string()
    };
    canvas.label(m + 6, m + 6, &text, style.font, Rgb::BLACK, Rgb::WHITE);
}

/// Writes robot `index`'s number beside its disc at `at` (above and to the right), where a
/// heading tick leaves no room inside it.
pub fn label_robot(canvas: &mut Canvas, at: Px, index: usize, style: &Style) {
    let x = (at.0 + style.robot_r).round() as i64;
    let y = (at.1 - style.robot_r).round() as i64 - text_height(1) as i64;
    canvas.label(x, y, &index.to_string(), 1, Rgb::CHAIN, Rgb::WHITE);
}

/// The chain as polylines from the start, one per goal, through `positions[i]` for each
/// robot index `i` of `chain` (indices without a position are skipped). With one goal the
/// chain's own order is the line. With several, the chain lists a tree without its edges: a
/// robot is drawn linked to the nearest of the start and the robots listed before it (the
/// tree's breadth-first order puts its parent there, and the parent is most often the
/// nearest), a goal to the nearest of them all.
pub fn chain_paths(
    start: Point,
    goals: &[Point],
    chain: &[usize],
    positions: &[Point],
) -> Vec<Vec<Point>> {
    let vertices: Vec<Point> = std::iter::once(start)
        .chain(chain.iter().filter_map(|&i| positions.get(i).copied()))
        .collect();
    if let [goal] = goals {
        let mut line = vertices;
        line.push(*goal);
        return vec![line];
    }
    let nearest = |p: Point, among: &[Point]| {
        (0..among.len()).min_by(|&a, &b| p.distance(among[a]).total_cmp(&p.distance(among[b])))
    };
    let parent: Vec<Option<usize>> = (0..vertices.len())
        .map(|k| nearest(vertices[k], &vertices[..k]))
        .collect();
    goals
        .iter()
        .map(|&goal| {
            let mut line = vec![goal];
            let mut at = nearest(goal, &vertices);
            while let Some(k) = at {
                line.push(vertices[k]);
                at = parent[k];
            }
            line.reverse();
            line
        })
        .collect()
}

/// Draws `text` centred on `at`.
fn centred_text(canvas: &mut Canvas, at: Px, text: &str, scale: u32, color: Rgb) {
    let x = at.0 - text_width(text, scale) as f64 / 2.0;
    let y = at.1 - text_height(scale) as f64 / 2.0;
    canvas.text(x.round() as i64, y.round() as i64, text, scale, color);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_runs_from_start_through_its_robots_to_goal_skipping_unknown_ones() {
        let start = Point::new(0.0, 0.0);
        let goal = Point::new(9.0, 9.0);
        let robots = [Point::new(1.0, 1.0), Point::new(2.0, 2.0)];
        let lines = chain_paths(start, &[goal], &[1, 7, 0], &robots);
        assert_eq!(lines, vec![vec![start, robots[1], robots[0], goal]]);
    }

    #[test]
    fn a_tree_is_drawn_as_one_line_per_goal_through_the_nearest_earlier_robot() {
        let start = Point::new(0.0, 0.0);
        let robots = [
            Point::new(4.0, 0.0),
            Point::new(8.0, 0.0),
            Point::new(4.0, 4.0),
        ];
        let (east, north) = (Point::new(12.0, 0.0), Point::new(4.0, 8.0));
        let lines = chain_paths(start, &[east, north], &[0, 1, 2], &robots);
        assert_eq!(
            lines,
            vec![
                vec![start, robots[0], robots[1], east],
                vec![start, robots[0], robots[2], north],
            ]
        );
    }

    #[test]
    fn a_heading_tick_points_up_the_image_for_ninety_degrees() {
        let style = Style::for_width(600);
        let mut canvas = Canvas::new(40, 40, Rgb::WHITE);
        let heading = Some(std::f64::consts::FRAC_PI_2);
        draw_robot(
            &mut canvas,
            (20.5, 20.5),
            heading,
            0,
            Rgb::GOAL,
            true,
            &style,
        );
        let r = style.robot_r;
        assert_eq!(canvas.pixel(20, (20.5 - r / 2.0) as u32), Some(Rgb::CHAIN));
        assert_eq!(canvas.pixel(20, (20.5 + r / 2.0) as u32), Some(Rgb::GOAL));
    }
}
