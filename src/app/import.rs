//! `binpick assets robot`: the robot description, built from its package. (`binpick assets
//! import` still takes `assets::import::ImportOptions`, whose clap derive moves here once
//! that file's split into a folder has landed.)

use std::path::PathBuf;

/// Command-line options of `binpick assets robot`.
#[derive(Debug, Clone, clap::Args)]
pub struct RobotArgs {
    /// The package's URDF (expanded from xacro: xacro is not run here).
    #[arg(long)]
    pub urdf: PathBuf,
    /// `NAME=DIR`: the folder that `package://NAME/` stands for (repeatable).
    #[arg(long = "package", value_parser = parse_package, required = true)]
    pub packages: Vec<(String, PathBuf)>,
    /// Output folder: `<out>/<name>` and `<out>/collision/<link>.ply`.
    #[arg(long)]
    pub out: PathBuf,
    /// File name of the written URDF.
    #[arg(long, default_value = "ur5.urdf")]
    pub name: String,
    /// Convex pieces per collision mesh at most.
    #[arg(long, default_value_t = 8)]
    pub max_pieces: u32,
    /// VHACD voxels along a mesh's longest side.
    #[arg(long, default_value_t = 64)]
    pub resolution: u32,
    /// Hulls with more vertices are simplified to about this many before the pieces are
    /// grown back over every mesh vertex.
    #[arg(long, default_value_t = 64)]
    pub max_hull_vertices: usize,
    /// Source label for the URDF's header comment.
    #[arg(long, default_value = "example-robot-data 6.0.0")]
    pub source: String,
}

impl From<RobotArgs> for crate::robot::description::RobotImportOptions {
    fn from(a: RobotArgs) -> Self {
        Self {
            urdf: a.urdf,
            packages: a.packages,
            out: a.out,
            name: a.name,
            max_pieces: a.max_pieces,
            resolution: a.resolution,
            max_hull_vertices: a.max_hull_vertices,
            source: a.source,
        }
    }
}

/// `--package NAME=DIR`.
fn parse_package(arg: &str) -> Result<(String, PathBuf), PackageArgError> {
    match arg.split_once('=') {
        Some((name, dir)) if !name.is_empty() && !dir.is_empty() => Ok((name.into(), dir.into())),
        _ => Err(PackageArgError(arg.into())),
    }
}

/// A `--package` that is not `NAME=DIR`.
#[derive(Debug, thiserror::Error)]
#[error("`{0}` is not NAME=DIR")]
pub struct PackageArgError(String);
