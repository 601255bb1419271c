//! The pictures the pick loop asks for — the cloud with the chosen grasp, a planned
//! trajectory's plot — as a port: the viz layer draws them (`render::CellPictures`), a run
//! that wants none passes [`NoPictures`].

use std::path::Path;

use crate::geometry::PointCloud;
use crate::grasp::Grasp;
use crate::robot::timing::TimedTrajectory;

/// Why a picture was not drawn (the drawing layer's own error).
pub type PictureError = Box<dyn std::error::Error + Send + Sync>;

/// Draws the pick loop's pictures.
pub trait Pictures {
    /// The cloud in a top and an oblique view with `grasps` over it, `size` pixels, as PNG.
    fn grasps(&self, path: &Path, cloud: &PointCloud, grasps: &[Grasp], size: [u32; 2]) -> Result<(), PictureError>;
    /// Positions and velocities of the joints over time, as PNG.
    fn trajectory(&self, path: &Path, trajectory: &TimedTrajectory) -> Result<(), PictureError>;
}

/// Draws nothing and succeeds.
pub struct NoPictures;

impl Pictures for NoPictures {
    fn grasps(&self, _: &Path, _: &PointCloud, _: &[Grasp], _: [u32; 2]) -> Result<(), PictureError> {
        Ok(())
    }

    fn trajectory(&self, _: &Path, _: &TimedTrajectory) -> Result<(), PictureError> {
        Ok(())
    }
}
