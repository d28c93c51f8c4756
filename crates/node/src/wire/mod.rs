//! The wire protocol: one datagram per message, never fragmented.
//!
//! [`encode`] and [`decode`] are pure functions of bytes; the stateful replay check
//! ([`ReplayWindow`]) is kept per sender by the node.

mod auth;
mod codec;
mod header;
mod pack;
mod replay;
mod select;
mod sparse;
mod varint;

pub use auth::{TeamKey, TAG_LEN};
pub use codec::{
    decode, encode, Ack, AdviceMessage, BeaconMessage, Datagram, DecodeError, EncodeError, Encoded,
    Message, Outgoing, Stamp, MAX_BUDGET,
};
pub use header::{Header, HeaderError, Kind, HEADER_LEN, MAGIC, VERSION};
pub use replay::{ReplayError, ReplayWindow, WINDOW};
pub use sparse::SparseError;
