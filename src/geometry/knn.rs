//! k-nearest-neighbour and radius queries over cloud points (a `kiddo` k-d tree), and the
//! batch kNN graph GraNet builds its scene graphs from (every point's k nearest, in parallel).

use std::num::NonZeroUsize;

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::Point3;
use rayon::prelude::*;

/// Why a nearest-neighbour index or graph could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KnnError {
    /// `k` was 0: a neighbourhood needs at least one point.
    #[error("k must be at least 1")]
    ZeroK,
    /// More neighbours were asked for than there are finite points.
    #[error("k = {k} neighbours asked of {points} finite points")]
    TooFewPoints {
        /// The neighbours asked for per point.
        k: usize,
        /// Finite points available.
        points: usize,
    },
    /// A point of the cloud has a NaN or infinite coordinate.
    #[error("point {index} is not finite: ({x}, {y}, {z})")]
    NonFinite {
        /// Index of the offending point.
        index: usize,
        /// Its x coordinate.
        x: f32,
        /// Its y coordinate.
        y: f32,
        /// Its z coordinate.
        z: f32,
    },
    /// The cloud has more points than the tree's `u32` item indices can address.
    #[error("{0} points exceed the u32 indices of the tree")]
    TooManyPoints(usize),
}

/// One neighbour: its index in the indexed slice and its squared distance to the query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Index of the neighbour in the indexed slice.
    pub index: usize,
    /// Squared distance to the query, in the points' unit squared (m² for clouds).
    pub distance_squared: f32,
}

fn finite(p: &Point3<f32>) -> bool {
    p.coords.iter().all(|c| c.is_finite())
}

/// A k-d tree over the finite points of a slice; indices refer to that slice, so clouds with
/// NaN points (scanner holes) can be indexed as they are.
pub struct KnnIndex {
    tree: ImmutableKdTree<f32, 3>,
    /// Tree item -> index in the original slice (identity when every point is finite).
    original: Option<Vec<u32>>,
    len: usize,
}

impl KnnIndex {
    /// Indexes the finite points of `points`; fails only past `u32::MAX` points.
    pub fn new(points: &[Point3<f32>]) -> Result<Self, KnnError> {
        if points.len() > u32::MAX as usize {
            return Err(KnnError::TooManyPoints(points.len()));
        }
        let all_finite = points.iter().all(finite);
        let (entries, original): (Vec<[f32; 3]>, Option<Vec<u32>>) = if all_finite {
            (points.iter().map(|p| [p.x, p.y, p.z]).collect(), None)
        } else {
            let kept: Vec<u32> = (0..points.len() as u32).filter(|&i| finite(&points[i as usize])).collect();
            (kept.iter().map(|&i| points[i as usize]).map(|p| [p.x, p.y, p.z]).collect(), Some(kept))
        };
        let len = entries.len();
        // kiddo rejects an empty slice; an empty index answers every query with nothing.
        let tree = if entries.is_empty() {
            ImmutableKdTree::new_from_slice(&[[f32::MAX; 3]]).expect("one-point tree")
        } else {
            ImmutableKdTree::new_from_slice(&entries).expect("finite points build a tree")
        };
        Ok(Self { tree, original, len })
    }

    /// How many (finite) points the index holds.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when the index holds no finite point.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    fn map(&self, item: u32) -> usize {
        self.original.as_ref().map_or(item as usize, |o| o[item as usize] as usize)
    }

    /// The `k` nearest points to `query`, nearest first (fewer when the index holds fewer;
    /// none for a non-finite query).
    pub fn nearest(&self, query: &Point3<f32>, k: usize) -> Vec<Neighbour> {
        let k = k.min(self.len);
        let Some(k) = NonZeroUsize::new(k).filter(|_| finite(query)) else { return Vec::new() };
        self.tree
            .query(&[query.x, query.y, query.z])
            .nearest_n::<SquaredEuclidean<f32>>(k)
            .execute()
            .into_iter()
            .map(|r| Neighbour { index: self.map(r.item), distance_squared: r.distance })
            .collect()
    }

    /// Indices of every point within `radius` of `query` (inclusive), in no particular order.
    pub fn within(&self, query: &Point3<f32>, radius: f32) -> Vec<usize> {
        if self.len == 0 || !finite(query) || radius.is_nan() || radius < 0.0 {
            return Vec::new();
        }
        self.tree
            .query(&[query.x, query.y, query.z])
            .within::<SquaredEuclidean<f32>>(radius * radius)
            .unsorted()
            .execute()
            .into_iter()
            .map(|r| self.map(r.item))
            .collect()
    }
}

/// Every point's `k` nearest neighbours, row `i` nearest first. The point itself is among its
/// neighbours (distance 0; first unless it has exact duplicates), as in DGL's `knn_graph`.
#[derive(Debug, Clone, PartialEq)]
pub struct KnnGraph {
    /// Neighbours per point.
    pub k: usize,
    /// `len * k` neighbour indices, row major.
    pub indices: Vec<u32>,
    /// Squared distances matching `indices`.
    pub distances_squared: Vec<f32>,
}

impl KnnGraph {
    /// Number of points (rows) in the graph.
    pub fn len(&self) -> usize {
        self.indices.len() / self.k.max(1)
    }

    /// True when the graph has no rows.
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Point `i`'s `k` neighbour indices, nearest first.
    pub fn neighbours(&self, i: usize) -> &[u32] {
        &self.indices[i * self.k..(i + 1) * self.k]
    }
}

/// The kNN graph of `points` (all must be finite; `k` at most their number), built with one
/// tree and queried in parallel over rayon's pool.
pub fn knn_graph(points: &[Point3<f32>], k: usize) -> Result<KnnGraph, KnnError> {
    if k == 0 {
        return Err(KnnError::ZeroK);
    }
    if let Some(index) = points.iter().position(|p| !finite(p)) {
        let p = points[index];
        return Err(KnnError::NonFinite { index, x: p.x, y: p.y, z: p.z });
    }
    if k > points.len() {
        return Err(KnnError::TooFewPoints { k, points: points.len() });
    }
    let index = KnnIndex::new(points)?;
    // Queries in Morton order walk the tree's leaves coherently: the same leaves stay in
    // cache from one query to the next (sampled clouds come in random order).
    let order = morton_order(points);
    const ROWS: usize = 64;
    let k_nz = NonZeroUsize::new(k).expect("k > 0");
    let chunks: Vec<(Vec<u32>, Vec<f32>)> = order
        .par_chunks(ROWS)
        .map(|rows| {
            let (mut idx, mut dist) = (Vec::with_capacity(rows.len() * k), Vec::with_capacity(rows.len() * k));
            for &row in rows {
                let p = points[row as usize];
                let query = [p.x, p.y, p.z];
                let found = index.tree.query(&query).nearest_n::<SquaredEuclidean<f32>>(k_nz).execute();
                for r in found {
                    idx.push(r.item);
                    dist.push(r.distance);
                }
            }
            (idx, dist)
        })
        .collect();
    let mut indices = vec![0_u32; points.len() * k];
    let mut distances_squared = vec![0_f32; points.len() * k];
    for (rows, (idx, dist)) in order.chunks(ROWS).zip(&chunks) {
        for (j, &row) in rows.iter().enumerate() {
            let row = row as usize;
            indices[row * k..(row + 1) * k].copy_from_slice(&idx[j * k..(j + 1) * k]);
            distances_squared[row * k..(row + 1) * k].copy_from_slice(&dist[j * k..(j + 1) * k]);
        }
    }
    Ok(KnnGraph { k, indices, distances_squared })
}

/// Point indices sorted by the Morton (Z-order) code of their cell in a 1024^3 grid over the
/// points' bounds.
fn morton_order(points: &[Point3<f32>]) -> Vec<u32> {
    let (lo, hi) =
        points.iter().fold((Point3::from([f32::INFINITY; 3]), Point3::from([f32::NEG_INFINITY; 3])), |(lo, hi), p| {
            (lo.inf(p), hi.sup(p))
        });
    let scale = 1023.0 / (hi - lo).max().max(1e-9);
    let spread = |v: u32| {
        // Insert two zero bits between each of the 10 low bits.
        let mut x = v as u64 & 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    };
    let mut keyed: Vec<(u64, u32)> = points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let c = (p - lo) * scale;
            (spread(c.x as u32) | spread(c.y as u32) << 1 | spread(c.z as u32) << 2, i as u32)
        })
        .collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_points(n: usize, seed: u64) -> Vec<Point3<f32>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n).map(|_| Point3::new(rng.random::<f32>(), rng.random::<f32>(), rng.random::<f32>() * 0.3)).collect()
    }

    fn brute_force(points: &[Point3<f32>], q: &Point3<f32>, k: usize) -> Vec<(usize, f32)> {
        let mut all: Vec<(usize, f32)> =
            points.iter().enumerate().filter(|(_, p)| finite(p)).map(|(i, p)| (i, (p - q).norm_squared())).collect();
        all.sort_by(|a, b| a.1.total_cmp(&b.1));
        all.truncate(k);
        all
    }

    #[test]
    fn nearest_and_graph_match_brute_force() {
        let points = random_points(2000, 3);
        let graph = knn_graph(&points, 16).unwrap();
        assert_eq!(graph.len(), 2000);
        for i in (0..2000).step_by(37) {
            let expected = brute_force(&points, &points[i], 16);
            let row: Vec<usize> = graph.neighbours(i).iter().map(|&j| j as usize).collect();
            assert_eq!(row, expected.iter().map(|e| e.0).collect::<Vec<_>>(), "row {i}");
            assert_eq!(row[0], i, "a point is its own nearest neighbour");
            for (d, e) in graph.distances_squared[i * 16..(i + 1) * 16].iter().zip(&expected) {
                assert!((d - e.1).abs() < 1e-6);
            }
        }
        let index = KnnIndex::new(&points).unwrap();
        let q = Point3::new(0.5, 0.5, 0.1);
        let got: Vec<usize> = index.nearest(&q, 10).iter().map(|n| n.index).collect();
        assert_eq!(got, brute_force(&points, &q, 10).iter().map(|e| e.0).collect::<Vec<_>>());
    }

    #[test]
    fn radius_queries_match_brute_force_and_skip_nan_points() {
        let mut points = random_points(1500, 4);
        points[7] = Point3::new(f32::NAN, 0.0, 0.0);
        let index = KnnIndex::new(&points).unwrap();
        assert_eq!(index.len(), 1499);
        let q = points[100];
        let mut got = index.within(&q, 0.1);
        got.sort();
        let expected: Vec<usize> = (0..points.len()).filter(|&i| (points[i] - q).norm() <= 0.1).collect();
        assert_eq!(got, expected);
        assert!(index.nearest(&points[7], 5).is_empty(), "a NaN query finds nothing");
        assert!(index.nearest(&q, 5000).len() == 1499, "k is capped at the finite points");
        assert!(index.nearest(&q, 3).iter().all(|n| n.index != 7));
    }

    #[test]
    fn bad_graph_input_is_an_error() {
        let mut points = random_points(10, 5);
        assert_eq!(knn_graph(&points, 0), Err(KnnError::ZeroK));
        assert_eq!(knn_graph(&points, 11), Err(KnnError::TooFewPoints { k: 11, points: 10 }));
        points[3].y = f32::INFINITY;
        assert!(matches!(knn_graph(&points, 2), Err(KnnError::NonFinite { index: 3, .. })));
        let empty = KnnIndex::new(&[]).unwrap();
        assert!(empty.is_empty() && empty.nearest(&Point3::origin(), 3).is_empty());
        assert!(empty.within(&Point3::origin(), 1.0).is_empty());
    }
}
