//! Marginals in the MAR format of the UAI inference competitions: a line `MAR`, then one
//! line with the number of variables followed, for each variable, by its cardinality and
//! its probabilities.
//!
//! ```text
//! MAR
//! 2 2 0.25 0.75 3 0.2 0.3 0.5
//! ```

use std::fmt::Write as _;

use thiserror::Error;

use crate::Distribution;

/// Formats marginals as MAR text (two lines, the second ending in a newline). Probabilities
/// are written in the shortest form that reads back to the same `f32`.
pub fn write_mar(marginals: &[Distribution]) -> String {
    let mut out = String::from("MAR\n");
    // Writing to a String cannot fail.
    let _ = write!(out, "{}", marginals.len());
    for m in marginals {
        let _ = write!(out, " {}", m.len());
        for p in m.as_slice() {
            let _ = write!(out, " {p}");
        }
    }
    out.push('\n');
    out
}

/// A MAR text could not be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MarError {
    /// The text does not start with `MAR`.
    #[error("expected the header MAR")]
    Header,
    /// The text ended early.
    #[error("the text ends where {0} was expected")]
    UnexpectedEnd(&'static str),
    /// A token is not a number of the right kind.
    #[error("expected {expected}, found {found:?}")]
    Expected {
        /// What was expected.
        expected: &'static str,
        /// The token found.
        found: String,
    },
    /// Something follows the last marginal.
    #[error("unexpected {0:?} after the last marginal")]
    TrailingData(String),
}

/// Reads MAR text back into one probability vector per variable (as written; not checked to
/// be normalised). A count larger than the text can hold fails with
/// [`MarError::UnexpectedEnd`] and allocates nothing large.
pub fn parse_mar(text: &str) -> Result<Vec<Vec<f64>>, MarError> {
    let mut tokens = text.split_whitespace();
    if tokens.next() != Some("MAR") {
        return Err(MarError::Header);
    }
    let variables = count(&mut tokens, "the number of variables")?;
    let mut marginals = Vec::new();
    for _ in 0..variables {
        let card = count(&mut tokens, "a cardinality")?;
        let mut p = Vec::new();
        for _ in 0..card {
            let token = tokens
                .next()
                .ok_or(MarError::UnexpectedEnd("a probability"))?;
            p.push(token.parse().map_err(|_| MarError::Expected {
                expected: "a probability",
                found: token.to_owned(),
            })?);
        }
        marginals.push(p);
    }
    match tokens.next() {
        Some(t) => Err(MarError::TrailingData(t.to_owned())),
        None => Ok(marginals),
    }
}

fn count<'a>(
    tokens: &mut impl Iterator<Item = &'a str>,
    what: &'static str,
) -> Result<usize, MarError> {
    let token = tokens.next().ok_or(MarError::UnexpectedEnd(what))?;
    token.parse().map_err(|_| MarError::Expected {
        expected: what,
        found: token.to_owned(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn two_marginals_are_written_on_one_line_after_the_header() {
        let a = Distribution::from_weights(vec![1.0, 3.0], None).unwrap().0;
        let b = Distribution::uniform(1);
        assert_eq!(write_mar(&[a, b]), "MAR\n2 2 0.25 0.75 1 1\n");
    }

    #[test]
    fn malformed_mar_is_refused() {
        assert_eq!(parse_mar("MPE\n1 1 1"), Err(MarError::Header));
        assert_eq!(
            parse_mar("MAR\n1 2 0.5"),
            Err(MarError::UnexpectedEnd("a probability"))
        );
        assert!(matches!(
            parse_mar("MAR\n1 1 1 9"),
            Err(MarError::TrailingData(_))
        ));
    }

    proptest! {
        /// Every written marginal reads back to the same f32 values.
        #[test]
        fn mar_round_trips(weights in proptest::collection::vec(
            proptest::collection::vec(0.0f32..10.0, 1..6), 0..8)) {
            let marginals: Vec<Distribution> = weights
                .into_iter()
                .map(|w| Distribution::from_weights(w, None).unwrap().0)
                .collect();
            let back = parse_mar(&write_mar(&marginals)).unwrap();
            prop_assert_eq!(back.len(), marginals.len());
            for (m, b) in marginals.iter().zip(&back) {
                let b32: Vec<f32> = b.iter().map(|&x| x as f32).collect();
                prop_assert_eq!(m.as_slice(), &b32[..]);
            }
        }
    }
}
