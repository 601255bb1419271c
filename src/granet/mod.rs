//! GraNet's graph machinery in plain Rust (the network itself comes in burn on top of it):
//! the scene graph's normalised adjacency and SIGN hop features, farthest point sampling,
//! top-k selection and row gathers, the cylinder crop of the grasp-pose head, and the
//! network's sizes. See `../shared/GRANET.md` for the network these serve.

pub mod config;
pub mod crop;
pub mod error;
pub mod graph;
pub mod modules;
pub mod sampling;
pub mod tensor;

pub use config::{CropConfig, GraNetConfig, WidthConfig};
pub use crop::{Crops, CylinderCrop, cylinder_crop};
pub use error::GranetError;
pub use graph::{Adjacency, Normalisation, hop_features, positions_matrix, propagate};
pub use sampling::{farthest_point_sample, gather_points, gather_rows, masked_farthest_point_sample, top_k};
