//! Datagram authentication: HMAC-SHA256 under the team key, truncated to 16 bytes.
//!
//! The tag covers the header and the payload and is appended after them. A receiver with a
//! key verifies it in constant time before it looks at any other byte.

use hmac::{Hmac, Mac};
use sha2::Sha256;

/// Bytes of the truncated tag.
pub const TAG_LEN: usize = 16;

/// A shared secret of the team. Datagrams are tagged and checked under it.
#[derive(Clone, PartialEq, Eq)]
pub struct TeamKey([u8; 32]);

impl TeamKey {
    /// Wraps 32 secret bytes.
    pub fn new(bytes: [u8; 32]) -> Self {
        Self(bytes)
    }

    /// The tag of `message`.
    pub fn tag(&self, message: &[u8]) -> [u8; TAG_LEN] {
        let full = self.mac(message).finalize().into_bytes();
        let mut tag = [0u8; TAG_LEN];
        tag.copy_from_slice(&full[..TAG_LEN]);
        tag
    }

    /// Whether `tag` is the tag of `message`, compared in constant time.
    pub fn verify(&self, message: &[u8], tag: &[u8]) -> bool {
        self.mac(message).verify_truncated_left(tag).is_ok() && tag.len() == TAG_LEN
    }

    fn mac(&self, message: &[u8]) -> Hmac<Sha256> {
        // HMAC takes keys of any length, so a 32-byte key is always accepted.
        let mut mac = <Hmac<Sha256> as Mac>::new_from_slice(&self.0)
            .expect("HMAC accepts a key of any length");
        mac.update(message);
        mac
    }
}

impl std::fmt::Debug for TeamKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("TeamKey(..)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tag_verifies_and_a_flipped_bit_does_not() {
        let key = TeamKey::new([7; 32]);
        let mut tag = key.tag(b"hello");
        assert!(key.verify(b"hello", &tag));
        tag[15] ^= 1;
        assert!(!key.verify(b"hello", &tag));
        assert!(!TeamKey::new([8; 32]).verify(b"hello", &key.tag(b"hello")));
    }

    #[test]
    fn a_short_tag_is_not_accepted() {
        let key = TeamKey::new([7; 32]);
        let tag = key.tag(b"hello");
        assert!(!key.verify(b"hello", &tag[..4]));
    }
}
