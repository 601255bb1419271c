//! Mesh clean-up and measures for the importer: welding, closedness, orientation,
//! principal-axis widths and decimation (meshoptimizer).

use std::collections::HashMap;

use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

use crate::geometry::TriMesh;

/// Merges vertices at identical positions, drops triangles that collapse onto an edge or a
/// point, and drops unused vertices. Vertices keep the order of their first use.
pub fn weld(mesh: &TriMesh) -> TriMesh {
    // `+ 0.0` turns -0.0 into 0.0 so both weld together.
    let key = |p: &Point3<f32>| p.coords.map(|c| (c + 0.0).to_bits());
    let mut index_of = HashMap::new();
    let mut out = TriMesh::default();
    for t in &mesh.triangles {
        let corners = t.map(|i| {
            let p = mesh.vertices[i as usize];
            *index_of.entry(key(&p)).or_insert_with(|| {
                out.vertices.push(p);
                out.vertices.len() as u32 - 1
            })
        });
        if corners[0] != corners[1] && corners[1] != corners[2] && corners[0] != corners[2] {
            out.triangles.push(corners);
        }
    }
    out
}

/// Whether every edge is shared by exactly two triangles that traverse it in opposite
/// directions: a closed, consistently oriented surface (possibly several shells).
pub fn is_closed(mesh: &TriMesh) -> bool {
    let mut directed: HashMap<(u32, u32), u32> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    directed.iter().all(|(&(a, b), &n)| n == 1 && directed.get(&(b, a)) == Some(&1))
}

/// Reverses the winding when the enclosed volume is negative (an inside-out mesh).
pub fn orient_outward(mesh: &mut TriMesh) {
    if mesh.signed_volume() < 0.0 {
        for t in &mut mesh.triangles {
            t.swap(1, 2);
        }
    }
}

/// Extents of the mesh along its principal axes, smallest first. The axes come from the
/// area-weighted covariance of the surface, so tessellation density does not bias them.
pub fn principal_widths(mesh: &TriMesh) -> [f64; 3] {
    let mut area = 0.0;
    let mut first = Vector3::zeros();
    let mut second = Matrix3::zeros();
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t).map(|p| p.coords.cast::<f64>());
        let w = (b - a).cross(&(c - a)).norm() / 2.0;
        let m = (a + b + c) / 3.0;
        area += w;
        first += m * w;
        // Exact second moment of a uniform triangle: (9 m m' + a a' + b b' + c c') / 12 per unit area.
        second += (m * m.transpose() * 9.0 + a * a.transpose() + b * b.transpose() + c * c.transpose()) * (w / 12.0);
    }
    if area <= 0.0 {
        return [0.0; 3];
    }
    let mean = first / area;
    let covariance = second / area - mean * mean.transpose();
    let axes = SymmetricEigen::new(covariance).eigenvectors;
    let mut widths = [0.0; 3];
    for (k, width) in widths.iter_mut().enumerate() {
        let axis = axes.column(k);
        let (lo, hi) = mesh.vertices.iter().fold((f64::MAX, f64::MIN), |(lo, hi), v| {
            let d = v.coords.cast::<f64>().dot(&axis);
            (lo.min(d), hi.max(d))
        });
        *width = hi - lo;
    }
    widths.sort_by(f64::total_cmp);
    widths
}

/// Axis-aligned extent of the mesh.
pub fn extent(mesh: &TriMesh) -> [f64; 3] {
    let (lo, hi) = mesh.bounds();
    (hi - lo).cast::<f64>().into()
}

/// Simplifies to about `target` triangles with meshoptimizer (topology preserving, so a
/// closed mesh stays closed); meshes up to 1.5 x `target` are returned unchanged.
pub fn decimate(mesh: &TriMesh, target: usize) -> TriMesh {
    if mesh.triangles.len() * 2 <= target * 3 {
        return mesh.clone();
    }
    // The error bound (relative to the mesh extent) is loose: the triangle count decides.
    decimate_to(mesh, target, 0.02)
}

/// meshoptimizer's simplification to `target` triangles or until the error (relative to the
/// mesh extent) would exceed `max_error`, whichever comes first.
pub fn decimate_to(mesh: &TriMesh, target: usize, max_error: f32) -> TriMesh {
    let positions: Vec<[f32; 3]> = mesh.vertices.iter().map(|v| [v.x, v.y, v.z]).collect();
    let indices: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
    let kept =
        meshopt::simplify_decoder(&indices, &positions, target * 3, max_error, meshopt::SimplifyOptions::None, None);
    let triangles = kept.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    compact(&TriMesh::new(mesh.vertices.clone(), triangles))
}

/// Drops vertices no triangle uses, renumbering in order of first use.
pub fn compact(mesh: &TriMesh) -> TriMesh {
    let mut new_index = vec![u32::MAX; mesh.vertices.len()];
    let mut out = TriMesh::default();
    for t in &mesh.triangles {
        out.triangles.push(t.map(|i| {
            if new_index[i as usize] == u32::MAX {
                new_index[i as usize] = out.vertices.len() as u32;
                out.vertices.push(mesh.vertices[i as usize]);
            }
            new_index[i as usize]
        }));
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geometry::shapes::cuboid;

    /// A closed UV sphere with `rings * segments * 2 - 2 * segments` triangles, as a soup.
    pub(crate) fn sphere_soup(radius: f32, rings: u32, segments: u32) -> TriMesh {
        let point = |r: u32, s: u32| {
            let (theta, phi) = (
                std::f32::consts::PI * r as f32 / rings as f32,
                std::f32::consts::TAU * (s % segments) as f32 / segments as f32,
            );
            // Poles are exact so that welding closes them.
            if r == 0 || r == rings {
                return Point3::new(0.0, 0.0, radius * theta.cos().signum());
            }
            Point3::new(radius * theta.sin() * phi.cos(), radius * theta.sin() * phi.sin(), radius * theta.cos())
        };
        let mut soup = TriMesh::default();
        let mut push = |corners: [Point3<f32>; 3]| {
            let base = soup.vertices.len() as u32;
            soup.vertices.extend(corners);
            soup.triangles.push([base, base + 1, base + 2]);
        };
        for r in 0..rings {
            for s in 0..segments {
                let (a, b, c, d) = (point(r, s), point(r + 1, s), point(r + 1, s + 1), point(r, s + 1));
                if r > 0 {
                    push([a, b, d]);
                }
                if r + 1 < rings {
                    push([b, c, d]);
                }
            }
        }
        soup
    }

    #[test]
    fn welding_a_soup_closes_it() {
        let soup = sphere_soup(0.05, 16, 24);
        assert!(!is_closed(&soup));
        let welded = weld(&soup);
        assert!(is_closed(&welded));
        assert_eq!(welded.vertices.len(), 15 * 24 + 2);
        assert_eq!(welded.triangles.len(), soup.triangles.len());
    }

    #[test]
    fn inside_out_meshes_are_flipped() {
        let mut mesh = cuboid([0.1, 0.2, 0.3], [0.0; 3]);
        mesh.triangles.iter_mut().for_each(|t| t.swap(0, 1));
        assert!(mesh.signed_volume() < 0.0);
        orient_outward(&mut mesh);
        assert!((mesh.signed_volume() - 0.048).abs() < 1e-6);
        assert!(is_closed(&mesh));
    }

    #[test]
    fn principal_widths_of_a_rotated_box() {
        let mut mesh = cuboid([0.01, 0.04, 0.1], [0.0; 3]);
        let rotation = nalgebra::Rotation3::from_euler_angles(0.4, -0.7, 1.1);
        mesh.vertices.iter_mut().for_each(|v| *v = rotation * *v);
        let widths = principal_widths(&mesh);
        for (w, expected) in widths.iter().zip([0.02, 0.08, 0.2]) {
            assert!((w - expected).abs() < 1e-5, "{widths:?}");
        }
        // The axis-aligned extent of the rotated box is larger than its principal widths.
        assert!(extent(&mesh).iter().all(|&e| e > 0.021));
    }

    #[test]
    fn decimation_hits_the_target_and_keeps_the_mesh_closed() {
        let sphere = weld(&sphere_soup(0.05, 64, 128));
        assert!(sphere.triangles.len() > 16000);
        let small = decimate(&sphere, 2000);
        assert!((1500..=2100).contains(&small.triangles.len()), "{}", small.triangles.len());
        assert!(is_closed(&small));
        let ratio = small.signed_volume() / sphere.signed_volume();
        assert!((ratio - 1.0).abs() < 0.02, "{ratio}");
        assert!(small.vertices.len() < sphere.vertices.len() / 4);
        let kept = decimate(&small, 2000);
        assert_eq!(kept, small);
    }
}
