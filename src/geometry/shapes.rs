//! Procedural meshes (boxes, ellipsoids, frusta, tori) for tests, benchmarks, synthetic scenes
//! and the generated training objects of `assets::shapes`.

use nalgebra::{Isometry3, Point3, Vector3};

use super::TriMesh;

/// The 8 corners of a box of half extents `half` at `pose`; corner `i` takes the + side of
/// x, y, z where bit 0, 1, 2 of `i` is set.
pub fn box_corners(half: &Vector3<f64>, pose: &Isometry3<f64>) -> [Point3<f64>; 8] {
    std::array::from_fn(|i| {
        let sign = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
        pose * Point3::new(sign(1) * half.x, sign(2) * half.y, sign(4) * half.z)
    })
}

/// An axis-aligned box with outward faces, 8 vertices and 12 triangles.
pub fn cuboid(half: [f32; 3], centre: [f32; 3]) -> TriMesh {
    let pose = Isometry3::translation(centre[0] as f64, centre[1] as f64, centre[2] as f64);
    let vertices = box_corners(&Vector3::from(half).cast(), &pose).iter().map(|p| p.cast()).collect();
    let triangles = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6], // -z, +z
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7], // -y, +y
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5], // -x, +x
    ];
    TriMesh::new(vertices, triangles)
}

/// A box centred at the origin with each face split into `n x n` quads: `12 n^2` triangles.
/// Face vertices are not shared between faces.
pub fn tessellated_cuboid(half: [f32; 3], n: u32) -> TriMesh {
    let mut mesh = TriMesh::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = mesh.vertices.len() as u32;
            for i in 0..=n {
                for j in 0..=n {
                    let mut p = [0.0; 3];
                    p[axis] = sign * half[axis];
                    p[u] = half[u] * (2.0 * i as f32 / n as f32 - 1.0);
                    p[v] = half[v] * (2.0 * j as f32 / n as f32 - 1.0);
                    mesh.vertices.push(Point3::from(p));
                }
            }
            let at = |i: u32, j: u32| base + i * (n + 1) + j;
            for i in 0..n {
                for j in 0..n {
                    let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                    if sign > 0.0 {
                        mesh.triangles.extend([[a, b, c], [a, c, d]]);
                    } else {
                        mesh.triangles.extend([[a, c, b], [a, d, c]]);
                    }
                }
            }
        }
    }
    mesh
}

/// A closed UV ellipsoid centred at the origin: `2 slices (stacks - 1)` triangles.
pub fn ellipsoid(radii: [f32; 3], slices: u32, stacks: u32) -> TriMesh {
    let mut vertices = vec![Point3::new(0.0, 0.0, radii[2]), Point3::new(0.0, 0.0, -radii[2])];
    for i in 1..stacks {
        let (s, c) = (std::f32::consts::PI * i as f32 / stacks as f32).sin_cos();
        for j in 0..slices {
            let phi = std::f32::consts::TAU * j as f32 / slices as f32;
            vertices.push(Point3::new(radii[0] * s * phi.cos(), radii[1] * s * phi.sin(), radii[2] * c));
        }
    }
    let ring = |i: u32, j: u32| 2 + (i - 1) * slices + j % slices;
    let mut triangles = Vec::new();
    for j in 0..slices {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([1, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
        for i in 1..stacks - 1 {
            triangles.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            triangles.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    TriMesh::new(vertices, triangles)
}

/// A closed frustum along z centred at the origin: a regular `sides`-gon of circumradius
/// `bottom` at `z = -half_height` and of `top` at `+half_height` (equal radii: a prism or,
/// with many sides, a cylinder; `top` 0: a pyramid or cone). `4 sides - 4` triangles.
pub fn frustum(bottom: f32, top: f32, half_height: f32, sides: u32) -> TriMesh {
    let sides = sides.max(3);
    let ring = |r: f32, z: f32| {
        (0..sides).map(move |j| {
            let (s, c) = (std::f32::consts::TAU * j as f32 / sides as f32).sin_cos();
            Point3::new(r * c, r * s, z)
        })
    };
    let apex = top <= 0.0;
    let mut vertices: Vec<Point3<f32>> = ring(bottom, -half_height).collect();
    if apex {
        vertices.push(Point3::new(0.0, 0.0, half_height));
    } else {
        vertices.extend(ring(top, half_height));
    }
    let mut triangles = Vec::new();
    for j in 0..sides {
        let k = (j + 1) % sides;
        if apex {
            triangles.push([j, k, sides]);
        } else {
            triangles.extend([[j, k, sides + k], [j, sides + k, sides + j]]);
        }
    }
    // Caps as fans: the bottom faces -z, the top +z.
    for j in 1..sides - 1 {
        triangles.push([0, j + 1, j]);
        if !apex {
            triangles.push([sides, sides + j, sides + j + 1]);
        }
    }
    TriMesh::new(vertices, triangles)
}

/// A torus (tube radius `r` around a circle of radius `big_r` in the xy plane) with `2 u v`
/// triangles as an unwelded soup, the way STL files store meshes.
pub fn torus_soup(big_r: f32, r: f32, u: u32, v: u32) -> TriMesh {
    use std::f32::consts::TAU;
    let point = |i: u32, j: u32| {
        let (a, b) = (TAU * (i % u) as f32 / u as f32, TAU * (j % v) as f32 / v as f32);
        Point3::new((big_r + r * b.cos()) * a.cos(), (big_r + r * b.cos()) * a.sin(), r * b.sin())
    };
    let mut soup = TriMesh::default();
    for i in 0..u {
        for j in 0..v {
            let quad = [point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1)];
            for corners in [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] {
                let base = soup.vertices.len() as u32;
                soup.vertices.extend(corners);
                soup.triangles.push([base, base + 1, base + 2]);
            }
        }
    }
    soup
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_shapes_enclose_their_analytic_volume() {
        let v = cuboid([0.1, 0.2, 0.3], [1.0, 0.0, 0.0]).signed_volume();
        assert!((v - 0.048).abs() < 1e-6, "{v}");
        let v = tessellated_cuboid([0.1, 0.2, 0.3], 5).signed_volume();
        assert!((v - 0.048).abs() < 1e-6, "{v}");
        let exact = 4.0 / 3.0 * std::f64::consts::PI * 0.04 * 0.03 * 0.02;
        let v = ellipsoid([0.04, 0.03, 0.02], 64, 32).signed_volume();
        assert!((v / exact - 1.0).abs() < 0.01, "{v} vs {exact}");
        // A cube as a 4-sided prism (circumradius h sqrt 2), a square pyramid, a 128-gon cone.
        let v = frustum(0.02 * 2f32.sqrt(), 0.02 * 2f32.sqrt(), 0.02, 4).signed_volume();
        assert!((v - 6.4e-5).abs() < 1e-9, "{v}");
        let v = frustum(0.02 * 2f32.sqrt(), 0.0, 0.02, 4).signed_volume();
        assert!((v - 0.04f64.powi(3) / 3.0).abs() < 1e-9, "{v}");
        let exact = std::f64::consts::PI / 3.0 * 0.04 * (0.03f64.powi(2) + 0.03 * 0.01 + 0.01f64.powi(2));
        let v = frustum(0.03, 0.01, 0.02, 128).signed_volume();
        assert!((v / exact - 1.0).abs() < 0.01, "{v} vs {exact}");
        let exact = 2.0 * std::f64::consts::PI.powi(2) * 0.05 * 0.02f64.powi(2);
        let v = torus_soup(0.05, 0.02, 128, 64).signed_volume();
        assert!((v / exact - 1.0).abs() < 0.01, "{v} vs {exact}");
    }
}
