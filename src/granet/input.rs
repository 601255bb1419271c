//! `SceneInput`: one scene's points prepared for the network — centred, put in a canonical
//! order, with the scene graph's SIGN hop features and a kNN index for the cylinder crops.
//!
//! # Why a canonical order
//! Several steps of GraNet read the input order: FPS starts at the first point, the crop
//! keeps the first `samples` points inside each cylinder, and sums run in row order. The
//! points are therefore sorted by a seeded hash of their coordinates first, so the network
//! sees the same rows whatever order the cloud came in (its outputs depend on the point set
//! and the seed only), and the order it does see is a pseudo-random one: FPS starts at a
//! random point and each crop keeps a random subset of the points inside, as DGL's random
//! FPS start and graspnet-baseline's shuffled input do.
//!
//! # Why centred
//! Positions enter the network (the hop features and the position encoding), so the cloud
//! is shifted to its centroid: the same pile one bin over gives the same features. Crops
//! are in grasp frames already; grasps are shifted back when decoded.

use nalgebra::{Point3, Vector3};

use super::graph::{Adjacency, Normalisation, hop_features, positions_matrix};
use super::{GraNetConfig, GranetError};
use crate::geometry::knn::{KnnIndex, knn_graph};

/// One scene, ready for `GraNet::forward`.
pub struct SceneInput {
    /// The centred points, in canonical order.
    pub points: Vec<Point3<f32>>,
    /// Input index of each canonical row.
    pub order: Vec<u32>,
    /// What was subtracted from every input point.
    pub centre: Vector3<f32>,
    /// A^1 X .. A^P X, each `[points, 3]` row-major.
    pub hops: Vec<Vec<f32>>,
    /// Over `points`, for the crops.
    pub index: KnnIndex,
}

impl SceneInput {
    /// Prepares `points` (finite, at least `config.gfe_nodes`) for a network of `config`,
    /// ordered by `seed`.
    pub fn new(points: &[Point3<f32>], config: &GraNetConfig, seed: u64) -> Result<Self, GranetError> {
        if points.is_empty() {
            return Err(GranetError::Empty { what: "scene points" });
        }
        if let Some(index) = points.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
            return Err(GranetError::NonFinite { what: "scene points", index });
        }
        if points.len() < config.gfe_nodes.max(config.k) {
            return Err(GranetError::TooMany {
                what: "GFE nodes (and neighbours) from the scene points",
                count: config.gfe_nodes.max(config.k),
                len: points.len(),
            });
        }
        let order = canonical_order(points, seed);
        // Summed in canonical order: the centre too must not depend on the input order.
        let sum = order.iter().fold(Vector3::<f64>::zeros(), |s, &i| s + points[i as usize].coords.cast::<f64>());
        let centre = (sum / points.len() as f64).cast::<f32>();
        let points: Vec<Point3<f32>> = order.iter().map(|&i| points[i as usize] - centre).collect();
        let graph = knn_graph(&points, config.k)?;
        let adjacency = Adjacency::from_knn(&graph, Normalisation::Symmetric);
        let hops = hop_features(&adjacency, &positions_matrix(&points), 3, config.hops)?;
        let index = KnnIndex::new(&points)?;
        Ok(Self { points, order, centre, hops, index })
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are no points (never, for a `SceneInput` that `new` made).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The input index of canonical row `row`.
    pub fn input_index(&self, row: u32) -> u32 {
        self.order[row as usize]
    }
}

/// Input indices sorted by a seeded hash of each point's coordinates (ties, which only equal
/// points share, by the coordinates' bits, then by index).
pub fn canonical_order(points: &[Point3<f32>], seed: u64) -> Vec<u32> {
    let bits = |p: &Point3<f32>| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()];
    let mut keyed: Vec<(u64, [u32; 3], u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let b = bits(p);
            let key = b.iter().fold(splitmix(seed), |h, &v| splitmix(h ^ u64::from(v)));
            (key, b, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, _, i)| i).collect()
}

/// One SplitMix64 step: the golden-ratio increment, then the finaliser.
fn splitmix(x: u64) -> u64 {
    mix64(x.wrapping_add(0x9e37_79b9_7f4a_7c15))
}

/// SplitMix64's finaliser: a cheap, well-mixed 64-bit hash of `z`.
pub(crate) fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_canonical_order_depends_on_the_points_and_the_seed_only() {
        let points: Vec<Point3<f32>> = (0..50).map(|i| Point3::new(i as f32 * 0.1, (i % 7) as f32, 0.5)).collect();
        let order = canonical_order(&points, 3);
        let mut reversed = points.clone();
        reversed.reverse();
        let order_reversed = canonical_order(&reversed, 3);
        let rows: Vec<Point3<f32>> = order.iter().map(|&i| points[i as usize]).collect();
        let rows_reversed: Vec<Point3<f32>> = order_reversed.iter().map(|&i| reversed[i as usize]).collect();
        assert_eq!(rows, rows_reversed);
        assert_ne!(order, canonical_order(&points, 4), "the seed must change the order");
        assert_ne!(order, (0..50).collect::<Vec<u32>>(), "the order should not be the input order");
    }
}
