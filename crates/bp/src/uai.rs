//! Reading MARKOV models in the format of the UAI inference competitions.
//!
//! ```text
//! MARKOV          the model type
//! 3               number of variables
//! 2 2 3           their cardinalities
//! 2               number of factors
//! 1 0             each factor's scope: its size, then its variables
//! 2 0 2
//!
//! 2               each factor's table, in scope order: its number of values,
//!  0.3 0.7        then the values, the last variable of the scope changing fastest
//! 6
//!  1 2 3
//!  4 5 6
//! ```
//!
//! Tokens are separated by any whitespace. Only unary and pairwise factors are supported
//! (and constant factors of empty scope, which change nothing). Every error names the line
//! it was found on; no input makes the reader panic or allocate much more than its own size.

use thiserror::Error;

use crate::{MrfBuilder, MrfError, PairwiseMrf};

/// The most states a single variable may have.
pub const MAX_CARDINALITY: usize = 1 << 20;
/// The most states all variables together may have (the memory of BP grows with it).
pub const MAX_TOTAL_STATES: usize = 1 << 24;

/// A UAI file could not be read: what was wrong and on which line (1-based).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("line {line}: {kind}")]
pub struct UaiError {
    /// The line of the offending token, or the last line when the file ended early.
    pub line: usize,
    /// What was wrong.
    pub kind: UaiErrorKind,
}

/// What was wrong with a UAI file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum UaiErrorKind {
    /// The file ended before the model did.
    #[error("the file ends where {expected} was expected")]
    UnexpectedEnd {
        /// What was expected.
        expected: &'static str,
    },
    /// A token is not what the format has in its place.
    #[error("expected {expected}, found {found:?}")]
    Expected {
        /// What was expected.
        expected: &'static str,
        /// The token found (cut to 40 characters).
        found: String,
    },
    /// The model is a Bayesian network or another type this reader does not support.
    #[error("model type {0:?} is not supported: only MARKOV models are")]
    UnsupportedType(String),
    /// A variable's cardinality is zero or too large.
    #[error("variable {variable} has cardinality {cardinality}, expected 1 to {MAX_CARDINALITY}")]
    BadCardinality {
        /// The variable.
        variable: usize,
        /// Its cardinality.
        cardinality: usize,
    },
    /// The variables have more states together than this reader accepts.
    #[error("the variables have more than {MAX_TOTAL_STATES} states in all")]
    TooManyStates,
    /// A scope names a variable the model does not have.
    #[error("factor {factor} names variable {variable}, but the model has {variables}")]
    NoSuchVariable {
        /// The factor (0-based, in file order).
        factor: usize,
        /// The variable named.
        variable: usize,
        /// Number of variables.
        variables: usize,
    },
    /// A factor over three or more variables.
    #[error(
        "factor {factor} has {arity} variables: only unary and pairwise factors are supported"
    )]
    HigherOrderFactor {
        /// The factor (0-based, in file order).
        factor: usize,
        /// Number of variables in its scope.
        arity: usize,
    },
    /// A scope names the same variable twice.
    #[error("factor {factor} names variable {variable} twice")]
    RepeatedVariable {
        /// The factor (0-based, in file order).
        factor: usize,
        /// The variable.
        variable: usize,
    },
    /// A table's value count does not match its scope.
    #[error("factor {factor} has a table of {found} values, expected {expected}")]
    TableSize {
        /// The factor (0-based, in file order).
        factor: usize,
        /// The joint states of its scope.
        expected: usize,
        /// The count the file gives.
        found: usize,
    },
    /// A table value is negative, infinite or NaN.
    #[error("factor {factor}: value {value} is not a finite non-negative number")]
    BadValue {
        /// The factor (0-based, in file order).
        factor: usize,
        /// The value.
        value: f64,
    },
    /// Something follows the last table.
    #[error("unexpected {0:?} after the last table")]
    TrailingData(String),
    /// The factors do not make a model.
    #[error(transparent)]
    Model(#[from] MrfError),
}

/// Reads a MARKOV model with unary and pairwise factors.
pub fn parse_uai(text: &str) -> Result<PairwiseMrf, UaiError> {
    let mut tokens = Tokens::new(text);
    let (kind, line) = tokens.next("the model type MARKOV")?;
    if !kind.eq_ignore_ascii_case("MARKOV") {
        let kind_err = if kind.eq_ignore_ascii_case("BAYES") {
            UaiErrorKind::UnsupportedType(kind.to_owned())
        } else {
            expected("the model type MARKOV", kind)
        };
        return Err(UaiError {
            line,
            kind: kind_err,
        });
    }
    let (variables, _) = tokens.count("the number of variables")?;
    let cardinalities = read_cardinalities(&mut tokens, variables)?;
    let (factors, _) = tokens.count("the number of factors")?;
    let mut scopes: Vec<(Vec<usize>, usize)> = Vec::new();
    for factor in 0..factors {
        scopes.push(read_scope(&mut tokens, factor, &cardinalities)?);
    }
    let mut builder = MrfBuilder::new(cardinalities.clone()).map_err(|e| UaiError {
        line,
        kind: e.into(),
    })?;
    for (factor, (scope, _)) in scopes.iter().enumerate() {
        let (table, line) = read_table(&mut tokens, factor, scope, &cardinalities)?;
        let added = match scope[..] {
            [] => Ok(()),
            [v] => builder.add_unary(v, &table),
            [a, b] => builder.add_pairwise(a, b, &table),
            // read_scope refuses larger scopes.
            _ => Ok(()),
        };
        added.map_err(|e| UaiError {
            line,
            kind: e.into(),
        })?;
    }
    if let Some((token, line)) = tokens.peek() {
        return Err(UaiError {
            line,
            kind: UaiErrorKind::TrailingData(cut(token)),
        });
    }
    builder.build().map_err(|e| UaiError {
        line: tokens.last_line,
        kind: e.into(),
    })
}

fn read_cardinalities(tokens: &mut Tokens<'_>, variables: usize) -> Result<Vec<usize>, UaiError> {
    let mut cardinalities = Vec::new();
    let mut total = 0usize;
    for variable in 0..variables {
        let (cardinality, line) = tokens.count("a cardinality")?;
        if cardinality == 0 || cardinality > MAX_CARDINALITY {
            return Err(UaiError {
                line,
                kind: UaiErrorKind::BadCardinality {
                    variable,
                    cardinality,
                },
            });
        }
        total += cardinality;
        if total > MAX_TOTAL_STATES {
            return Err(UaiError {
                line,
                kind: UaiErrorKind::TooManyStates,
            });
        }
        cardinalities.push(cardinality);
    }
    Ok(cardinalities)
}

/// One scope and the line it starts on.
fn read_scope(
    tokens: &mut Tokens<'_>,
    factor: usize,
    cardinalities: &[usize],
) -> Result<(Vec<usize>, usize), UaiError> {
    let (arity, line) = tokens.count("the number of variables of a factor")?;
    if arity > 2 {
        return Err(UaiError {
            line,
            kind: UaiErrorKind::HigherOrderFactor { factor, arity },
        });
    }
    let mut scope = Vec::with_capacity(arity);
    for _ in 0..arity {
        let (variable, line) = tokens.count("a variable of a factor's scope")?;
        let kind = if variable >= cardinalities.len() {
            UaiErrorKind::NoSuchVariable {
                factor,
                variable,
                variables: cardinalities.len(),
            }
        } else if scope.contains(&variable) {
            UaiErrorKind::RepeatedVariable { factor, variable }
        } else {
            scope.push(variable);
            continue;
        };
        return Err(UaiError { line, kind });
    }
    Ok((scope, line))
}

/// One function table and the line of its value count.
fn read_table(
    tokens: &mut Tokens<'_>,
    factor: usize,
    scope: &[usize],
    cardinalities: &[usize],
) -> Result<(Vec<f64>, usize), UaiError> {
    // Both cardinalities are at most 2^20, so the product fits a u64 and any usize >= 64 bit;
    // on a smaller machine the check below still refuses it.
    let joint = scope
        .iter()
        .try_fold(1usize, |acc, &v| acc.checked_mul(cardinalities[v]));
    let (found, line) = tokens.count("the number of values of a table")?;
    if Some(found) != joint {
        return Err(UaiError {
            line,
            kind: UaiErrorKind::TableSize {
                factor,
                expected: joint.unwrap_or(usize::MAX),
                found,
            },
        });
    }
    let mut table = Vec::new();
    for _ in 0..found {
        let (token, line) = tokens.next("a table value")?;
        let value: f64 = token.parse().map_err(|_| UaiError {
            line,
            kind: expected("a table value", token),
        })?;
        if !(value.is_finite() && value >= 0.0) {
            return Err(UaiError {
                line,
                kind: UaiErrorKind::BadValue { factor, value },
            });
        }
        table.push(value);
    }
    Ok((table, line))
}

fn expected(what: &'static str, token: &str) -> UaiErrorKind {
    UaiErrorKind::Expected {
        expected: what,
        found: cut(token),
    }
}

fn cut(token: &str) -> String {
    token.chars().take(40).collect()
}

/// Whitespace-separated tokens with their 1-based line numbers.
struct Tokens<'a> {
    tokens: std::iter::Peekable<std::vec::IntoIter<(&'a str, usize)>>,
    last_line: usize,
}

impl<'a> Tokens<'a> {
    fn new(text: &'a str) -> Self {
        let tokens: Vec<(&str, usize)> = text
            .lines()
            .enumerate()
            .flat_map(|(i, l)| l.split_whitespace().map(move |t| (t, i + 1)))
            .collect();
        Self {
            tokens: tokens.into_iter().peekable(),
            last_line: text.lines().count().max(1),
        }
    }

    fn peek(&mut self) -> Option<(&'a str, usize)> {
        self.tokens.peek().copied()
    }

    fn next(&mut self, expected: &'static str) -> Result<(&'a str, usize), UaiError> {
        self.tokens.next().ok_or(UaiError {
            line: self.last_line,
            kind: UaiErrorKind::UnexpectedEnd { expected },
        })
    }

    fn count(&mut self, what: &'static str) -> Result<(usize, usize), UaiError> {
        let (token, line) = self.next(what)?;
        let n = token.parse().map_err(|_| UaiError {
            line,
            kind: expected(what, token),
        })?;
        Ok((n, line))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "MARKOV\n3\n2 2 3\n3\n1 0\n2 0 1\n2 1 2\n\n2\n 0.436 0.564\n\n4\n 0.128 0.872\n 0.920 0.080\n\n6\n 0.210 0.333 0.457\n 0.811 0.000 0.189\n";

    #[test]
    fn the_small_example_reads_into_two_edges() {
        let mrf = parse_uai(SMALL).unwrap();
        assert_eq!(mrf.cardinalities(), &[2, 2, 3]);
        assert_eq!(mrf.edges().len(), 2);
        let e = &mrf.edges()[1];
        assert_eq!((e.a, e.b), (1, 2));
        assert!(
            (e.value(1, 0) - 1.0).abs() < 1e-6,
            "0.811 is the largest value"
        );
        assert_eq!(e.value(1, 1), 0.0);
    }

    #[test]
    fn a_triple_factor_is_refused_by_number_and_line() {
        let text = "MARKOV\n3\n2 2 2\n2\n1 0\n3 0 1 2\n2\n1 1\n8\n1 1 1 1 1 1 1 1\n";
        let err = parse_uai(text).unwrap_err();
        assert_eq!(err.line, 6);
        assert_eq!(
            err.kind,
            UaiErrorKind::HigherOrderFactor {
                factor: 1,
                arity: 3
            }
        );
        assert!(err.to_string().contains("factor 1 has 3 variables"));
    }

    #[test]
    fn a_short_table_names_the_line_of_its_count() {
        let text = SMALL.replace("\n4\n", "\n3\n");
        let err = parse_uai(&text).unwrap_err();
        assert_eq!(err.line, 12);
        assert!(matches!(
            err.kind,
            UaiErrorKind::TableSize {
                factor: 1,
                expected: 4,
                found: 3
            }
        ));
    }

    #[test]
    fn a_bad_number_and_an_early_end_name_their_lines() {
        let err = parse_uai(&SMALL.replace("0.920", "0.9x")).unwrap_err();
        assert_eq!(err.line, 14);
        let err = parse_uai("MARKOV\n2\n2").unwrap_err();
        assert_eq!(
            err,
            UaiError {
                line: 3,
                kind: UaiErrorKind::UnexpectedEnd {
                    expected: "a cardinality"
                }
            }
        );
        let err = parse_uai("BAYES\n1\n2\n0\n").unwrap_err();
        assert_eq!(err.kind, UaiErrorKind::UnsupportedType("BAYES".into()));
        let err = parse_uai(&format!("{SMALL}\n7")).unwrap_err();
        assert_eq!(err.kind, UaiErrorKind::TrailingData("7".into()));
    }

    #[test]
    fn a_huge_variable_count_fails_without_allocating_it() {
        let err = parse_uai("MARKOV 18446744073709551615 2 2").unwrap_err();
        assert!(matches!(err.kind, UaiErrorKind::UnexpectedEnd { .. }));
        let err = parse_uai("MARKOV 2 1048577 2 0").unwrap_err();
        assert!(matches!(
            err.kind,
            UaiErrorKind::BadCardinality { variable: 0, .. }
        ));
    }
}
