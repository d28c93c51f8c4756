//! A process's resident memory, from Linux's `/proc/self/status`.

/// This process's resident set now and its peak so far, bytes (`VmRSS`, `VmHWM`); `None`
/// where `/proc` does not say (not Linux).
pub fn resident_set() -> Option<ResidentSet> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_status(&text)
}

/// A resident set size and its peak.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ResidentSet {
    /// Resident now, bytes.
    pub now: u64,
    /// The most resident so far, bytes.
    pub peak: u64,
}

fn parse_status(text: &str) -> Option<ResidentSet> {
    let kib = |field: &str| -> Option<u64> {
        let line = text.lines().find(|l| l.starts_with(field))?;
        let value = line[field.len()..].split_whitespace().next()?;
        value.parse::<u64>().ok().map(|k| k * 1024)
    };
    Some(ResidentSet {
        now: kib("VmRSS:")?,
        peak: kib("VmHWM:")?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_resident_set_and_its_peak_are_read_in_bytes() {
        let text = "Name:\tmrbp\nVmHWM:\t  2048 kB\nVmRSS:\t  1024 kB\n";
        assert_eq!(
            parse_status(text),
            Some(ResidentSet {
                now: 1024 * 1024,
                peak: 2048 * 1024
            })
        );
        assert_eq!(parse_status("Name:\tmrbp\n"), None);
        let own = resident_set().expect("Linux says");
        assert!(own.now > 0 && own.peak >= own.now, "{own:?}");
    }
}
