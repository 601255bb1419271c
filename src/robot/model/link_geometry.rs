//! Link geometry: each URDF collision element (primitive or mesh) as convex point pieces in the link frame.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};

use super::ModelError;
use super::urdf::pose_from;
use crate::assets::meshio::MeshFileError;
use crate::geometry::ply::{self, PlyError};

/// What is wrong with one collision element of a URDF link.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionDefect {
    /// The element's origin has a NaN or infinite value.
    #[error("origin xyz {xyz:?} rpy {rpy:?} is not finite")]
    NonFiniteOrigin {
        /// Translation, metres.
        xyz: [f64; 3],
        /// Roll, pitch, yaw, rad.
        rpy: [f64; 3],
    },
    /// A primitive's size is zero, negative or not finite.
    #[error("{what} {value} is not positive")]
    NotPositive {
        /// Which dimension, e.g. `cylinder radius`.
        what: &'static str,
        /// The value given, metres.
        value: f64,
    },
    /// A mesh is named by a URI (`package://`), which is not resolved here.
    #[error("mesh `{filename}`: URIs are not resolved; give a path relative to the URDF (see `binpick assets robot`)")]
    Uri {
        /// The filename as the URDF writes it.
        filename: String,
    },
    /// A PLY collision mesh could not be read.
    #[error(transparent)]
    Ply(#[from] PlyError),
    /// An STL or OBJ collision mesh could not be read.
    #[error(transparent)]
    MeshFile(#[from] MeshFileError),
    /// A mesh's scale has a zero or non-finite factor.
    #[error("mesh `{filename}`: scale {scale:?} is degenerate")]
    DegenerateScale {
        /// The filename as the URDF writes it.
        filename: String,
        /// The scale per axis.
        scale: [f64; 3],
    },
    /// A mesh file holds no vertices.
    #[error("mesh `{file}` has no vertices")]
    NoVertices {
        /// The mesh file.
        file: PathBuf,
    },
    /// A convex piece has fewer than 4 points, or non-finite ones: it spans no volume.
    #[error("a convex piece has {points} points or non-finite ones (need 4 or more)")]
    BadPiece {
        /// Points of the piece.
        points: usize,
    },
}

/// Collision pieces of one link in the link frame.
pub(super) fn link_pieces(
    link: &urdf_rs::Link,
    base_dir: &Path,
    path: &Path,
) -> Result<Vec<Vec<Point3<f32>>>, ModelError> {
    let mut pieces = Vec::new();
    for (index, c) in link.collision.iter().enumerate() {
        let fail = |defect: CollisionDefect| ModelError::Collision {
            path: path.into(),
            link: link.name.clone(),
            index,
            defect,
        };
        let (xyz, rpy) = (&c.origin.xyz.0, &c.origin.rpy.0);
        if !xyz.iter().chain(rpy).all(|v| v.is_finite()) {
            return Err(fail(CollisionDefect::NonFiniteOrigin { xyz: *xyz, rpy: *rpy }));
        }
        let origin = pose_from(xyz, rpy);
        let local = geometry_pieces(&c.geometry, base_dir).map_err(fail)?;
        for piece in local {
            if piece.len() < 4 || !piece.iter().all(|p| p.coords.iter().all(|v| v.is_finite())) {
                return Err(fail(CollisionDefect::BadPiece { points: piece.len() }));
            }
            pieces.push(piece.iter().map(|p| (origin * p).cast::<f32>()).collect());
        }
    }
    Ok(pieces)
}

/// Pieces of one collision geometry in its own frame: a PLY's `piece` groups (one piece
/// without them), the whole of an STL/OBJ mesh, or hull points of a primitive.
fn geometry_pieces(geometry: &urdf_rs::Geometry, base_dir: &Path) -> Result<Vec<Vec<Point3<f64>>>, CollisionDefect> {
    use urdf_rs::Geometry::{Box, Capsule, Cylinder, Mesh, Sphere};
    let positive = |what: &'static str, value: f64| {
        if value > 0.0 && value.is_finite() { Ok(value) } else { Err(CollisionDefect::NotPositive { what, value }) }
    };
    Ok(vec![match geometry {
        Box { size } => {
            let [x, y, z] = size.0.map(|s| positive("box size", s).map(|s| s / 2.0));
            let (x, y, z) = (x?, y?, z?);
            (0..8).map(|i| Point3::new([-x, x][i & 1], [-y, y][i >> 1 & 1], [-z, z][i >> 2])).collect()
        }
        Sphere { radius } => sphere_points(positive("sphere radius", *radius)?, 0.0),
        Cylinder { radius, length } => {
            let (r, h) = (positive("cylinder radius", *radius)?, positive("cylinder length", *length)? / 2.0);
            ring(r).flat_map(|(x, y)| [Point3::new(x, y, -h), Point3::new(x, y, h)]).collect()
        }
        Capsule { radius, length } => {
            sphere_points(positive("capsule radius", *radius)?, positive("capsule length", *length)? / 2.0)
        }
        Mesh { filename, scale } => return mesh_pieces(filename, scale.as_ref().map(|s| s.0), base_dir),
    }])
}

/// Polygon sides of primitive approximations.
const SIDES: usize = 16;

/// A circle of `SIDES` points whose polygon contains the circle of radius `r`.
fn ring(r: f64) -> impl Iterator<Item = (f64, f64)> {
    let r = r / (std::f64::consts::PI / SIDES as f64).cos();
    (0..SIDES).map(move |i| {
        let a = i as f64 * std::f64::consts::TAU / SIDES as f64;
        (r * a.cos(), r * a.sin())
    })
}

/// Latitude rings of a sphere of radius `r`, the upper half lifted by `+h` and the lower by
/// `-h` (a capsule; a sphere for `h = 0`), scaled out so the hull contains the shape.
fn sphere_points(r: f64, h: f64) -> Vec<Point3<f64>> {
    let step = std::f64::consts::PI / (SIDES / 2) as f64;
    let r = r / (step / 2.0).cos();
    let mut points = Vec::new();
    for i in 0..=SIDES / 2 {
        let polar = i as f64 * step - std::f64::consts::FRAC_PI_2;
        let z = r * polar.sin();
        let lift = if z > 0.0 { h } else { -h };
        let lifts: &[f64] = if i == SIDES / 4 { &[h, -h] } else { &[lift] };
        for &dz in lifts {
            points.extend(ring(r * polar.cos()).map(|(x, y)| Point3::new(x, y, z + dz)));
        }
    }
    points
}

/// Pieces of a mesh file, relative to the URDF's folder, scaled per axis.
fn mesh_pieces(
    filename: &str,
    scale: Option<[f64; 3]>,
    base_dir: &Path,
) -> Result<Vec<Vec<Point3<f64>>>, CollisionDefect> {
    if filename.contains("://") {
        return Err(CollisionDefect::Uri { filename: filename.into() });
    }
    let file = base_dir.join(filename);
    let extension = file.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let (vertices, piece_of) = if extension == "ply" {
        let (mesh, pieces) = ply::read_mesh(&file)?;
        (mesh.vertices, pieces)
    } else {
        let source = crate::assets::meshio::read(&file, 1.0)?;
        (source.mesh.vertices, None)
    };
    let scale = Vector3::from(scale.unwrap_or([1.0; 3]));
    if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        return Err(CollisionDefect::DegenerateScale { filename: filename.into(), scale: scale.into() });
    }
    let count = piece_of.as_ref().and_then(|p| p.iter().max()).map_or(1, |&m| m as usize + 1);
    let mut pieces = vec![Vec::new(); count];
    for (i, v) in vertices.iter().enumerate() {
        let piece = piece_of.as_ref().map_or(0, |p| p[i] as usize);
        pieces[piece].push(Point3::from(v.coords.cast::<f64>().component_mul(&scale)));
    }
    pieces.retain(|p| !p.is_empty());
    if pieces.is_empty() {
        return Err(CollisionDefect::NoVertices { file });
    }
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_give_hull_points_that_contain_the_shape() {
        let dir = Path::new(".");
        let pieces = |g| geometry_pieces(&g, dir).unwrap().remove(0);
        let cube = pieces(urdf_rs::Geometry::Box { size: urdf_rs::Vec3([0.2, 0.4, 0.6]) });
        assert_eq!(cube.len(), 8);
        assert!(cube.iter().all(|p| (p.x.abs(), p.y.abs(), p.z.abs()) == (0.1, 0.2, 0.3)));
        let ball = pieces(urdf_rs::Geometry::Sphere { radius: 0.1 });
        // Points lie outside the sphere (the hull contains it) but not far.
        assert!(ball.iter().all(|p| (0.1 - 1e-12..0.105).contains(&p.coords.norm())));
        let capsule = pieces(urdf_rs::Geometry::Capsule { radius: 0.1, length: 0.4 });
        let top = capsule.iter().map(|p| p.z).fold(f64::MIN, f64::max);
        assert!((0.3..0.305).contains(&top), "capsule reaches z {top}");
        let bad = geometry_pieces(&urdf_rs::Geometry::Cylinder { radius: -1.0, length: 1.0 }, dir);
        assert!(bad.unwrap_err().to_string().contains("cylinder radius -1"));
    }
}
