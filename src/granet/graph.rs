//! The scene graph as a sparse (CSR) normalised adjacency, its product with dense node
//! features, and the SIGN hop features `[A X, A^2 X, ..., A^P X]` GraNet precomputes.
//!
//! # Convention (`Normalisation::Symmetric`, the paper's A = D^-1/2 W D^-1/2)
//! - W is binary: W_ij = 1 when j is among the k nearest of i *or* i among the k nearest
//!   of j (the kNN relation symmetrised by union, as `dgl.add_reverse_edges` followed by
//!   deduplication), 0 otherwise.
//! - Self loops are included: W_ii = 1 always. DGL's `knn_graph` counts a point among its
//!   own neighbours, and SIGN's GCN-style operator is the renormalised D^-1/2 (W + I) D^-1/2.
//! - D_ii = sum_j W_ij (the row's entries, self loop included); A is symmetric, every entry
//!   in (0, 1], and D^1/2 1 is its eigenvector with eigenvalue 1 (constant signals stay
//!   constant exactly when the graph is regular).
//!
//! `Normalisation::Mean` is what the authors' code feeds SIGN (`preprocess_no_weight`):
//! row i averages i's k nearest (the directed kNN graph, self included), D^-1 W, not symmetric.
//! Their code also passes hop 0 (X itself) to the hop MLPs; `hop_features` returns hops
//! 1..=P and leaves X to the caller.

use nalgebra::Point3;
use rayon::prelude::*;

use super::GranetError;
use crate::geometry::knn::{KnnGraph, knn_graph};

/// How the kNN relation becomes an operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normalisation {
    /// D^-1/2 W D^-1/2 over the union-symmetrised kNN graph with self loops (docs/granet.md).
    #[default]
    Symmetric,
    /// D^-1 W over the directed kNN graph: the mean over each point's k nearest (GraNet's code).
    Mean,
}

/// A square sparse matrix in CSR form: row `i`'s column indices (ascending) and values are
/// `indices[indptr[i]..indptr[i + 1]]` and the same range of `values`.
#[derive(Debug, Clone, PartialEq)]
pub struct Adjacency {
    /// Row offsets into `indices` and `values`, one more than the rows.
    pub indptr: Vec<usize>,
    /// Column index of each stored entry.
    pub indices: Vec<u32>,
    /// Weight of each stored entry.
    pub values: Vec<f32>,
}

impl Adjacency {
    /// The normalised adjacency of the kNN graph of `points` (finite, at least `k` of them).
    pub fn knn(points: &[Point3<f32>], k: usize, normalisation: Normalisation) -> Result<Self, GranetError> {
        if points.is_empty() {
            return Err(GranetError::Empty { what: "graph points" });
        }
        Ok(Self::from_knn(&knn_graph(points, k)?, normalisation))
    }

    /// The normalised adjacency of a kNN graph (rows need not contain their own point).
    pub fn from_knn(graph: &KnnGraph, normalisation: Normalisation) -> Self {
        match normalisation {
            Normalisation::Symmetric => symmetric(graph),
            Normalisation::Mean => mean(graph),
        }
    }

    /// Number of rows (nodes).
    pub fn len(&self) -> usize {
        self.indptr.len() - 1
    }

    /// Whether the matrix has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.indices.len()
    }

    /// Row `i`: its column indices (ascending) and values.
    pub fn row(&self, i: usize) -> (&[u32], &[f32]) {
        let range = self.indptr[i]..self.indptr[i + 1];
        (&self.indices[range.clone()], &self.values[range])
    }

    /// Entry (i, j), 0 where none is stored.
    pub fn get(&self, i: usize, j: usize) -> f32 {
        let (cols, vals) = self.row(i);
        cols.binary_search(&(j as u32)).map_or(0.0, |e| vals[e])
    }

    /// The dense row-major matrix (for tests and small graphs).
    pub fn to_dense(&self) -> Vec<f32> {
        let n = self.len();
        let mut dense = vec![0.0; n * n];
        for i in 0..n {
            let (cols, vals) = self.row(i);
            for (&j, &v) in cols.iter().zip(vals) {
                dense[i * n + j as usize] = v;
            }
        }
        dense
    }
}

/// Union of the kNN relation, its reverse and the self loops, binary, D^-1/2 W D^-1/2.
fn symmetric(graph: &KnnGraph) -> Adjacency {
    // Rows per parallel task: a row is a merge of a few dozen indices.
    const ROWS: usize = 256;
    let n = graph.len();
    // Reverse lists (who counts i among its k nearest), filled in ascending order of the
    // listing point, so each comes out sorted.
    let mut reverse_start = vec![0_usize; n + 1];
    for &j in &graph.indices {
        reverse_start[j as usize + 1] += 1;
    }
    for i in 0..n {
        reverse_start[i + 1] += reverse_start[i];
    }
    let mut reverse = vec![0_u32; graph.indices.len()];
    let mut cursor = reverse_start[..n].to_vec();
    for i in 0..n {
        for &j in graph.neighbours(i) {
            reverse[cursor[j as usize]] = i as u32;
            cursor[j as usize] += 1;
        }
    }
    // Row i: the sorted union of {i}, its k nearest and its reverse list.
    let blocks: Vec<(Vec<u32>, Vec<usize>)> = (0..n.div_ceil(ROWS))
        .into_par_iter()
        .map(|block| {
            let rows = block * ROWS..((block + 1) * ROWS).min(n);
            let (mut cols, mut degrees) = (Vec::with_capacity(rows.len() * graph.k * 3 / 2), Vec::new());
            let mut own = Vec::with_capacity(graph.k + 1);
            for i in rows {
                own.clear();
                own.push(i as u32);
                own.extend_from_slice(graph.neighbours(i));
                own.sort_unstable();
                let before = cols.len();
                merge_dedup(&own, &reverse[reverse_start[i]..reverse_start[i + 1]], &mut cols);
                degrees.push(cols.len() - before);
            }
            (cols, degrees)
        })
        .collect();
    let degree: Vec<usize> = blocks.iter().flat_map(|(_, d)| d.iter().copied()).collect();
    let mut indptr = Vec::with_capacity(n + 1);
    indptr.push(0);
    for d in &degree {
        indptr.push(indptr.last().unwrap() + d);
    }
    let indices: Vec<u32> = blocks.into_iter().flat_map(|(c, _)| c).collect();
    let mut values = vec![0.0_f32; indices.len()];
    let mut pieces = Vec::with_capacity(n.div_ceil(ROWS));
    let mut rest = values.as_mut_slice();
    for block in 0..n.div_ceil(ROWS) {
        let rows = block * ROWS..((block + 1) * ROWS).min(n);
        let (piece, tail) = rest.split_at_mut(indptr[rows.end] - indptr[rows.start]);
        pieces.push((rows, piece));
        rest = tail;
    }
    pieces.into_par_iter().for_each(|(rows, piece)| {
        let offset = indptr[rows.start];
        for i in rows {
            for e in indptr[i]..indptr[i + 1] {
                // One rounding of the exact product: A_ij == A_ji bit for bit.
                piece[e - offset] = 1.0 / ((degree[i] * degree[indices[e] as usize]) as f32).sqrt();
            }
        }
    });
    Adjacency { indptr, indices, values }
}

/// Appends the sorted union of the sorted `a` and `b` to `out`, each value once.
fn merge_dedup(a: &[u32], b: &[u32], out: &mut Vec<u32>) {
    let (mut i, mut j) = (0, 0);
    let mut last = None;
    while i < a.len() || j < b.len() {
        let v = if j == b.len() || (i < a.len() && a[i] <= b[j]) {
            i += 1;
            a[i - 1]
        } else {
            j += 1;
            b[j - 1]
        };
        if last != Some(v) {
            out.push(v);
            last = Some(v);
        }
    }
}

/// Row i = 1/k on each of i's k nearest (as listed, duplicates merged).
fn mean(graph: &KnnGraph) -> Adjacency {
    let (n, k) = (graph.len(), graph.k);
    let mut indptr = Vec::with_capacity(n + 1);
    indptr.push(0);
    let mut indices = Vec::with_capacity(n * k);
    let mut values = Vec::with_capacity(n * k);
    let mut row = Vec::with_capacity(k);
    for i in 0..n {
        row.clear();
        row.extend_from_slice(graph.neighbours(i));
        row.sort_unstable();
        let mut e = 0;
        while e < row.len() {
            let run = row[e..].iter().take_while(|&&j| j == row[e]).count();
            indices.push(row[e]);
            values.push(run as f32 / k as f32);
            e += run;
        }
        indptr.push(indices.len());
    }
    Adjacency { indptr, indices, values }
}

/// Points as an `N x 3` row-major matrix.
pub fn positions_matrix(points: &[Point3<f32>]) -> Vec<f32> {
    points.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

/// `A X` for an `N x width` row-major `x`, rows in parallel.
pub fn propagate(a: &Adjacency, x: &[f32], width: usize) -> Result<Vec<f32>, GranetError> {
    check_features(a, x, width)?;
    let mut out = vec![0.0; x.len()];
    propagate_unchecked(a, x, width, &mut out);
    Ok(out)
}

fn check_features(a: &Adjacency, x: &[f32], width: usize) -> Result<(), GranetError> {
    if width == 0 || x.len() != a.len() * width {
        return Err(GranetError::Shape { what: "node features", rows: a.len(), width, got: x.len() });
    }
    Ok(())
}

fn propagate_unchecked(a: &Adjacency, x: &[f32], width: usize, out: &mut [f32]) {
    // Positions (3) and scalars (1) are the common widths: a fixed-size accumulator keeps
    // them in registers.
    match width {
        1 => propagate_fixed::<1>(a, x, out),
        3 => propagate_fixed::<3>(a, x, out),
        _ => propagate_rows(a, width, out, |acc, cols, vals| {
            acc.fill(0.0);
            for (&j, &v) in cols.iter().zip(vals) {
                let src = &x[j as usize * width..(j as usize + 1) * width];
                for (o, s) in acc.iter_mut().zip(src) {
                    *o += v * s;
                }
            }
        }),
    }
}

fn propagate_fixed<const W: usize>(a: &Adjacency, x: &[f32], out: &mut [f32]) {
    let (rows, _) = x.as_chunks::<W>();
    propagate_rows(a, W, out, |acc, cols, vals| {
        let mut sum = [0.0_f32; W];
        for (&j, &v) in cols.iter().zip(vals) {
            let src = &rows[j as usize];
            for c in 0..W {
                sum[c] += v * src[c];
            }
        }
        acc.copy_from_slice(&sum);
    });
}

/// Runs `row(acc, cols, vals)` for every output row, blocks of rows in parallel: a row is a
/// few dozen multiply-adds, too little for a task of its own.
fn propagate_rows<F>(a: &Adjacency, width: usize, out: &mut [f32], row: F)
where
    F: Fn(&mut [f32], &[u32], &[f32]) + Sync,
{
    const ROWS: usize = 256;
    out.par_chunks_mut(ROWS * width).enumerate().for_each(|(block, chunk)| {
        for (r, acc) in chunk.chunks_exact_mut(width).enumerate() {
            let (cols, vals) = a.row(block * ROWS + r);
            row(acc, cols, vals);
        }
    });
}

/// The SIGN hop features `[A X, A^2 X, ..., A^hops X]`, each `N x width` row-major.
pub fn hop_features(a: &Adjacency, x: &[f32], width: usize, hops: usize) -> Result<Vec<Vec<f32>>, GranetError> {
    check_features(a, x, width)?;
    let mut out: Vec<Vec<f32>> = Vec::with_capacity(hops);
    for _ in 0..hops {
        let mut next = vec![0.0; x.len()];
        propagate_unchecked(a, out.last().map_or(x, Vec::as_slice), width, &mut next);
        out.push(next);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_rows_average_the_listed_neighbours() {
        let graph = KnnGraph { k: 2, indices: vec![0, 1, 1, 0, 2, 1], distances_squared: vec![0.0; 6] };
        let a = Adjacency::from_knn(&graph, Normalisation::Mean);
        assert_eq!(a.to_dense(), vec![0.5, 0.5, 0.0, 0.5, 0.5, 0.0, 0.0, 0.5, 0.5]);
    }

    #[test]
    fn bad_shapes_are_errors() {
        let graph = KnnGraph { k: 1, indices: vec![0, 1], distances_squared: vec![0.0; 2] };
        let a = Adjacency::from_knn(&graph, Normalisation::Symmetric);
        assert!(matches!(propagate(&a, &[1.0; 5], 3), Err(GranetError::Shape { got: 5, .. })));
        assert!(matches!(hop_features(&a, &[], 0, 2), Err(GranetError::Shape { .. })));
        assert!(matches!(Adjacency::knn(&[], 1, Normalisation::Symmetric), Err(GranetError::Empty { .. })));
    }
}
