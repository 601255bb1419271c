//! Geometry shared by every module: poses, point clouds, triangle meshes, PLY files.

pub mod camera;
pub mod cloud;
pub mod convert;
pub mod knn;
pub mod mesh;
pub mod normals;
pub mod ply;
pub mod pose;
pub mod sampling;
pub mod shapes;

pub use camera::CameraIntrinsics;
pub use cloud::{BACKGROUND, PointCloud};
pub use mesh::TriMesh;
pub use pose::PoseSpec;
