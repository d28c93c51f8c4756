//! The team key file: 32 raw bytes, or 64 hexadecimal digits (surrounding whitespace allowed).

use std::path::{Path, PathBuf};

use thiserror::Error;

/// A key file that cannot be used.
#[derive(Debug, Error)]
pub enum KeyError {
    /// The file cannot be read.
    #[error("cannot read the key file {file}: {cause}")]
    Read {
        /// The file.
        file: PathBuf,
        /// Why.
        cause: std::io::Error,
    },
    /// Neither 32 bytes nor 64 hex digits.
    #[error("the key file {file} holds {len} bytes: a key is 32 raw bytes or 64 hex digits")]
    Length {
        /// The file.
        file: PathBuf,
        /// What it holds (after trimming, for text).
        len: usize,
    },
    /// 64 characters, not all hex digits.
    #[error("the key file {file} has a non-hex character at offset {offset}")]
    NotHex {
        /// The file.
        file: PathBuf,
        /// Where.
        offset: usize,
    },
}

/// Reads a team key from `path`.
pub fn read_team_key(path: &Path) -> Result<[u8; 32], KeyError> {
    let bytes = std::fs::read(path).map_err(|source| KeyError::Read {
        file: path.to_owned(),
        cause: source,
    })?;
    parse_team_key(&bytes).map_err(|e| match e {
        KeyProblem::Length(len) => KeyError::Length {
            file: path.to_owned(),
            len,
        },
        KeyProblem::NotHex(offset) => KeyError::NotHex {
            file: path.to_owned(),
            offset,
        },
    })
}

enum KeyProblem {
    Length(usize),
    NotHex(usize),
}

fn parse_team_key(bytes: &[u8]) -> Result<[u8; 32], KeyProblem> {
    if let Ok(raw) = <[u8; 32]>::try_from(bytes) {
        if !raw
            .iter()
            .all(|b| b.is_ascii_hexdigit() || b.is_ascii_whitespace())
        {
            return Ok(raw);
        }
    }
    let text = bytes.trim_ascii();
    if text.len() != 64 {
        return Err(KeyProblem::Length(text.len()));
    }
    let mut key = [0u8; 32];
    for (k, pair) in text.chunks_exact(2).enumerate() {
        let digit = |i: usize| {
            char::from(pair[i])
                .to_digit(16)
                .ok_or(KeyProblem::NotHex(2 * k + i))
        };
        key[k] = (digit(0)? * 16 + digit(1)?) as u8;
    }
    Ok(key)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_and_hex_keys_are_read_and_bad_ones_named() {
        let raw = [0xAB_u8; 32];
        assert!(matches!(parse_team_key(&raw), Ok(k) if k == raw));
        let hex = format!("{}\n", "ab".repeat(32));
        assert!(matches!(parse_team_key(hex.as_bytes()), Ok(k) if k == raw));
        assert!(matches!(parse_team_key(b"abc"), Err(KeyProblem::Length(3))));
        let bad = format!("zz{}", "ab".repeat(31));
        assert!(matches!(
            parse_team_key(bad.as_bytes()),
            Err(KeyProblem::NotHex(0))
        ));
    }
}
