//! GraNet's burn modules (GRANET.md), each a `Module` with its `Config`, sized by
//! `GraNetConfig`; they run on one graph at a time (`[nodes, channels]` features, a batch
//! of scenes being their disjoint union with offset kNN indices).

pub mod edge_conv;
pub mod gfe;
pub mod mlp;

pub use edge_conv::{EdgeConv, EdgeConvConfig, ResidualEdgeConv, ResidualEdgeConvConfig};
pub use gfe::{Gfe, GfeConfig};
pub use mlp::{Mlp, MlpConfig, Norm};
