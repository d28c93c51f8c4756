//! The control token: a secret the launcher draws for one run and hands its children (the
//! world and every robot) in the environment, never on a command line, where any local user
//! could read it. A robot that has one obeys a shutdown only when it carries the token.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The environment variable that carries the token, as 32 hex digits.
pub const CONTROL_TOKEN_ENV: &str = "MRBP_CONTROL_TOKEN";

/// 16 secret bytes that authorise control messages.
#[derive(Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ControlToken(pub [u8; 16]);

/// A token that cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{CONTROL_TOKEN_ENV} must be 32 hex digits, it holds {len} characters")]
pub struct TokenError {
    /// Characters found.
    pub len: usize,
}

impl ControlToken {
    /// The token as 32 hex digits.
    pub fn to_hex(&self) -> String {
        self.0.iter().map(|b| format!("{b:02x}")).collect()
    }

    /// Reads 32 hex digits (surrounding whitespace allowed).
    pub fn from_hex(text: &str) -> Result<Self, TokenError> {
        let text = text.trim();
        let error = TokenError { len: text.len() };
        if text.len() != 32 || !text.is_ascii() {
            return Err(error);
        }
        let mut bytes = [0u8; 16];
        for (k, b) in bytes.iter_mut().enumerate() {
            *b = u8::from_str_radix(&text[2 * k..2 * k + 2], 16).map_err(|_| error.clone())?;
        }
        Ok(Self(bytes))
    }

    /// The token in [`CONTROL_TOKEN_ENV`], `None` when it is not set.
    pub fn from_env() -> Result<Option<Self>, TokenError> {
        match std::env::var(CONTROL_TOKEN_ENV) {
            Ok(text) => Self::from_hex(&text).map(Some),
            Err(_) => Ok(None),
        }
    }

    /// Whether `other` is this token, compared in constant time.
    pub fn matches(&self, other: &ControlToken) -> bool {
        self.0
            .iter()
            .zip(other.0)
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            == 0
    }
}

impl std::fmt::Debug for ControlToken {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // A secret: never printed in a log.
        f.write_str("ControlToken(..)")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_round_trips_through_hex_and_bad_text_is_named() {
        let t = ControlToken([0xA1; 16]);
        assert_eq!(ControlToken::from_hex(&t.to_hex()), Ok(t));
        assert!(t.matches(&t) && !t.matches(&ControlToken([0xA0; 16])));
        assert_eq!(ControlToken::from_hex("abc"), Err(TokenError { len: 3 }));
        assert!(ControlToken::from_hex(&"zz".repeat(16)).is_err());
        assert!(ControlToken::from_hex(&"é".repeat(16)).is_err());
        assert_eq!(format!("{t:?}"), "ControlToken(..)");
    }
}
