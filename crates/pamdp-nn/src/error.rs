//! Errors of the network crate.

use thiserror::Error;

/// A tensor of the wrong size.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{what} has {got} values, expected {expected}")]
pub struct ShapeError {
    /// Which tensor.
    pub what: &'static str,
    /// The size its shape needs.
    pub expected: usize,
    /// The size it has.
    pub got: usize,
}
