//! `run.gif`: a run animated frame by frame. Each frame is the map (drawn once), the start and
//! goal, the chain's edges while a chain stands, the robots as discs with their heading, and
//! the time. Frames share one fixed palette and store only what changed since the previous
//! frame (cropped, unchanged pixels transparent), so long runs stay small and quick to write.

use std::path::Path;
use std::time::Duration;

use anyhow::Context;
use mrbp_cos::{GridMap, Point};

use super::canvas::Canvas;
use super::color::{robot_color, Rgb};
use super::figure::MapFigure;
use super::gif_palette::{Quantizer, TRANSPARENT};
use super::markers::{chain_paths, draw_chain, draw_robot, draw_site, draw_time, label_robot};
use super::style::Style;
use super::view::MapView;

/// Largest width of an animation frame in pixels.
pub const GIF_MAX_WIDTH: u32 = 640;
/// Largest height of an animation frame in pixels.
pub const GIF_MAX_HEIGHT: u32 = 480;

/// Records the frames of a run and writes them as a looping GIF.
pub struct GifRecorder {
    /// The map with start and goals, painted once.
    background: Canvas,
    view: MapView,
    style: Style,
    start: Point,
    goals: Vec<Point>,
    quantizer: Quantizer,
    /// Palette indices of the previous frame, for the difference.
    previous: Option<Vec<u8>>,
    encoder: gif::Encoder<Vec<u8>>,
    delay_cs: u16,
    frames: usize,
}

impl GifRecorder {
    /// A recorder for runs on `map` from `start` to `goals` (or staffing task `sites`),
    /// showing each frame for `frame_delay` (rounded to GIF's hundredths of a second, at
    /// least one).
    pub fn new(
        map: &GridMap,
        start: Point,
        goals: &[Point],
        sites: &[Point],
        frame_delay: Duration,
    ) -> anyhow::Result<Self> {
        let mut fig = MapFigure::new(map, GIF_MAX_WIDTH, GIF_MAX_HEIGHT, false);
        let (view, style) = (fig.view, fig.style);
        draw_site(&mut fig.canvas, view.px(start), Rgb::START, "S", &style);
        for &goal in goals {
            draw_site(&mut fig.canvas, view.px(goal), Rgb::GOAL, "G", &style);
        }
        for &site in sites {
            draw_site(&mut fig.canvas, view.px(site), Rgb::GOAL, "T", &style);
        }
        let background = fig.into_canvas();
        let quantizer = Quantizer::new();
        let (w, h) = gif_size(&background)?;
        let mut encoder = gif::Encoder::new(Vec::new(), w, h, &quantizer.rgb_bytes())
            .context("cannot start the animation")?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .context("cannot make the animation loop")?;
        let delay_cs = (frame_delay.as_millis() / 10).clamp(1, u16::MAX as u128) as u16;
        Ok(Self {
            background,
            view,
            style,
            start,
            goals: goals.to_vec(),
            quantizer,
            previous: None,
            encoder,
            delay_cs,
            frames: 0,
        })
    }

    /// Frames recorded so far.
    #[cfg(test)]
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Adds the frame at `t_s` seconds: robot `i` at `poses[i]` (position, heading in radians),
    /// alive unless `alive[i]` is false; `chain` (robot indices, start to goal) when one stands.
    pub fn add_frame(
        &mut self,
        t_s: f64,
        poses: &[(Point, f64)],
        alive: &[bool],
        chain: Option<&[usize]>,
    ) -> anyhow::Result<()> {
        let canvas = self.paint(t_s, poses, alive, chain);
        let indices: Vec<u8> = canvas
            .pixels()
            .chunks_exact(3)
            .map(|p| self.quantizer.index(Rgb([p[0], p[1], p[2]])))
            .collect();
        let frame = delta_frame(self.previous.as_deref(), &indices, canvas.width() as usize);
        let frame = gif::Frame {
            delay: self.delay_cs,
            dispose: gif::DisposalMethod::Keep,
            transparent: Some(TRANSPARENT),
            ..frame
        };
        self.encoder
            .write_frame(&frame)
            .with_context(|| format!("cannot encode frame {} of the animation", self.frames))?;
        self.previous = Some(indices);
        self.frames += 1;
        Ok(())
    }

    /// Writes the animation to `path`.
    pub fn finish(self, path: &Path) -> anyhow::Result<()> {
        let bytes = self
            .encoder
            .into_inner()
            .with_context(|| format!("cannot finish the animation {}", path.display()))?;
        std::fs::write(path, bytes)
            .with_context(|| format!("cannot write the animation {}", path.display()))
    }

    /// The full picture of one frame.
    fn paint(
        &self,
        t_s: f64,
        poses: &[(Point, f64)],
        alive: &[bool],
        chain: Option<&[usize]>,
    ) -> Canvas {
        let (view, style) = (&self.view, &self.style);
        let mut canvas = self.background.clone();
        if let Some(chain) = chain {
            let positions: Vec<Point> = poses.iter().map(|&(p, _)| p).collect();
            for line in chain_paths(self.start, &self.goals, chain, &positions) {
                let points: Vec<_> = line.into_iter().map(|p| view.px(p)).collect();
                draw_chain(&mut canvas, &points, style);
            }
        }
        for (i, &(p, heading)) in poses.iter().enumerate() {
            let is_alive = alive.get(i).copied().unwrap_or(true);
            draw_robot(
                &mut canvas,
                view.px(p),
                Some(heading),
                i,
                robot_color(i),
                is_alive,
                style,
            );
            label_robot(&mut canvas, view.px(p), i, style);
        }
        draw_time(&mut canvas, t_s, style);
        canvas
    }
}

/// The GIF screen size of a canvas; GIF sizes are 16-bit.
fn gif_size(canvas: &Canvas) -> anyhow::Result<(u16, u16)> {
    let w = u16::try_from(canvas.width());
    let h = u16::try_from(canvas.height());
    match (w, h) {
        (Ok(w), Ok(h)) => Ok((w, h)),
        _ => anyhow::bail!(
            "a {} x {} frame is too large for a GIF",
            canvas.width(),
            canvas.height()
        ),
    }
}

/// The part of `current` that differs from `previous`: cropped to the changed rectangle, with
/// unchanged pixels inside it transparent. The first frame is whole; an unchanged frame is a
/// single transparent pixel (it still holds the picture for its delay).
fn delta_frame(previous: Option<&[u8]>, current: &[u8], width: usize) -> gif::Frame<'static> {
    let height = current.len() / width.max(1);
    let Some(previous) = previous.filter(|p| p.len() == current.len()) else {
        return indexed(0, 0, width, height, current.to_vec());
    };
    let changed = |i: usize| previous[i] != current[i];
    let rows: Vec<usize> = (0..height)
        .filter(|&y| (0..width).any(|x| changed(y * width + x)))
        .collect();
    let (Some(&y0), Some(&y1)) = (rows.first(), rows.last()) else {
        return indexed(0, 0, 1, 1, vec![TRANSPARENT]);
    };
    let cols = |x: usize| (y0..=y1).any(|y| changed(y * width + x));
    // Some row changed, so some column did too.
    let x0 = (0..width).find(|&x| cols(x)).unwrap_or(0);
    let x1 = (0..width).rev().find(|&x| cols(x)).unwrap_or(width - 1);
    let mut buffer = Vec::with_capacity((x1 - x0 + 1) * (y1 - y0 + 1));
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * width + x;
            buffer.push(if changed(i) { current[i] } else { TRANSPARENT });
        }
    }
    indexed(x0, y0, x1 - x0 + 1, y1 - y0 + 1, buffer)
}

/// A frame of palette indices at (`left`, `top`); sizes come from a canvas that fits a GIF.
fn indexed(
    left: usize,
    top: usize,
    width: usize,
    height: usize,
    buffer: Vec<u8>,
) -> gif::Frame<'static> {
    gif::Frame {
        left: left as u16,
        top: top as u16,
        width: width as u16,
        height: height as u16,
        buffer: buffer.into(),
        ..gif::Frame::default()
    }
}

/// The time stamp shown on a frame.
#[cfg(test)]
mod tests {
    use super::*;

    /// A 64 m x 32 m floor at 0.1 m, walls around, so that frames are 640 x 320-ish.
    fn floor() -> GridMap {
        let (w, h) = (640, 320);
        let cells = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                x < 3 || y < 3 || x >= w - 3 || y >= h - 3 || (x == 320 && y < 200)
            })
            .collect();
        GridMap::new(w, h, 0.1, Point::default(), cells).expect("a valid grid")
    }

    /// Decodes a GIF into its screen size and the picture after each frame, as indices.
    fn decode(bytes: &[u8]) -> (usize, usize, Vec<Vec<u8>>) {
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::Indexed);
        let mut decoder = options.read_info(bytes).expect("a GIF header");
        let (w, h) = (decoder.width() as usize, decoder.height() as usize);
        let mut screen = vec![TRANSPARENT; w * h];
        let mut pictures = Vec::new();
        while let Some(frame) = decoder.read_next_frame().expect("a whole frame") {
            let (fw, fl, ft) = (
                frame.width as usize,
                frame.left as usize,
                frame.top as usize,
            );
            for (k, &index) in frame.buffer.iter().enumerate() {
                if Some(index) != frame.transparent {
                    screen[(ft + k / fw) * w + fl + k % fw] = index;
                }
            }
            pictures.push(screen.clone());
        }
        (w, h, pictures)
    }

    /// A recorder of the shipped floor, start (2, 2), goal (60, 28), 100 ms a frame.
    fn floor_recorder() -> GifRecorder {
        let goals = [Point::new(60.0, 28.0)];
        GifRecorder::new(
            &floor(),
            Point::new(2.0, 2.0),
            &goals,
            &[],
            Duration::from_millis(100),
        )
        .expect("a recorder")
    }

    #[test]
    fn every_robot_is_labelled_with_its_number_beside_its_disc() {
        let gif = floor_recorder();
        let at = Point::new(30.0, 16.0);
        let (with, alone) = (
            gif.paint(1.0, &[(at, 0.0)], &[true], None),
            gif.paint(1.0, &[], &[], None),
        );
        let (x, y) = gif.view.px(at);
        let r = gif.style.robot_r;
        // Above and to the right of the disc: dark text on a white box.
        let dark = |c: &Canvas| {
            let (x0, y0) = ((x + r) as u32, (y - r) as u32 - 12);
            (x0..x0 + 10)
                .flat_map(|px| (y0..y0 + 12).map(move |py| (px, py)))
                .filter(|&(px, py)| c.pixel(px, py) == Some(Rgb::CHAIN))
                .count()
        };
        assert!(dark(&with) > 3, "no label beside the robot");
        assert_eq!(dark(&alone), 0);
    }

    fn record(frames: usize) -> (Vec<u8>, Vec<Vec<u8>>) {
        let mut gif = floor_recorder();
        let mut expected = Vec::new();
        for k in 0..frames {
            let t = k as f64 * 0.5;
            let poses = [
                (Point::new(5.0 + t * 0.1, 10.0), 0.0),
                (Point::new(40.0, 5.0 + t * 0.05), 1.5),
                (Point::new(50.0, 20.0), t),
            ];
            let chain = (k > frames / 2).then_some(&[0usize, 1, 2][..]);
            gif.add_frame(t, &poses, &[true, k < 10, true], chain)
                .expect("a frame");
            expected.push(gif.previous.clone().expect("the frame just added"));
        }
        assert_eq!(gif.frames(), frames);
        let dir = tempfile::tempdir().expect("a temporary directory");
        let path = dir.path().join("run.gif");
        gif.finish(&path).expect("the GIF is written");
        (std::fs::read(&path).expect("the GIF reads back"), expected)
    }

    #[test]
    fn the_gif_decodes_to_every_frame_as_painted() {
        let (bytes, expected) = record(12);
        let (w, h, pictures) = decode(&bytes);
        assert!(w <= GIF_MAX_WIDTH as usize && h <= GIF_MAX_HEIGHT as usize);
        assert_eq!(pictures.len(), 12);
        for (k, (got, want)) in pictures.iter().zip(&expected).enumerate() {
            assert!(got == want, "frame {k} differs from what was painted");
        }
    }

    #[test]
    fn three_hundred_frames_stay_small_and_quick() {
        let begin = std::time::Instant::now();
        let (bytes, _) = record(300);
        let took = begin.elapsed();
        eprintln!("300 frames: {} bytes in {took:?}", bytes.len());
        assert!(bytes.len() < 3_000_000, "{} bytes", bytes.len());
        assert_eq!(decode(&bytes).2.len(), 300);
    }

    #[test]
    fn finishing_into_a_missing_directory_names_the_path() {
        let map = GridMap::new(4, 4, 1.0, Point::default(), vec![false; 16]).expect("a grid");
        let p = Point::new(1.0, 1.0);
        let gif =
            GifRecorder::new(&map, p, &[p], &[], Duration::from_millis(50)).expect("a recorder");
        let err = gif.finish(Path::new("no-such-dir/run.gif")).unwrap_err();
        assert!(format!("{err:#}").contains("no-such-dir/run.gif"));
    }
}
