//! Socket errors that are no reason to stop a receive loop.

/// Errors of `recv_from` that are no reason to stop: a timeout, an interrupted call, and the
/// ICMP echoes some systems report for an earlier datagram to a closed port.
pub(crate) fn is_transient(e: &std::io::Error) -> bool {
    use std::io::ErrorKind::*;
    matches!(
        e.kind(),
        WouldBlock | TimedOut | Interrupted | ConnectionRefused | ConnectionReset
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{Error, ErrorKind};

    #[test]
    fn timeouts_and_port_echoes_are_transient_other_errors_are_not() {
        for k in [
            ErrorKind::WouldBlock,
            ErrorKind::TimedOut,
            ErrorKind::Interrupted,
            ErrorKind::ConnectionRefused,
            ErrorKind::ConnectionReset,
        ] {
            assert!(is_transient(&Error::from(k)), "{k:?}");
        }
        assert!(!is_transient(&Error::from(ErrorKind::PermissionDenied)));
    }
}
