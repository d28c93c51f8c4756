//! CPU time a process used, from Linux's `/proc/<pid>/stat`.

/// Clock ticks per second of `/proc`'s `utime` and `stime` (`USER_HZ`, 100 on every Linux
/// architecture the kernel exposes to user space).
const USER_HZ: f64 = 100.0;

/// User plus system CPU seconds the process `pid` used, `None` where `/proc` does not say
/// (not Linux, or the process is gone).
pub fn cpu_seconds(pid: u32) -> Option<f64> {
    let text = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    parse_stat(&text)
}

/// This process's CPU seconds.
pub fn own_cpu_seconds() -> Option<f64> {
    cpu_seconds(std::process::id())
}

/// `utime + stime` of a `stat` line. The command name (field 2) is in parentheses and may
/// hold spaces, so fields are counted from the last `)`.
fn parse_stat(text: &str) -> Option<f64> {
    let rest = &text[text.rfind(')')? + 1..];
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // After the name: state is field 3, so utime (14) and stime (15) are at 11 and 12.
    let utime: u64 = fields.get(11)?.parse().ok()?;
    let stime: u64 = fields.get(12)?.parse().ok()?;
    Some((utime + stime) as f64 / USER_HZ)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utime_and_stime_are_read_after_a_name_with_spaces() {
        let line = "42 (my robot) S 1 42 42 0 -1 4194560 100 0 0 0 250 50 0 0 20 0 1 0";
        assert_eq!(parse_stat(line), Some(3.0));
        assert_eq!(parse_stat("garbage"), None);
    }
}
