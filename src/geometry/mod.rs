//! Geometry shared by every module: poses, point clouds, triangle meshes, PLY files.

pub mod camera;
pub mod cloud;
pub mod mesh;
pub mod ply;
pub mod sampling;
pub mod pose;
pub mod shapes;

pub use camera::CameraIntrinsics;
pub use cloud::{BACKGROUND, PointCloud};
pub use mesh::TriMesh;
pub use pose::PoseSpec;
