//! Pairwise Markov random fields: variables with their own cardinalities, unary factors and
//! pairwise factors, built once and then read by loopy BP ([`crate::loopy_bp`]) and exact
//! enumeration ([`crate::exact_marginals`]).

use std::collections::BTreeMap;

use thiserror::Error;

use crate::{KernelError, SparseKernel};

/// A model could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MrfError {
    /// A variable with no states cannot carry a distribution.
    #[error("variable {variable} has cardinality 0")]
    ZeroCardinality {
        /// The offending variable.
        variable: usize,
    },
    /// A factor names a variable the model does not have.
    #[error("variable {variable} does not exist (the model has {variables})")]
    NoSuchVariable {
        /// The offending variable.
        variable: usize,
        /// Number of variables of the model.
        variables: usize,
    },
    /// A pairwise factor joins a variable to itself.
    #[error("a pairwise factor joins variable {variable} to itself")]
    SelfLoop {
        /// The offending variable.
        variable: usize,
    },
    /// A factor table does not have one value per joint state of its scope.
    #[error("factor over {scope:?} has {found} values, expected {expected}")]
    TableSize {
        /// The variables of the factor.
        scope: Vec<usize>,
        /// Number of joint states of the scope.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// A factor value is NaN, infinite or negative.
    #[error("factor over {scope:?}: value {index} is {value}, not a finite non-negative number")]
    BadValue {
        /// The variables of the factor.
        scope: Vec<usize>,
        /// Index of the value in the table.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The joint states of a factor's scope overflow `usize`.
    #[error("factor over {scope:?} has more joint states than this machine can count")]
    TooManyStates {
        /// The variables of the factor.
        scope: Vec<usize>,
    },
    /// A pairwise kernel could not be stored.
    #[error(transparent)]
    Kernel(#[from] KernelError),
}

/// One pairwise factor `psi(x_a, x_b)` between two distinct variables `a < b`.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    /// The lower-numbered variable.
    pub a: usize,
    /// The higher-numbered variable.
    pub b: usize,
    /// `table[x_a * card(b) + x_b]`, scaled so that its largest value is one.
    table: Vec<f32>,
    /// Rows are states of `a`, columns states of `b`: the kernel of the message `a -> b`.
    forward: SparseKernel,
    /// Rows are states of `b`, columns states of `a`: the kernel of the message `b -> a`.
    backward: SparseKernel,
}

impl Edge {
    /// The factor value `psi(x_a, x_b)`.
    pub fn value(&self, x_a: usize, x_b: usize) -> f32 {
        let card_b = self.forward.columns();
        self.table[x_a * card_b + x_b]
    }

    /// The kernel of the message sent from `from` (one of `a`, `b`) to the other end.
    pub fn kernel_from(&self, from: usize) -> &SparseKernel {
        if from == self.a {
            &self.forward
        } else {
            &self.backward
        }
    }
}

/// A directed message slot of a model: the message from `from` to `to` over edge `edge`.
///
/// Message `2 e` runs `a -> b` along edge `e`, message `2 e + 1` runs `b -> a`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Directed {
    /// The sender.
    pub from: usize,
    /// The recipient.
    pub to: usize,
    /// Index of the edge in [`PairwiseMrf::edges`].
    pub edge: usize,
}

/// A checked pairwise Markov random field.
///
/// Factors over the same scope are multiplied together when the model is built, so the
/// factor graph has at most one edge per pair of variables (and is a tree exactly when the
/// model is). Every table is scaled so that its largest value is one; that changes no
/// marginal and keeps the `f32` arithmetic of BP inside its range.
#[derive(Debug, Clone, PartialEq)]
pub struct PairwiseMrf {
    cardinalities: Vec<usize>,
    unary: Vec<Vec<f32>>,
    edges: Vec<Edge>,
    /// For each variable, the indices of the directed messages it receives, ordered by edge.
    incoming: Vec<Vec<usize>>,
}

impl PairwiseMrf {
    /// Number of variables.
    pub fn variables(&self) -> usize {
        self.cardinalities.len()
    }

    /// Cardinality of every variable.
    pub fn cardinalities(&self) -> &[usize] {
        &self.cardinalities
    }

    /// The product of the unary factors of `variable` (all ones if it has none), scaled to
    /// a largest value of one.
    pub fn unary(&self, variable: usize) -> &[f32] {
        &self.unary[variable]
    }

    /// The pairwise factors, one per connected pair of variables.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// Number of directed message slots (twice the number of edges).
    pub fn messages(&self) -> usize {
        2 * self.edges.len()
    }

    /// Sender, recipient and edge of directed message `message`.
    pub fn directed(&self, message: usize) -> Directed {
        let edge = &self.edges[message / 2];
        let (from, to) = if message % 2 == 0 {
            (edge.a, edge.b)
        } else {
            (edge.b, edge.a)
        };
        Directed {
            from,
            to,
            edge: message / 2,
        }
    }

    /// The directed messages that `variable` receives, ordered by edge.
    pub fn incoming(&self, variable: usize) -> &[usize] {
        &self.incoming[variable]
    }

    /// The message running the other way along the same edge.
    pub fn reverse(message: usize) -> usize {
        message ^ 1
    }
}

/// Collects factors and checks them; [`build`](Self::build) gives the [`PairwiseMrf`].
#[derive(Debug, Clone)]
pub struct MrfBuilder {
    cardinalities: Vec<usize>,
    unary: Vec<Vec<f64>>,
    /// Pairwise tables keyed by `(a, b)` with `a < b`, laid out `x_a * card(b) + x_b`.
    /// A `BTreeMap` so that edges come out in a fixed order.
    pairwise: BTreeMap<(usize, usize), Vec<f64>>,
}

impl MrfBuilder {
    /// A model with the given variables and no factors yet.
    pub fn new(cardinalities: Vec<usize>) -> Result<Self, MrfError> {
        if let Some(variable) = cardinalities.iter().position(|&c| c == 0) {
            return Err(MrfError::ZeroCardinality { variable });
        }
        let unary = cardinalities.iter().map(|&c| vec![1.0; c]).collect();
        Ok(Self {
            cardinalities,
            unary,
            pairwise: BTreeMap::new(),
        })
    }

    /// Multiplies the unary factor `table[x]` into `variable`.
    pub fn add_unary(&mut self, variable: usize, table: &[f64]) -> Result<(), MrfError> {
        let card = self.cardinality(variable)?;
        check_table(&[variable], card, table)?;
        let table = scaled(table);
        for (u, &t) in self.unary[variable].iter_mut().zip(&table) {
            *u *= t;
        }
        Ok(())
    }

    /// Multiplies the pairwise factor `psi(x_first, x_second) = table[x_first * card(second)
    /// + x_second]` into the model (the last variable changes fastest, as in UAI files).
    pub fn add_pairwise(
        &mut self,
        first: usize,
        second: usize,
        table: &[f64],
    ) -> Result<(), MrfError> {
        let card_first = self.cardinality(first)?;
        let card_second = self.cardinality(second)?;
        if first == second {
            return Err(MrfError::SelfLoop { variable: first });
        }
        let joint = card_first
            .checked_mul(card_second)
            .ok_or(MrfError::TooManyStates {
                scope: vec![first, second],
            })?;
        check_table(&[first, second], joint, table)?;
        let table = scaled(table);
        let (a, b) = (first.min(second), first.max(second));
        let card_b = self.cardinalities[b];
        let stored = self
            .pairwise
            .entry((a, b))
            .or_insert_with(|| vec![1.0; joint]);
        for x_first in 0..card_first {
            for x_second in 0..card_second {
                let (x_a, x_b) = if first == a {
                    (x_first, x_second)
                } else {
                    (x_second, x_first)
                };
                stored[x_a * card_b + x_b] *= table[x_first * card_second + x_second];
            }
        }
        Ok(())
    }

    /// Checks the kernels and indexes the messages.
    pub fn build(self) -> Result<PairwiseMrf, MrfError> {
        let unary = self.unary.iter().map(|u| scale_to_f32(u)).collect();
        let mut edges = Vec::with_capacity(self.pairwise.len());
        let mut incoming = vec![Vec::new(); self.cardinalities.len()];
        for ((a, b), table) in self.pairwise {
            let table = scale_to_f32(&table);
            let (card_a, card_b) = (self.cardinalities[a], self.cardinalities[b]);
            let forward = kernel(&table, card_a, card_b, false)?;
            let backward = kernel(&table, card_a, card_b, true)?;
            let e = edges.len();
            incoming[b].push(2 * e);
            incoming[a].push(2 * e + 1);
            edges.push(Edge {
                a,
                b,
                table,
                forward,
                backward,
            });
        }
        Ok(PairwiseMrf {
            cardinalities: self.cardinalities,
            unary,
            edges,
            incoming,
        })
    }

    fn cardinality(&self, variable: usize) -> Result<usize, MrfError> {
        self.cardinalities
            .get(variable)
            .copied()
            .ok_or(MrfError::NoSuchVariable {
                variable,
                variables: self.cardinalities.len(),
            })
    }
}

/// The kernel of `table` (laid out `x_a * card_b + x_b`), transposed for messages `b -> a`.
fn kernel(
    table: &[f32],
    card_a: usize,
    card_b: usize,
    transposed: bool,
) -> Result<SparseKernel, KernelError> {
    if transposed {
        SparseKernel::from_rows(
            card_a,
            (0..card_b)
                .map(|x_b| (0..card_a).map(move |x_a| (x_a as u32, table[x_a * card_b + x_b]))),
        )
    } else {
        SparseKernel::from_rows(
            card_b,
            (0..card_a)
                .map(|x_a| (0..card_b).map(move |x_b| (x_b as u32, table[x_a * card_b + x_b]))),
        )
    }
}

fn check_table(scope: &[usize], expected: usize, table: &[f64]) -> Result<(), MrfError> {
    if table.len() != expected {
        return Err(MrfError::TableSize {
            scope: scope.to_vec(),
            expected,
            found: table.len(),
        });
    }
    if let Some((index, &value)) = table
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
    {
        return Err(MrfError::BadValue {
            scope: scope.to_vec(),
            index,
            value,
        });
    }
    Ok(())
}

/// Scales a checked table so its largest value is one (an all-zero table stays zero), so
/// that multiplying factors together cannot overflow.
fn scaled(table: &[f64]) -> Vec<f64> {
    let max = table.iter().copied().fold(0.0f64, f64::max);
    if max > 0.0 {
        table.iter().map(|&v| v / max).collect()
    } else {
        table.to_vec()
    }
}

/// Scales a non-negative table so its largest value is one and rounds it to `f32`.
/// An all-zero table stays zero.
fn scale_to_f32(table: &[f64]) -> Vec<f32> {
    let max = table.iter().copied().fold(0.0f64, f64::max);
    let inv = if max > 0.0 && max.is_finite() {
        1.0 / max
    } else {
        1.0
    };
    table.iter().map(|&v| (v * inv) as f32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors_over_the_same_pair_multiply_into_one_edge_whichever_the_order() {
        let mut b = MrfBuilder::new(vec![2, 3]).unwrap();
        b.add_pairwise(0, 1, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
            .unwrap();
        // The same factor given as (1, 0): table[x1 * 2 + x0].
        b.add_pairwise(1, 0, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0])
            .unwrap();
        let mrf = b.build().unwrap();
        assert_eq!(mrf.edges().len(), 1);
        let e = &mrf.edges()[0];
        // Squared values scaled by 36.
        assert!((e.value(1, 2) - 1.0).abs() < 1e-6);
        assert!((e.value(0, 1) - 4.0 / 36.0).abs() < 1e-6);
        assert_eq!(mrf.incoming(0), &[1]);
        assert_eq!(mrf.incoming(1), &[0]);
        assert_eq!(mrf.directed(1).from, 1);
    }

    #[test]
    fn a_table_of_the_wrong_size_names_its_scope() {
        let mut b = MrfBuilder::new(vec![2, 2]).unwrap();
        let err = b.add_pairwise(0, 1, &[1.0; 3]).unwrap_err();
        assert_eq!(
            err,
            MrfError::TableSize {
                scope: vec![0, 1],
                expected: 4,
                found: 3
            }
        );
        assert!(matches!(
            b.add_unary(2, &[1.0]),
            Err(MrfError::NoSuchVariable { variable: 2, .. })
        ));
        assert!(matches!(
            b.add_pairwise(1, 1, &[1.0; 4]),
            Err(MrfError::SelfLoop { variable: 1 })
        ));
    }

    #[test]
    fn huge_values_are_scaled_into_f32_range() {
        let mut b = MrfBuilder::new(vec![2]).unwrap();
        b.add_unary(0, &[1e300, 3e300]).unwrap();
        let mrf = b.build().unwrap();
        assert_eq!(mrf.unary(0), &[1.0 / 3.0, 1.0]);
    }
}
