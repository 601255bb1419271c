//! binpick's own training objects: assemblies of one to three primitive solids (boxes,
//! prisms and cylinders, frusta and cones, ellipsoids) of random sizes and poses, each
//! primitive one convex piece. They widen the geometry GraNet trains on beyond the YCB
//! objects of the `seen` split; they are no evaluation split, and no object of any
//! evaluation split comes from this generator.
//!
//! An object follows from `(seed, index)` alone, so the library rebuilds byte for byte.

use nalgebra::{Point3, UnitQuaternion, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::meshio::SourceMesh;
use crate::geometry::TriMesh;
use crate::geometry::shapes::{cuboid, ellipsoid, frustum};

/// Seed of the committed library's shapes (`binpick assets import --shapes N`).
pub const SHAPES_SEED: u64 = 2026_12_24;

/// One primitive solid, centred at its origin.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Primitive {
    /// A box of these half extents, metres.
    Box([f32; 3]),
    /// A frustum of `sides` sides (many: round), bottom and top circumradii and half height.
    Frustum { bottom: f32, top: f32, half_height: f32, sides: u32 },
    /// An ellipsoid of these radii.
    Ellipsoid([f32; 3]),
}

impl Primitive {
    /// Sizes span what the 2F-85 can close on (a few mm to 85 mm across) up to 16 cm long;
    /// the importer's limits drop the assemblies no gripper of that stroke holds.
    fn sample(rng: &mut ChaCha8Rng) -> Self {
        let mut u = |lo: f32, hi: f32| rng.random_range(lo..hi);
        match u(0.0, 1.0) {
            x if x < 0.35 => Primitive::Box([u(0.005, 0.045), u(0.005, 0.045), u(0.01, 0.08)]),
            x if x < 0.6 => {
                let sides = [3, 4, 5, 6, 8, 16, 16, 16][(u(0.0, 8.0) as usize).min(7)];
                let r = u(0.008, 0.04);
                Primitive::Frustum { bottom: r, top: r, half_height: u(0.01, 0.08), sides }
            }
            x if x < 0.8 => {
                let sides = [4, 6, 16, 16][(u(0.0, 4.0) as usize).min(3)];
                let bottom = u(0.012, 0.04);
                let top = if u(0.0, 1.0) < 0.3 { 0.0 } else { u(0.005, bottom) };
                Primitive::Frustum { bottom, top, half_height: u(0.015, 0.06), sides }
            }
            _ => Primitive::Ellipsoid([u(0.01, 0.045), u(0.01, 0.045), u(0.012, 0.06)]),
        }
    }

    fn mesh(&self) -> TriMesh {
        match *self {
            Primitive::Box(half) => cuboid(half, [0.0; 3]),
            Primitive::Frustum { bottom, top, half_height, sides } => frustum(bottom, top, half_height, sides),
            Primitive::Ellipsoid(radii) => ellipsoid(radii, 12, 8),
        }
    }

    fn name(&self) -> String {
        match *self {
            Primitive::Box(_) => "box".into(),
            Primitive::Frustum { bottom, top, sides, .. } => {
                let round = sides > 8;
                match (top <= 0.0, (top - bottom).abs() < 1e-9) {
                    (true, _) if round => "cone".into(),
                    (true, _) => format!("{sides}-sided pyramid"),
                    (_, true) if round => "cylinder".into(),
                    (_, true) => format!("{sides}-sided prism"),
                    _ if round => "conical frustum".into(),
                    _ => format!("{sides}-sided frustum"),
                }
            }
            Primitive::Ellipsoid(_) => "ellipsoid".into(),
        }
    }
}

/// A uniformly random rotation (a normalised 4-d Gaussian is uniform on the unit sphere).
fn random_rotation(rng: &mut ChaCha8Rng) -> UnitQuaternion<f32> {
    let q = Vector4::from_fn(|_, _| rng.sample::<f32, _>(StandardNormal));
    UnitQuaternion::from_quaternion(nalgebra::Quaternion::from_vector(q))
}

/// A point on `mesh`'s surface, triangles weighted by area.
fn surface_point(mesh: &TriMesh, rng: &mut ChaCha8Rng) -> Point3<f32> {
    let cross = |t: usize| {
        let [a, b, c] = mesh.corners(t);
        (b - a).cross(&(c - a))
    };
    let total: f32 = (0..mesh.triangles.len()).map(|t| cross(t).norm()).sum();
    let mut pick = rng.random_range(0.0..total);
    let t = (0..mesh.triangles.len())
        .find(|&t| {
            pick -= cross(t).norm();
            pick <= 0.0
        })
        .unwrap_or(mesh.triangles.len() - 1);
    let [a, b, c] = mesh.corners(t);
    let (mut s, mut r) = (rng.random_range(0.0f32..1.0), rng.random_range(0.0f32..1.0));
    if s + r > 1.0 {
        (s, r) = (1.0 - s, 1.0 - r);
    }
    a + (b - a) * s + (c - a) * r
}

/// Object `index` of the family of `seed`: its surface (one closed shell per primitive,
/// overlapping where they join, as pybullet's procedural objects are built) with one group
/// per primitive, and a name saying what it is made of.
pub fn shape(seed: u64, index: u64) -> (SourceMesh, String) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    let parts = match rng.random_range(0.0..1.0) {
        x if x < 0.4 => 1,
        x if x < 0.75 => 2,
        _ => 3,
    };
    let mut mesh = TriMesh::default();
    let mut groups = Vec::new();
    let mut names = Vec::new();
    for part in 0..parts {
        let primitive = Primitive::sample(&mut rng);
        let rotation = random_rotation(&mut rng);
        let mut piece = primitive.mesh();
        for v in &mut piece.vertices {
            *v = rotation * *v;
        }
        if part > 0 {
            // Centre the new part on the assembly's surface: the centre is inside the part
            // and on the assembly, so the two overlap and the union is one solid.
            let at = surface_point(&mesh, &mut rng);
            piece.translate(at.coords);
        }
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(&piece.vertices);
        mesh.triangles.extend(piece.triangles.iter().map(|t| t.map(|i| i + base)));
        groups.extend(std::iter::repeat_n(part as u32, piece.triangles.len()));
        names.push(primitive.name());
    }
    let name = match names.len() {
        1 => names.remove(0),
        _ => format!("{} and {}", names[..names.len() - 1].join(", "), names[names.len() - 1]),
    };
    (SourceMesh { mesh, groups: Some(groups) }, name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_are_deterministic_closed_and_grouped_by_primitive() {
        for index in 0..40 {
            let (a, name) = shape(SHAPES_SEED, index);
            let (b, _) = shape(SHAPES_SEED, index);
            assert_eq!(a.mesh.vertices, b.mesh.vertices, "shape {index} is not deterministic");
            assert!(a.mesh.defect().is_none(), "shape {index}: {:?}", a.mesh.defect());
            let groups = a.groups.as_ref().unwrap();
            assert_eq!(groups.len(), a.mesh.triangles.len());
            let parts = groups.iter().max().unwrap() + 1;
            assert_eq!(name.matches(" and ").count() as u32, parts.min(2) - 1, "{name}");
            // Every shell is closed and outward, so the signed volume is positive.
            assert!(a.mesh.signed_volume() > 0.0, "shape {index} ({name})");
            let (lo, hi) = a.mesh.bounds();
            assert!((hi - lo).norm() < 0.5, "shape {index} spans {}", (hi - lo).norm());
        }
        assert_ne!(shape(SHAPES_SEED, 0).0.mesh.vertices, shape(SHAPES_SEED, 1).0.mesh.vertices);
        assert_ne!(shape(1, 0).0.mesh.vertices, shape(2, 0).0.mesh.vertices);
    }

    #[test]
    fn every_part_overlaps_an_earlier_one() {
        use rapier3d::parry::math::{Pose, Vector};
        use rapier3d::parry::{query, shape::SharedShape};
        let mut joined = 0;
        for index in 0..40 {
            let (shape, _) = shape(SHAPES_SEED, index);
            let groups = shape.groups.unwrap();
            let parts = groups.iter().max().unwrap() + 1;
            let hull = |g: u32| {
                let tris = shape.mesh.triangles.iter().zip(&groups).filter(|(_, p)| **p == g);
                let points: Vec<Vector> = tris
                    .flat_map(|(t, _)| t.map(|i| shape.mesh.vertices[i as usize]))
                    .map(|v| Vector::new(v.x, v.y, v.z))
                    .collect();
                SharedShape::convex_hull(&points).unwrap()
            };
            let id = Pose::IDENTITY;
            for later in 1..parts {
                let touches = (0..later)
                    .any(|g| query::intersection_test(&id, &*hull(g), &id, &*hull(later)).unwrap().intersecting);
                assert!(touches, "shape {index}: part {later} floats free");
                joined += 1;
            }
        }
        assert!(joined >= 20, "only {joined} joined parts in 40 shapes");
    }
}
