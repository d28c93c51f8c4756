//! What advice needs of a compatibility kernel: its shape and the transposed product of
//! Eq. 2 (as a sum, or as a maximum for max-product), whatever its storage ([`crate::SparseKernel`], the f32 reference, or
//! [`crate::CompactKernel`], four bytes per nonzero).

/// A non-negative compatibility `psi(x_j, x_i)` that advice can be computed on.
pub trait Compatibility {
    /// States of the sender `x_j`.
    fn rows(&self) -> usize;

    /// States of the recipient `x_i`.
    fn columns(&self) -> usize;

    /// `out(x_i) += sum_{x_j} h(x_j) psi(x_j, x_i)`: the un-normalised sum of Eq. 2.
    ///
    /// # Panics
    /// If `h` does not have `rows()` entries or `out` does not have `columns()` entries.
    fn accumulate_transposed(&self, h: &[f32], out: &mut [f32]);

    /// `out(x_i) = max(out(x_i), max_{x_j} h(x_j) psi(x_j, x_i))`: the max-product form of
    /// Eq. 2 (the same message with the sum over the sender's states replaced by a maximum).
    ///
    /// # Panics
    /// If `h` does not have `rows()` entries or `out` does not have `columns()` entries.
    fn maximise_transposed(&self, h: &[f32], out: &mut [f32]);
}
