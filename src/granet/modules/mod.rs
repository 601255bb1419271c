//! GraNet's burn modules (docs/granet.md), each a `Module` with its `Config`, sized by
//! `GraNetConfig`; they run on one graph at a time (`[nodes, channels]` features; the
//! network runs a batch scene by scene).

pub mod dropout;
pub mod edge_conv;
pub mod gfe;
pub mod gpg;
pub mod mlp;
pub mod ops;
pub mod vps;

pub use edge_conv::{EdgeConv, EdgeConvConfig, ResidualEdgeConv, ResidualEdgeConvConfig};
pub use gfe::{Gfe, GfeConfig};
pub use gpg::{Gpg, GpgConfig, Operation};
pub use mlp::{Formulation, Mlp, MlpConfig, Norm};
pub use ops::{Ops, OpsConfig};
pub use vps::{Vps, VpsConfig};
