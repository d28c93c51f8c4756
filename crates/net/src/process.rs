//! Child processes that cannot outlive their owner: killed and reaped on drop, on every
//! path out (a normal return, an error, a panic unwinding).

use std::process::{Child, ExitStatus};
use std::time::{Duration, Instant as WallInstant};

/// A set of named child processes. Dropping it kills (SIGKILL) and waits for every child
/// still running, so that no process (and no port it holds) is left behind.
#[derive(Debug, Default)]
pub struct Children {
    children: Vec<(String, Child)>,
}

impl Children {
    /// No children yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes ownership of `child` under `name`; returns its index.
    pub fn adopt(&mut self, name: impl Into<String>, child: Child) -> usize {
        self.children.push((name.into(), child));
        self.children.len() - 1
    }

    /// Child `k`'s process id. Panics if `k` was not returned by [`adopt`](Self::adopt).
    pub fn pid(&self, k: usize) -> u32 {
        self.children[k].1.id()
    }

    /// Child `k`, to talk to or take its pipes. Panics if `k` was not returned by
    /// [`adopt`](Self::adopt).
    pub fn child_mut(&mut self, k: usize) -> &mut Child {
        &mut self.children[k].1
    }

    /// Kills child `k` with SIGKILL and reaps it. Killing one already gone is no error.
    pub fn kill(&mut self, k: usize) -> std::io::Result<ExitStatus> {
        let child = &mut self.children[k].1;
        if let Some(status) = child.try_wait()? {
            return Ok(status);
        }
        child.kill()?;
        child.wait()
    }

    /// Stops child `k` (SIGSTOP), as a robot's computer freezes: it neither runs nor reads
    /// its socket until [`resume`](Self::resume).
    #[cfg(unix)]
    pub fn pause(&mut self, k: usize) -> std::io::Result<()> {
        self.signal(k, rustix::process::Signal::STOP)
    }

    /// Lets a stopped child `k` go on (SIGCONT).
    #[cfg(unix)]
    pub fn resume(&mut self, k: usize) -> std::io::Result<()> {
        self.signal(k, rustix::process::Signal::CONT)
    }

    #[cfg(unix)]
    fn signal(&mut self, k: usize, signal: rustix::process::Signal) -> std::io::Result<()> {
        let child = &mut self.children[k].1;
        if child.try_wait()?.is_some() {
            return Ok(());
        }
        let pid = i32::try_from(child.id())
            .ok()
            .and_then(rustix::process::Pid::from_raw)
            .ok_or_else(|| std::io::Error::other("a child with no valid process id"))?;
        rustix::process::kill_process(pid, signal).map_err(std::io::Error::from)
    }

    /// Waits up to `timeout` for child `k` to exit on its own; `None` if it has not.
    pub fn wait_timeout(
        &mut self,
        k: usize,
        timeout: Duration,
    ) -> std::io::Result<Option<ExitStatus>> {
        let until = WallInstant::now() + timeout;
        loop {
            if let Some(status) = self.children[k].1.try_wait()? {
                return Ok(Some(status));
            }
            if WallInstant::now() >= until {
                return Ok(None);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Kills and reaps every child still running.
    pub fn kill_all(&mut self) {
        for (name, child) in &mut self.children {
            if matches!(child.try_wait(), Ok(None)) {
                if let Err(e) = child.kill() {
                    tracing::warn!("cannot kill {name}: {e}");
                }
            }
            let _ = child.wait();
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        self.kill_all();
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::process::Command;

    /// The process state letter of `/proc/PID/stat` (`T`: stopped).
    fn state(pid: u32) -> char {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
        stat.rsplit(')')
            .next()
            .and_then(|rest| rest.trim_start().chars().next())
            .unwrap_or('?')
    }

    #[test]
    fn a_paused_child_is_stopped_until_resumed() {
        let mut set = Children::new();
        let k = set.adopt("sleep", Command::new("sleep").arg("30").spawn().unwrap());
        let pid = set.pid(k);
        set.pause(k).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        assert_eq!(state(pid), 'T');
        set.resume(k).unwrap();
        std::thread::sleep(Duration::from_millis(50));
        assert_eq!(state(pid), 'S');
        set.kill(k).unwrap();
        assert!(
            set.pause(k).is_ok(),
            "signalling one already gone is no error"
        );
    }

    #[test]
    fn dropping_the_set_kills_and_reaps_a_running_child() {
        let mut set = Children::new();
        let k = set.adopt("sleep", Command::new("sleep").arg("30").spawn().unwrap());
        let pid = set.pid(k);
        assert!(set
            .wait_timeout(k, Duration::from_millis(50))
            .unwrap()
            .is_none());
        drop(set);
        // Reaped: the pid has no /proc entry any more (or is some later, unrelated process
        // that is not our sleep).
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
        assert!(!stat.contains("(sleep)"), "{stat}");
    }
}
