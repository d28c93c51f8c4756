//! # mrbp-bp: the inference core of Multi-Robot Belief Propagation
//!
//! Pure mathematics, no I/O but UAI text: normalised [`Distribution`]s over a finite state
//! set, sparse compatibility kernels ([`SparseKernel`], compressed rows, never dense), the
//! sum-product [`belief`] (paper Eq. 1) and [`advice`] message (Eq. 2) with the [`cavity`]
//! product computed directly, and the [`AllocationModel`] trait through which a robot node
//! sees an allocation problem.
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

mod distribution;
mod kernel;
mod message;
mod model;

pub use distribution::{normalise_in_place, Distribution, DistributionError, Normalisation};
pub use kernel::{KernelError, SparseKernel};
pub use message::{advice, belief, cavity, multiply_rescaled};
pub use model::AllocationModel;
