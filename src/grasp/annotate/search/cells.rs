//! The scene model's points bucketed into small cubic cells, each with a sphere that bounds
//! its points, and the neighbourhood of a grasp point as those cells' points within a radius.

use nalgebra::{Point3, Vector3};

/// Bounds are widened by this much (metres) so the rounding of the sums they bound (about
/// 1e-16 m at the scene's metre scale) can never make a bound cut off a point it holds.
pub const MARGIN: f64 = 1e-9;
/// At most this many cells: a model spread wider gets larger cells.
const MAX_CELLS: i64 = 1 << 22;

/// Points in cubic cells `edge` wide, dense over the points' bounding box.
pub struct PointCells {
    edge: f64,
    /// Key of the first cell and cells per axis.
    low: [i64; 3],
    dims: [i64; 3],
    /// Cell `c` holds `members[starts[c]..starts[c + 1]]` (point indices).
    starts: Vec<u32>,
    members: Vec<u32>,
    /// Per cell a sphere holding its points (widened by [`MARGIN`]).
    centres: Vec<Point3<f64>>,
    radii: Vec<f64>,
    radius: f64,
    /// Cell offsets that can hold points within `radius` of a point of cell 0, nearest first.
    reach: Vec<[i64; 3]>,
}

/// Points of a neighbourhood that share a cell: where they lie in
/// [`Neighbourhood::offsets`] and a sphere holding them (offsets from the grasp point).
#[derive(Debug, Clone, Copy)]
pub struct Cluster {
    /// Centre of the bounding sphere, as an offset from the grasp point (metres).
    pub centre: Vector3<f64>,
    /// Radius of the bounding sphere, metres.
    pub radius: f64,
    /// First index of the cluster's points in the neighbourhood's offsets.
    pub start: u32,
    /// One past the last index of its points.
    pub end: u32,
}

/// The model points within a radius of a grasp point, as offsets from it, grouped by cell
/// and the cells nearest first.
#[derive(Debug, Default)]
pub struct Neighbourhood {
    /// Offsets of the model points from the grasp point, metres, grouped by cluster.
    pub offsets: Vec<Vector3<f64>>,
    /// The cells' clusters, nearest first.
    pub clusters: Vec<Cluster>,
}

impl PointCells {
    /// Buckets `points` into cells about `edge` wide for neighbourhoods of `radius`.
    pub fn new(points: &[Point3<f64>], edge: f64, radius: f64) -> Self {
        // Non-finite points are within no radius of anything (the distance test fails for them).
        let finite: Vec<u32> =
            (0..points.len() as u32).filter(|&i| points[i as usize].iter().all(|c| c.is_finite())).collect();
        let mut edge = edge;
        let (low, dims) = loop {
            let key = |i: &u32| [0, 1, 2].map(|a| (points[*i as usize][a] / edge).floor() as i64);
            let (mut low, mut high) = ([i64::MAX; 3], [i64::MIN; 3]);
            for k in finite.iter().map(key) {
                for a in 0..3 {
                    (low[a], high[a]) = (low[a].min(k[a]), high[a].max(k[a]));
                }
            }
            if finite.is_empty() {
                break ([0; 3], [0; 3]);
            }
            let dims = [0, 1, 2].map(|a| high[a].checked_sub(low[a]).and_then(|d| d.checked_add(1)));
            let count = dims.iter().try_fold(1i64, |n, d| d.and_then(|d| n.checked_mul(d)));
            if let (Some(count), [Some(x), Some(y), Some(z)]) = (count, dims)
                && count <= MAX_CELLS
            {
                break (low, [x, y, z]);
            }
            edge *= 2.0;
        };
        let count = (dims[0] * dims[1] * dims[2]) as usize;
        let cell_of = |p: &Point3<f64>| {
            let k = [0, 1, 2].map(|a| (p[a] / edge).floor() as i64 - low[a]);
            ((k[0] * dims[1] + k[1]) * dims[2] + k[2]) as usize
        };
        let cells: Vec<usize> = finite.iter().map(|&i| cell_of(&points[i as usize])).collect();
        let mut starts = vec![0u32; count + 1];
        for &c in &cells {
            starts[c + 1] += 1;
        }
        for c in 0..count {
            starts[c + 1] += starts[c];
        }
        let mut fill = starts.clone();
        let mut members = vec![0u32; finite.len()];
        for (&i, &c) in finite.iter().zip(&cells) {
            members[fill[c] as usize] = i;
            fill[c] += 1;
        }
        let mut centres = vec![Point3::origin(); count];
        let mut radii = vec![0.0; count];
        for c in 0..count {
            let ids = &members[starts[c] as usize..starts[c + 1] as usize];
            if ids.is_empty() {
                continue;
            }
            let k = [c as i64 / (dims[1] * dims[2]), c as i64 / dims[2] % dims[1], c as i64 % dims[2]];
            let centre = Point3::from([0, 1, 2].map(|i| (k[i] + low[i]) as f64 * edge + edge / 2.0));
            centres[c] = centre;
            radii[c] = ids.iter().map(|&i| (points[i as usize] - centre).norm()).fold(0.0, f64::max) + MARGIN;
        }
        // A cell `d` away holds no point within `radius` when the gap between the cells exceeds it.
        let span = (radius / edge).ceil() as i64 + 1;
        let gap = |d: i64| (d.abs() - 1).max(0) as f64 * edge;
        let mut reach = Vec::new();
        for dx in -span..=span {
            for dy in -span..=span {
                for dz in -span..=span {
                    if (gap(dx).powi(2) + gap(dy).powi(2) + gap(dz).powi(2)).sqrt() <= radius + MARGIN {
                        reach.push([dx, dy, dz]);
                    }
                }
            }
        }
        reach.sort_by_key(|d| d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        Self { edge, low, dims, starts, members, centres, radii, radius, reach }
    }

    /// Fills `out` with the points of `points` (the ones the cells were built on) within the
    /// cells' radius of `centre`: exactly those with `(p - centre).norm_squared() <= radius^2`,
    /// the test [`crate::grasp::annotate::scene_points::PointGrid::within`] makes.
    pub fn neighbourhood(&self, points: &[Point3<f64>], centre: &Point3<f64>, out: &mut Neighbourhood) {
        out.offsets.clear();
        out.clusters.clear();
        let r2 = self.radius * self.radius;
        if !centre.iter().all(|c| c.is_finite()) {
            return;
        }
        let key = [0, 1, 2].map(|i| ((centre[i] / self.edge).floor() as i64).saturating_sub(self.low[i]));
        for d in &self.reach {
            let k = [0, 1, 2].map(|i| key[i].saturating_add(d[i]));
            if (0..3).any(|i| k[i] < 0 || k[i] >= self.dims[i]) {
                continue;
            }
            let cell = ((k[0] * self.dims[1] + k[1]) * self.dims[2] + k[2]) as usize;
            let ids = &self.members[self.starts[cell] as usize..self.starts[cell + 1] as usize];
            if ids.is_empty() {
                continue;
            }
            let cluster_centre = self.centres[cell] - centre;
            let radius = self.radii[cell] + MARGIN;
            if cluster_centre.norm() - radius > self.radius + MARGIN {
                continue;
            }
            let start = out.offsets.len() as u32;
            out.offsets.extend(ids.iter().map(|&i| points[i as usize] - centre).filter(|o| o.norm_squared() <= r2));
            let end = out.offsets.len() as u32;
            if end > start {
                out.clusters.push(Cluster { centre: cluster_centre, radius, start, end });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn neighbourhoods_hold_exactly_the_points_within_and_spheres_hold_their_points() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let points: Vec<Point3<f64>> = (0..5000)
            .map(|_| Point3::new(rng.random_range(0.3..0.6), rng.random_range(-0.2..0.1), rng.random_range(0.0..0.2)))
            .collect();
        let cells = PointCells::new(&points, 0.01, 0.07);
        let mut hood = Neighbourhood::default();
        for centre in [Point3::new(0.45, -0.05, 0.1), Point3::new(0.3, 0.1, 0.0), Point3::new(2.0, 0.0, 0.0)] {
            cells.neighbourhood(&points, &centre, &mut hood);
            let mut found: Vec<[u64; 3]> = hood.offsets.iter().map(|o| [o.x, o.y, o.z].map(f64::to_bits)).collect();
            let mut brute: Vec<[u64; 3]> = points
                .iter()
                .map(|p| p - centre)
                .filter(|o| o.norm_squared() <= 0.07 * 0.07)
                .map(|o| [o.x, o.y, o.z].map(f64::to_bits))
                .collect();
            found.sort();
            brute.sort();
            assert_eq!(found, brute);
            assert_eq!(found.is_empty(), centre.x > 1.0, "the far centre alone has no neighbours");
            for c in &hood.clusters {
                let members = &hood.offsets[c.start as usize..c.end as usize];
                assert!(!members.is_empty() && members.iter().all(|o| (o - c.centre).norm() <= c.radius));
            }
        }
    }

    #[test]
    fn a_model_spread_far_gets_larger_cells_and_an_empty_one_no_neighbours() {
        let far = [Point3::new(0.0, 0.0, 0.0), Point3::new(1000.0, 1000.0, 1000.0), Point3::new(f64::NAN, 0.0, 0.0)];
        let cells = PointCells::new(&far, 0.01, 0.07);
        assert!(cells.edge > 0.01 && cells.dims.iter().product::<i64>() <= MAX_CELLS);
        let mut hood = Neighbourhood::default();
        cells.neighbourhood(&far, &Point3::new(0.01, 0.0, 0.0), &mut hood);
        assert_eq!(hood.offsets.len(), 1, "the near point, not the far or the non-finite one");
        PointCells::new(&[], 0.01, 0.07).neighbourhood(&[], &Point3::origin(), &mut hood);
        assert!(hood.offsets.is_empty() && hood.clusters.is_empty());
    }
}
