//! `GranetError`: bad input to the graph machinery (shapes, counts, non-finite values).

use crate::geometry::knn::KnnError;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GranetError {
    #[error(transparent)]
    Knn(#[from] KnnError),
    #[error("{what} is empty")]
    Empty { what: &'static str },
    #[error("{what}: {got} values do not form rows of {width} for {rows} rows")]
    Shape { what: &'static str, rows: usize, width: usize, got: usize },
    #[error("{what}: {count} asked of {len}")]
    TooMany { what: &'static str, count: usize, len: usize },
    #[error("{what}: index {index} is out of range for {len} rows")]
    IndexOutOfRange { what: &'static str, index: usize, len: usize },
    #[error("{what}: value {index} is not finite")]
    NonFinite { what: &'static str, index: usize },
    #[error("{what}: {reason}")]
    Invalid { what: &'static str, reason: String },
}
