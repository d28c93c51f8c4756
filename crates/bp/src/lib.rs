//! # mrbp-bp: the inference core of Multi-Robot Belief Propagation
//!
//! Pure mathematics, no I/O but UAI text: normalised [`Distribution`]s over a finite state
//! set, sparse compatibility kernels ([`SparseKernel`], compressed rows, never dense, the
//! reference; [`CompactKernel`], four bytes per nonzero, within a tested bound of it; both
//! [`Compatibility`]), the sum-product [`belief`] (paper Eq. 1) and [`advice`] message
//! (Eq. 2) with the [`cavity`] product computed directly, and the [`AllocationModel`] trait
//! through which a robot node sees an allocation problem.
//!
//! The same message functions drive loopy BP on pairwise Markov random fields
//! ([`PairwiseMrf`], built with [`MrfBuilder`] or read from a UAI MARKOV file with
//! [`parse_uai`]): [`loopy_bp`] runs the flooding or the residual [`Schedule`] with damping,
//! [`exact_marginals`] enumerates small models for comparison, and [`write_mar`] writes the
//! marginals in the UAI MAR format.
//!
//! ```
//! use mrbp_bp::{advice, belief, cavity, Distribution, SparseKernel};
//!
//! // Three states; psi recommends the state to the right of the sender's own.
//! let psi = SparseKernel::from_rows(3, vec![vec![(1, 1.0)], vec![(2, 1.0)], vec![(2, 1.0)]])?;
//! let phi = [1.0, 0.1, 0.1];                    // the sender prefers state 0
//! let h = cavity(&phi, std::iter::empty::<&Distribution>(), 0);
//! let (m, _) = advice(&h, &psi, None);           // so it advises state 1
//! assert_eq!(m.argmax(), 1);
//! let (b, _) = belief(&[1.0, 1.0, 1.0], [&m], None);
//! assert_eq!(b.argmax(), 1);
//! # Ok::<(), mrbp_bp::KernelError>(())
//! ```
//!
//! A two-variable model from a UAI file, solved by loopy BP and checked by enumeration:
//!
//! ```
//! use mrbp_bp::{exact_marginals, loopy_bp, parse_uai, write_mar, LoopyOptions, EXACT_STATE_LIMIT};
//!
//! let mrf = parse_uai("MARKOV\n2\n2 2\n2\n1 0\n2 0 1\n2 0.2 0.8\n4 0.9 0.1 0.1 0.9\n")?;
//! let bp = loopy_bp(&mrf, &LoopyOptions::default())?;
//! let exact = exact_marginals(&mrf, EXACT_STATE_LIMIT)?;
//! assert!(bp.converged);
//! assert!((bp.marginals[1].get(1) - exact[1].get(1)).abs() < 1e-6);
//! assert!(write_mar(&bp.marginals).starts_with("MAR\n2 2 "));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod compact_kernel;
mod compatibility;
mod distribution;
mod exact;
mod kernel;
mod loopy;
mod mar;
mod message;
mod model;
mod mrf;
mod queue;
mod uai;

pub use compact_kernel::CompactKernel;
pub use compatibility::Compatibility;
pub use distribution::{
    combine_largest, largest, normalise_in_place, Distribution, DistributionError, Normalisation,
};
pub use exact::{exact_marginals, ExactError, EXACT_STATE_LIMIT};
pub use kernel::{KernelError, SparseKernel};
pub use loopy::{loopy_bp, LoopyOptions, LoopyOptionsError, LoopyOutcome, Schedule};
pub use mar::{parse_mar, write_mar, MarError};
pub use message::{advice, advice_by, belief, cavity, multiply_rescaled, Inference};
pub use model::AllocationModel;
pub use mrf::{Directed, Edge, MrfBuilder, MrfError, PairwiseMrf};
pub use uai::{parse_uai, UaiError, UaiErrorKind, MAX_CARDINALITY, MAX_TOTAL_STATES};
