//! `GranetError`: bad input to the graph machinery (shapes, counts, non-finite values).

use crate::geometry::knn::KnnError;

/// Why a GraNet computation refused its input; `what` names the argument or stage at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GranetError {
    /// Building a kNN graph failed.
    #[error(transparent)]
    Knn(#[from] KnnError),
    /// An input that needs at least one element has none.
    #[error("{what} is empty")]
    Empty {
        /// The empty input.
        what: &'static str,
    },
    /// A flat buffer's length is not `rows * width`.
    #[error("{what}: {got} values do not form rows of {width} for {rows} rows")]
    Shape {
        /// The misshapen input.
        what: &'static str,
        /// Rows expected.
        rows: usize,
        /// Values per row expected.
        width: usize,
        /// Values given.
        got: usize,
    },
    /// More elements were asked for than the input holds.
    #[error("{what}: {count} asked of {len}")]
    TooMany {
        /// The input asked of.
        what: &'static str,
        /// Elements asked for.
        count: usize,
        /// Elements available.
        len: usize,
    },
    /// A row index points past the end of its table.
    #[error("{what}: index {index} is out of range for {len} rows")]
    IndexOutOfRange {
        /// The indexed input.
        what: &'static str,
        /// The offending index.
        index: usize,
        /// Rows in the table.
        len: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what}: value {index} is not finite")]
    NonFinite {
        /// The input holding the value.
        what: &'static str,
        /// Index of the offending value (or point, where the input is points).
        index: usize,
    },
    /// The input breaks a rule not covered above (a bad config, mismatched sizes).
    #[error("{what}: {reason}")]
    Invalid {
        /// The input at fault.
        what: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}
