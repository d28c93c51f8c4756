//! The launcher's robot processes during a run: it follows the world's lines and does to
//! the processes what the world says is due (kill, stop and continue, restart), and starts
//! the impostors on time.

use std::sync::mpsc;
use std::time::{Duration, Instant};

use mrbp_net::progress::WorldLine;
use mrbp_net::Children;

use super::{Impostor, Life, Spawner};

/// The robot processes, by robot id, in their current lives.
pub(super) struct Team<'a> {
    spawner: &'a Spawner<'a>,
    children: Children,
    /// Robot id -> its current process's index in `children`.
    robots: Vec<usize>,
    /// Robot id -> its current process's id.
    pids: Vec<u32>,
    /// Robot id -> its current life (0: first).
    lives: Vec<u32>,
    /// Impostors still to start.
    impostors: Vec<Impostor>,
    /// Stopped processes and the sim time they go on: (robot id, time).
    thaws: Vec<(usize, f64)>,
}

impl<'a> Team<'a> {
    /// Starts robots `0..n`.
    pub(super) fn start(
        spawner: &'a Spawner<'a>,
        n: usize,
        mut children: Children,
    ) -> anyhow::Result<Self> {
        let robots = (0..n)
            .map(|id| spawner.spawn(id as u32, Life::Robot(0), &mut children))
            .collect::<anyhow::Result<Vec<usize>>>()?;
        let pids = robots.iter().map(|&k| children.pid(k)).collect();
        Ok(Self {
            spawner,
            children,
            robots,
            pids,
            lives: vec![0; n],
            impostors: spawner.args.impostor.clone(),
            thaws: Vec::new(),
        })
    }

    /// Follows the world's lines until it says the run finished (or the deadline passes, or
    /// it goes silent for good). Returns whether the world reported a success.
    pub(super) fn watch(
        &mut self,
        lines: &mpsc::Receiver<WorldLine>,
        deadline: Instant,
    ) -> anyhow::Result<bool> {
        while Instant::now() < deadline {
            match lines.recv_timeout(Duration::from_millis(500)) {
                Ok(WorldLine::Finished { success }) => return Ok(success),
                Ok(line) => self.handle(&line)?,
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
        }
        Ok(false)
    }

    fn handle(&mut self, line: &WorldLine) -> anyhow::Result<()> {
        match *line {
            WorldLine::Tick(ref tick) => self.tick(tick.t)?,
            WorldLine::Killed { robot, t } => {
                if let Some(&k) = self.robots.get(robot as usize) {
                    self.children.kill(k)?;
                    eprintln!("killed robot {robot} (pid {}) at {t:.1} s", self.pid(robot));
                }
            }
            WorldLine::Freeze { robot, t, for_s } => {
                if let Some(&k) = self.robots.get(robot as usize) {
                    self.children.pause(k)?;
                    self.thaws.push((robot as usize, t + for_s));
                    eprintln!(
                        "stopped robot {robot} (pid {}) at {t:.1} s for {for_s} s",
                        self.pid(robot)
                    );
                }
            }
            WorldLine::Restart { robot, t } => self.restart(robot as usize, t)?,
            WorldLine::Listening { .. }
            | WorldLine::Started { .. }
            | WorldLine::Finished { .. } => {}
        }
        Ok(())
    }

    /// Sim time `t` reached: stopped processes due go on, impostors due start.
    fn tick(&mut self, t: f64) -> anyhow::Result<()> {
        let (due, later): (Vec<_>, Vec<_>) = self.thaws.iter().partition(|&&(_, at)| at <= t);
        self.thaws = later;
        for (robot, _) in due {
            self.children.resume(self.robots[robot])?;
            eprintln!("robot {robot} goes on at {t:.1} s");
        }
        let spawner = self.spawner;
        for i in self.impostors.iter().filter(|i| i.at_s <= t) {
            spawner.spawn(i.id, Life::Impostor, &mut self.children)?;
            eprintln!("started an impostor of robot {} at {t:.1} s", i.id);
        }
        self.impostors.retain(|i| i.at_s > t);
        Ok(())
    }

    /// Kills robot `robot`'s process and starts its next life.
    fn restart(&mut self, robot: usize, t: f64) -> anyhow::Result<()> {
        let Some(&k) = self.robots.get(robot) else {
            return Ok(());
        };
        self.children.kill(k)?;
        self.thaws.retain(|&(r, _)| r != robot);
        self.lives[robot] += 1;
        let life = self.lives[robot];
        let k = self
            .spawner
            .spawn(robot as u32, Life::Robot(life), &mut self.children)?;
        let old = self.pids[robot];
        self.robots[robot] = k;
        self.pids[robot] = self.children.pid(k);
        eprintln!(
            "restarted robot {robot} at {t:.1} s: pid {old} killed, pid {} in life {life}",
            self.pids[robot]
        );
        Ok(())
    }

    fn pid(&self, robot: u32) -> u32 {
        self.pids[robot as usize]
    }

    /// The run is over: every stopped process goes on (so that it can hear the shutdown);
    /// returns the children, each robot's current process index and process id.
    pub(super) fn finish(mut self) -> anyhow::Result<(Children, Vec<usize>, Vec<u32>)> {
        for (robot, _) in std::mem::take(&mut self.thaws) {
            self.children.resume(self.robots[robot])?;
        }
        Ok((self.children, self.robots, self.pids))
    }
}
