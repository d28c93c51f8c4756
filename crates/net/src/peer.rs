//! How a robot's node addresses its peers.

use std::net::SocketAddr;

/// A peer's address as the node keeps it: a robot id when the world server relays MRBP
/// datagrams, the peer's socket address when robots talk directly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Peer {
    /// Relay mode: the robot the world says the datagram came from.
    Robot(u32),
    /// Direct mode: the socket the datagram came from.
    Socket(SocketAddr),
}
