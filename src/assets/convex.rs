//! Convex decomposition for physics: hulls of a mesh's own pieces (OBJ groups) or parry's
//! VHACD, each piece a closed outward hull; packing pieces into one mesh with piece indices.

use std::panic::{AssertUnwindSafe, catch_unwind};

use nalgebra::{Point3, Vector3};
use rapier3d::parry::math::Vector;
use rapier3d::parry::transformation::vhacd::{VHACD, VHACDParameters};
use rapier3d::parry::transformation::{ConvexHullError, try_convex_hull};

use super::meshops::is_closed;
use crate::geometry::TriMesh;

/// Why no convex hull or decomposition came out of a mesh.
#[derive(Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConvexError {
    /// parry's hull failed on the points.
    #[error("convex hull failed: {0}")]
    Hull(ConvexHullError),
    /// The hull has no volume (fewer than 4 vertices) or is not closed.
    #[error("convex hull of {points} points is flat or open")]
    Flat {
        /// Number of input points.
        points: usize,
    },
    /// Group labels and triangles do not pair up.
    #[error("{groups} group labels for {triangles} triangles")]
    Groups {
        /// Number of group labels given.
        groups: usize,
        /// Number of triangles in the mesh.
        triangles: usize,
    },
    /// parry's VHACD panicked (it unwraps internally on degenerate geometry).
    #[error("VHACD panicked on this mesh")]
    VhacdPanicked,
    /// Every piece failed or was negligible.
    #[error("no usable convex piece out of {total}{}", first.as_ref().map(|e| format!(" (first failure: {e})")).unwrap_or_default())]
    NoPiece {
        /// Pieces tried.
        total: usize,
        /// Why the first piece failed, when one failed rather than being negligible.
        first: Option<Box<ConvexError>>,
    },
}

/// VHACD settings the importer exposes; the rest are parry's defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VhacdOptions {
    /// Voxels along the longest side.
    pub resolution: u32,
    /// Largest accepted concavity of a piece, relative to the object's hull volume.
    pub concavity: f32,
    /// parry treats its own limit as a tree depth and can exceed it; `merge_to` enforces it.
    pub max_pieces: u32,
    /// Hulls with more vertices are simplified (smaller files, cheaper contacts).
    pub max_hull_vertices: usize,
}

impl Default for VhacdOptions {
    /// Tuned on the YCB meshes: 5-16 pieces for household objects, ~0.3 s each.
    fn default() -> Self {
        Self { resolution: 64, concavity: 0.01, max_pieces: 16, max_hull_vertices: 32 }
    }
}

/// Pieces smaller than this fraction of the total volume are slivers that add contacts
/// and nothing else; they are dropped.
const MIN_PIECE_FRACTION: f64 = 1e-3;

/// A decomposition and how many degenerate or negligible pieces it dropped.
#[derive(Debug, Clone, PartialEq)]
pub struct Decomposition {
    /// Closed, outward convex pieces, in the frame of the source mesh.
    pub pieces: Vec<TriMesh>,
    /// Degenerate or negligible pieces left out.
    pub dropped: usize,
}

impl Decomposition {
    /// Total volume of the pieces (overlaps count twice).
    pub fn volume(&self) -> f64 {
        self.pieces.iter().map(TriMesh::signed_volume).sum()
    }

    /// Volume-weighted centroid of the pieces.
    pub fn centroid(&self) -> Point3<f64> {
        let (mut volume, mut moment) = (0.0, Vector3::zeros());
        for p in &self.pieces {
            let v = p.signed_volume();
            volume += v;
            moment += p.solid_centroid().coords * v;
        }
        Point3::from(moment / volume)
    }

    /// Moves every piece by `offset` (metres).
    pub fn translate(&mut self, offset: Vector3<f32>) {
        self.pieces.iter_mut().for_each(|p| p.translate(offset));
    }

    /// Greedily merges the pair of pieces whose joint hull adds the least volume until at
    /// most `max` pieces remain.
    pub fn merge_to(&mut self, max: usize) {
        let max = max.max(1);
        let merged = |a: &TriMesh, b: &TriMesh| {
            let points: Vec<Point3<f32>> = a.vertices.iter().chain(&b.vertices).copied().collect();
            hull(&points).ok().map(|h| {
                let added = h.signed_volume() - a.signed_volume() - b.signed_volume();
                (added, h)
            })
        };
        while self.pieces.len() > max {
            let mut best: Option<(f64, usize, usize, TriMesh)> = None;
            for i in 0..self.pieces.len() {
                for j in i + 1..self.pieces.len() {
                    if let Some((added, h)) = merged(&self.pieces[i], &self.pieces[j])
                        && best.as_ref().is_none_or(|b| added < b.0)
                    {
                        best = Some((added, i, j, h));
                    }
                }
            }
            let Some((_, i, j, h)) = best else { return };
            self.pieces.remove(j);
            self.pieces[i] = h;
        }
    }

    /// Reduces every hull to at most about `max_vertices` vertices: meshoptimizer collapses
    /// edges onto existing vertices, and the hull of what is left lies inside the original.
    pub fn simplify_hulls(&mut self, max_vertices: usize) {
        for piece in &mut self.pieces {
            if piece.vertices.len() <= max_vertices {
                continue;
            }
            // A closed triangulated convex surface has 2 V - 4 triangles.
            let simpler = super::meshops::decimate_to(piece, 2 * max_vertices - 4, 1.0);
            if let Ok(h) = hull(&simpler.vertices) {
                *piece = h;
            }
        }
    }

    /// All pieces in one mesh and the piece index of each vertex (the library's `convex/` PLY).
    pub fn packed(&self) -> (TriMesh, Vec<u16>) {
        let mut mesh = TriMesh::default();
        let mut piece_of = Vec::new();
        for (i, p) in self.pieces.iter().enumerate() {
            let base = mesh.vertices.len() as u32;
            mesh.vertices.extend(&p.vertices);
            mesh.triangles.extend(p.triangles.iter().map(|t| t.map(|v| v + base)));
            piece_of.extend(std::iter::repeat_n(i as u16, p.vertices.len()));
        }
        (mesh, piece_of)
    }
}

/// The closed, outward-facing convex hull of `points`; an error for flat or degenerate sets.
pub fn hull(points: &[Point3<f32>]) -> Result<TriMesh, ConvexError> {
    let input: Vec<Vector> = points.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    let (vertices, triangles) = try_convex_hull(&input).map_err(ConvexError::Hull)?;
    let mut mesh = TriMesh::new(vertices.iter().map(|v| Point3::new(v.x, v.y, v.z)).collect(), triangles);
    if mesh.vertices.len() < 4 || !is_closed(&mesh) {
        return Err(ConvexError::Flat { points: points.len() });
    }
    super::meshops::orient_outward(&mut mesh);
    Ok(mesh)
}

/// One hull per group of triangles (the convex pieces a modeller already made).
pub fn from_groups(mesh: &TriMesh, groups: &[u32]) -> Result<Decomposition, ConvexError> {
    if groups.len() != mesh.triangles.len() {
        return Err(ConvexError::Groups { groups: groups.len(), triangles: mesh.triangles.len() });
    }
    let count = groups.iter().max().map_or(0, |&g| g as usize + 1);
    let mut points = vec![Vec::new(); count];
    for (t, &g) in mesh.triangles.iter().zip(groups) {
        points[g as usize].extend(t.map(|i| mesh.vertices[i as usize]));
    }
    let pieces = points.iter().filter(|p| !p.is_empty()).map(|p| hull(p)).collect();
    finish(pieces)
}

/// Approximate convex decomposition with parry's VHACD; hulls are fitted to the mesh
/// triangles inside each voxel part (not to voxel corners, which would inflate them), then
/// merged down to `max_pieces` and simplified to `max_hull_vertices`.
pub fn vhacd(mesh: &TriMesh, options: &VhacdOptions) -> Result<Decomposition, ConvexError> {
    let params = VHACDParameters {
        resolution: options.resolution,
        concavity: options.concavity,
        max_convex_hulls: options.max_pieces,
        ..VHACDParameters::default()
    };
    let points: Vec<Vector> = mesh.vertices.iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
    // parry unwraps internally on degenerate geometry; a panic becomes this object's error.
    let hulls = catch_unwind(AssertUnwindSafe(|| {
        VHACD::decompose(&params, &points, &mesh.triangles, true).compute_exact_convex_hulls(&points, &mesh.triangles)
    }))
    .map_err(|_| ConvexError::VhacdPanicked)?;
    let pieces = hulls
        .iter()
        .map(|(vertices, _)| hull(&vertices.iter().map(|v| Point3::new(v.x, v.y, v.z)).collect::<Vec<_>>()))
        .collect();
    let mut decomposition = finish(pieces)?;
    decomposition.merge_to(options.max_pieces as usize);
    decomposition.simplify_hulls(options.max_hull_vertices);
    Ok(decomposition)
}

/// Drops failed and negligible pieces; an error only when nothing is left.
fn finish(pieces: Vec<Result<TriMesh, ConvexError>>) -> Result<Decomposition, ConvexError> {
    let total = pieces.len();
    let mut first_error = None;
    let mut kept = Vec::new();
    for piece in pieces {
        match piece {
            Ok(p) => kept.push(p),
            Err(e) => {
                first_error.get_or_insert(e);
            }
        }
    }
    let volume: f64 = kept.iter().map(TriMesh::signed_volume).sum();
    kept.retain(|p| p.signed_volume() > MIN_PIECE_FRACTION * volume);
    if kept.is_empty() {
        return Err(ConvexError::NoPiece { total, first: first_error.map(Box::new) });
    }
    Ok(Decomposition { dropped: total - kept.len(), pieces: kept })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    #[test]
    fn hull_of_a_cube_with_inner_points_is_the_cube() {
        let cube = cuboid([0.5; 3], [0.0; 3]);
        let mut points = cube.vertices.clone();
        points.extend([Point3::new(0.1, 0.2, -0.3), Point3::origin()]);
        let h = hull(&points).unwrap();
        assert_eq!(h.vertices.len(), 8);
        assert!((h.signed_volume() - 1.0).abs() < 1e-6);
        assert!(hull(&[Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)]).is_err());
    }

    #[test]
    fn groups_become_one_hull_each_and_pack_with_piece_indices() {
        let (a, b) = (cuboid([0.1; 3], [0.0; 3]), cuboid([0.05; 3], [1.0, 0.0, 0.0]));
        let mut mesh = a.clone();
        mesh.vertices.extend(&b.vertices);
        mesh.triangles.extend(b.triangles.iter().map(|t| t.map(|i| i + 8)));
        let groups: Vec<u32> = (0..24).map(|t| (t >= 12) as u32).collect();
        let d = from_groups(&mesh, &groups).unwrap();
        assert_eq!((d.pieces.len(), d.dropped), (2, 0));
        assert!((d.volume() - (0.008 + 0.001)).abs() < 1e-7);
        assert!((d.centroid().x - 0.001 / 0.009).abs() < 1e-5);
        let (packed, piece_of) = d.packed();
        assert_eq!(packed.triangles.len(), 24);
        assert_eq!(piece_of.iter().filter(|&&p| p == 1).count(), 8);
        assert!(from_groups(&mesh, &groups[1..]).is_err());
    }
}
