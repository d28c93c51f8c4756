//! The world protocol: what robot processes and the world server say to each other over UDP.
//!
//! Every datagram is `b"MW"`, a version byte ([`VERSION`]), the sender's epoch (u32) and
//! sequence number (u64), both little-endian ([`Seal`]), one postcard-encoded message, and,
//! when the run has a team key, a 16-byte HMAC-SHA256 tag of everything before it (as MRBP's
//! own datagrams carry). Each end ([`Link`]) refuses a datagram that fails the tag, repeats
//! a sequence number or comes from an older epoch of its sender, and counts it by reason
//! ([`Rejections`]). MRBP's own datagrams (beacons, advice) keep their own format
//! ([`mrbp_node::wire`]); in relay mode they travel inside [`ToWorld::Radio`] and
//! [`ToRobot::Deliver`], untouched.
//!
//! | direction | message | when | carries |
//! |---|---|---|---|
//! | robot -> world | [`ToWorld::Hello`] | at start, every 0.2 s until welcomed | robot id |
//! | world -> robot | [`ToRobot::Welcome`] | answer to every valid hello | id, world clock, time step, time scale, team size |
//! | world -> robot | [`ToRobot::Sense`] | every world step (20 Hz sim) once the run started | sim time, pose; laser scan and goal seen at 10 Hz |
//! | robot -> world | [`ToWorld::Drive`] | answer to every sense | velocity command |
//! | robot -> world | [`ToWorld::Status`] | every 0.25 s sim and on shutdown | counters ([`RobotStatus`]) |
//! | robot -> world | [`ToWorld::Note`] | when it happens | navigation and neighbour events |
//! | robot -> world | [`ToWorld::Radio`] | relay mode, per MRBP datagram | broadcast or recipient id, the datagram |
//! | world -> robot | [`ToRobot::Deliver`] | relay mode, when the radio delivers | sender id, the datagram |
//! | world -> robot | [`ToRobot::Shutdown`] | end of the run | the control token, if the launcher gave one |
//!
//! No datagram orders a kill: the world decides the faults itself, by the simulator's rule,
//! and says so on its standard output (`WorldLine::Killed`, [`crate::progress`]) for the
//! launcher, which then kills the process. The one control message, the shutdown, carries
//! the [`ControlToken`] the launcher hands its children; a robot given a token refuses a
//! shutdown without it.
//!
//! A datagram that does not decode exactly is dropped and counted by its receiver
//! ([`DecodeError`]); nothing a peer sends can make either side panic.

mod codec;
mod control;
mod link;
mod message;

pub use codec::{decode, encode, DecodeError, Seal, HEADER_LEN, MAGIC, MAX_DATAGRAM, VERSION};
pub use control::{ControlToken, TokenError, CONTROL_TOKEN_ENV};
pub use link::{Link, Rejections, WorldMessage};
pub use message::{NetEvent, RobotStatus, Scan, ToRobot, ToWorld, MAX_BEAMS};
