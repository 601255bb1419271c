//! The boundary between the graph machinery's row-major `Vec<f32>` / `u32` index slices and
//! burn tensors: checked conversions both ways, the devices (burn's `flex` CPU backend; CUDA
//! behind the `cuda` feature), and
//! `Neighbours`, a kNN index table validated once so that gathers by it cannot go out of range.
//!
//! # Shapes
//!
//! - `matrix(data, rows, width)`: `data.len() == rows * width` -> `[rows, width]`
//! - `Neighbours`: `[nodes, k]` indices into the same `nodes` rows, held flat as `[nodes * k]`

use burn::prelude::*;
use burn::tensor::activation::relu;

use super::error::GranetError;
use crate::geometry::knn::KnnGraph;

/// The CPU device every CPU path of the network runs on (`flex`: pure Rust, SIMD, threads).
pub fn cpu_device() -> Device {
    Device::flex()
}

/// A device by name: `cpu`, or `cuda` / `cuda:N` in a build with the `cuda` feature.
pub fn device_named(name: &str) -> Result<Device, GranetError> {
    let invalid = |reason: String| GranetError::Invalid { what: "device", reason };
    match name.split_once(':').unwrap_or((name, "")) {
        ("cpu", "") => Ok(cpu_device()),
        ("cuda", index) => {
            let index: usize = if index.is_empty() {
                0
            } else {
                index.parse().map_err(|_| invalid(format!("`{name}`: the GPU index is not a number")))?
            };
            cuda_device(index).ok_or_else(|| {
                invalid(format!("`{name}`: this binpick was built without the `cuda` feature (cargo build --release --features cuda)"))
            })
        }
        _ => Err(invalid(format!("`{name}`: expected cpu, cuda or cuda:N"))),
    }
}

#[cfg(feature = "cuda")]
fn cuda_device(index: usize) -> Option<Device> {
    Some(Device::cuda(index))
}

#[cfg(not(feature = "cuda"))]
fn cuda_device(_index: usize) -> Option<Device> {
    None
}

fn check_shape(what: &'static str, len: usize, rows: usize, width: usize) -> Result<(), GranetError> {
    if rows == 0 || width == 0 {
        return Err(GranetError::Empty { what });
    }
    if rows.checked_mul(width) != Some(len) {
        return Err(GranetError::Shape { what, rows, width, got: len });
    }
    Ok(())
}

/// A `[rows, width]` float tensor from row-major `data`; empty or ragged input is an error.
pub fn matrix(data: &[f32], rows: usize, width: usize, device: &Device) -> Result<Tensor<2>, GranetError> {
    check_shape("matrix", data.len(), rows, width)?;
    Ok(Tensor::from_data(TensorData::new(data.to_vec(), [rows, width]), device))
}

/// A tensor's values, row-major, as `f32` (it is read back from the device).
pub fn to_vec<const D: usize>(tensor: Tensor<D>) -> Result<Vec<f32>, GranetError> {
    let data = tensor
        .try_into_data()
        .map_err(|e| GranetError::Invalid { what: "tensor readback", reason: format!("{e:?}") })?;
    // The default float dtype is f32 on the CPU; casting keeps this right on f16 / bf16 devices.
    data.try_into_vec_as::<f32>()
        .map_err(|e| GranetError::Invalid { what: "tensor readback", reason: format!("{e:?}") })
}

/// The kNN table of a graph on `nodes` nodes: `k` neighbour indices per node, each `< nodes`.
///
/// Built once per graph and shared by every EdgeConv on it; the indices are checked here so
/// that the gathers (`Tensor::select`) never see an out-of-range index.
#[derive(Debug, Clone)]
pub struct Neighbours {
    flat: Tensor<1, Int>,
    /// Column j: every node's j-th neighbour, `[nodes]` each (for `max_gather`).
    columns: Vec<Tensor<1, Int>>,
    nodes: usize,
    k: usize,
}

impl Neighbours {
    /// From row-major indices (`indices.len() == nodes * k`, node `i`'s neighbours in
    /// `indices[i * k..(i + 1) * k]`).
    pub fn new(indices: &[u32], k: usize, device: &Device) -> Result<Self, GranetError> {
        if k == 0 || indices.is_empty() {
            return Err(GranetError::Empty { what: "neighbours" });
        }
        if !indices.len().is_multiple_of(k) {
            return Err(GranetError::Shape {
                what: "neighbours",
                rows: indices.len() / k,
                width: k,
                got: indices.len(),
            });
        }
        let nodes = indices.len() / k;
        if let Some(&index) = indices.iter().find(|&&i| i as usize >= nodes) {
            return Err(GranetError::IndexOutOfRange { what: "neighbours", index: index as usize, len: nodes });
        }
        let values: Vec<i64> = indices.iter().map(|&i| i64::from(i)).collect();
        let columns = (0..k)
            .map(|j| {
                let column: Vec<i64> = values.iter().skip(j).step_by(k).copied().collect();
                Tensor::from_data(TensorData::new(column, [nodes]), device)
            })
            .collect();
        let flat = Tensor::from_data(TensorData::new(values, [indices.len()]), device);
        Ok(Self { flat, columns, nodes, k })
    }

    /// From a kNN graph of `geometry::knn` (the same row-major layout).
    pub fn from_knn(graph: &KnnGraph, device: &Device) -> Result<Self, GranetError> {
        Self::new(&graph.indices, graph.k, device)
    }

    /// Rows of the table (nodes).
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// Neighbours per node.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The indices as one `[nodes * k]` tensor, the form `Tensor::select` takes.
    pub fn flat(&self) -> Tensor<1, Int> {
        self.flat.clone()
    }

    /// Row-gathers `values` (`[nodes, c]`) by the table: `[nodes, k, c]`.
    pub fn gather(&self, values: Tensor<2>) -> Tensor<3> {
        let [_, width] = values.dims();
        values.select(0, self.flat()).reshape([self.nodes, self.k, width])
    }

    /// max over each node's neighbours of their rows of `values` (`[nodes, c]` -> `[nodes, c]`):
    /// `gather(values).max_dim(1)` as a running max over k column gathers, which never holds
    /// the `[nodes, k, c]` tensor (half the time of gather-then-max on the CPU: memory traffic).
    /// `pair` is the elementwise max (`max_pair`, or burn's `Tensor::max_pair`).
    pub fn max_gather(&self, values: Tensor<2>, pair: fn(Tensor<2>, Tensor<2>) -> Tensor<2>) -> Tensor<2> {
        let mut columns = self.columns.iter();
        // `new` guarantees k >= 1.
        let first = columns.next().map_or_else(|| values.clone(), |c| values.clone().select(0, c.clone()));
        columns.fold(first, |acc, c| pair(acc, values.clone().select(0, c.clone())))
    }

    /// An error unless `features` has one row per node and `width` columns.
    pub fn check_features(&self, what: &'static str, features: &Tensor<2>, width: usize) -> Result<(), GranetError> {
        let [rows, got] = features.dims();
        if rows != self.nodes || got != width {
            return Err(GranetError::Shape { what, rows: self.nodes, width, got: rows * got });
        }
        Ok(())
    }
}

/// Max pooling over slots that repeat rows: `groups` groups of `slots` slots, each slot holding
/// one of `rows` rows, and each row's weight, the share of the slots that hold it (what a batch
/// norm over the slots counts it as). Validated once, as `Neighbours`.
#[derive(Debug, Clone)]
pub struct SlotPooling {
    /// Slot s of group g at `s * groups + g` (sample-major: each sample's slots are a block).
    slot_rows: Tensor<1, Int>,
    /// `[1, rows]`: the slots holding each row over `total_slots`.
    weights: Tensor<2>,
    rows: usize,
    groups: usize,
    slots: usize,
}

/// Values `SlotPooling::max` gathers at once (1 MiB of f32), so that no pooled tensor is large
/// enough to come fresh from the OS.
const CHUNK_VALUES: usize = 1 << 18;

impl SlotPooling {
    /// From the row of every slot, sample-major (`slot_rows.len() == groups * slots`), each
    /// `< rows`; the weights count slots out of `total_slots` (these and other poolings' slots).
    pub fn new(
        slot_rows: &[u32],
        groups: usize,
        rows: usize,
        total_slots: f32,
        device: &Device,
    ) -> Result<Self, GranetError> {
        if groups == 0 || rows == 0 || slot_rows.is_empty() {
            return Err(GranetError::Empty { what: "slot pooling" });
        }
        if !slot_rows.len().is_multiple_of(groups) {
            return Err(GranetError::Shape { what: "slot pooling", rows: groups, width: 1, got: slot_rows.len() });
        }
        if !(total_slots >= slot_rows.len() as f32) {
            return Err(GranetError::Invalid {
                what: "slot pooling",
                reason: format!("{total_slots} slots in all, fewer than this pooling's {}", slot_rows.len()),
            });
        }
        let mut counts = vec![0u32; rows];
        for &r in slot_rows {
            *counts.get_mut(r as usize).ok_or(GranetError::IndexOutOfRange {
                what: "slot pooling",
                index: r as usize,
                len: rows,
            })? += 1;
        }
        let weights: Vec<f32> = counts.iter().map(|&c| c as f32 / total_slots).collect();
        let slot_rows: Vec<i64> = slot_rows.iter().map(|&r| i64::from(r)).collect();
        let slots = slot_rows.len() / groups;
        Ok(Self {
            slot_rows: Tensor::from_data(TensorData::new(slot_rows, [groups * slots]), device),
            weights: Tensor::from_data(TensorData::new(weights, [1, rows]), device),
            rows,
            groups,
            slots,
        })
    }

    /// Each row's share of all slots, `[1, rows]`.
    pub fn weights(&self) -> &Tensor<2> {
        &self.weights
    }

    /// An error unless `x` has one row per pooled row.
    pub fn check_rows(&self, x: &Tensor<2>) -> Result<(), GranetError> {
        let [rows, width] = x.dims();
        if rows != self.rows {
            return Err(GranetError::Shape { what: "pooled rows", rows: self.rows, width, got: rows * width });
        }
        Ok(())
    }

    /// The max over each group's slots of `x`'s rows: `[rows, c]` -> `[groups, c]`. A few whole
    /// samples' slots are gathered at a time, reduced by `block_max`, then across the chunks.
    pub fn max(&self, x: Tensor<2>) -> Tensor<2> {
        let width = x.dims()[1];
        let step = (CHUNK_VALUES / (self.groups * width)).clamp(1, self.slots);
        (0..self.slots)
            .step_by(step)
            .map(|start| {
                let len = step.min(self.slots - start);
                let rows = self.slot_rows.clone().narrow(0, start * self.groups, len * self.groups);
                block_max(x.clone().select(0, rows), self.groups)
            })
            .reduce(max_pair)
            .unwrap_or_else(|| unreachable!("new checks slots >= 1"))
    }
}

/// The elementwise max of `a` and `b` as `b + relu(a - b)` (equal to `Tensor::max_pair` up to
/// one rounding): three SIMD passes on the CPU backend, and a backward pass of elementwise
/// ops. burn's `max_pair` is a comparison and a `mask_where`, which flex runs as a scalar loop
/// on a tensor it may overwrite, and whose backward allocates two zeroed tensors and runs that
/// loop twice more. On 1024 x 128 values this is 6 x faster forward (`cargo bench --bench
/// granet_modules`); in a training step it saved a quarter of the CPU time.
pub fn max_pair(a: Tensor<2>, b: Tensor<2>) -> Tensor<2> {
    relu(a - b.clone()) + b
}

/// The max over the blocks of `groups` rows of `x` (`[blocks * groups, c]` -> `[groups, c]`):
/// a tree of elementwise maxima of contiguous halves, which the CPU backend runs as SIMD
/// passes (`max_dim` over a leading or middle axis is a strided scalar loop there, 3 x slower).
fn block_max(mut x: Tensor<2>, groups: usize) -> Tensor<2> {
    let mut odd = Vec::new();
    loop {
        let blocks = x.dims()[0] / groups;
        if blocks <= 1 {
            break;
        }
        let half = blocks / 2 * groups;
        if blocks % 2 == 1 {
            odd.push(x.clone().narrow(0, 2 * half, groups));
        }
        x = max_pair(x.clone().narrow(0, 0, half), x.narrow(0, half, half));
    }
    odd.into_iter().fold(x, max_pair)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_are_named_and_bad_names_are_errors() {
        assert!(device_named("cpu").is_ok());
        for bad in ["gpu", "cuda:x", "cpu:1"] {
            assert!(matches!(device_named(bad), Err(GranetError::Invalid { .. })), "{bad}");
        }
        #[cfg(not(feature = "cuda"))]
        assert!(device_named("cuda").unwrap_err().to_string().contains("--features cuda"));
    }

    #[test]
    fn matrix_round_trips_row_major() {
        let device = cpu_device();
        let data: Vec<f32> = (0..6).map(|i| i as f32).collect();
        let t = matrix(&data, 2, 3, &device).unwrap();
        assert_eq!(t.dims(), [2, 3]);
        // Row-major: element (1, 0) is the fourth value.
        let row1 = t.clone().narrow(0, 1, 1);
        assert_eq!(to_vec(row1).unwrap(), vec![3.0, 4.0, 5.0]);
        assert_eq!(to_vec(t).unwrap(), data);
    }

    #[test]
    fn matrix_rejects_ragged_and_empty() {
        let device = cpu_device();
        assert!(matches!(matrix(&[1.0; 5], 2, 3, &device), Err(GranetError::Shape { got: 5, .. })));
        assert!(matches!(matrix(&[], 0, 3, &device), Err(GranetError::Empty { .. })));
    }

    #[test]
    fn neighbours_are_validated() {
        let device = cpu_device();
        let n = Neighbours::new(&[0, 1, 1, 0], 2, &device).unwrap();
        assert_eq!((n.nodes(), n.k()), (2, 2));
        assert!(matches!(
            Neighbours::new(&[0, 2, 1, 0], 2, &device),
            Err(GranetError::IndexOutOfRange { index: 2, .. })
        ));
        assert!(matches!(Neighbours::new(&[0, 1, 1], 2, &device), Err(GranetError::Shape { .. })));
        assert!(matches!(Neighbours::new(&[], 2, &device), Err(GranetError::Empty { .. })));
        assert!(matches!(Neighbours::new(&[0], 0, &device), Err(GranetError::Empty { .. })));
    }

    #[test]
    fn gather_picks_rows() {
        let device = cpu_device();
        let values = matrix(&[10.0, 11.0, 20.0, 21.0, 30.0, 31.0], 3, 2, &device).unwrap();
        let n = Neighbours::new(&[2, 1, 0, 0, 1, 2], 2, &device).unwrap();
        let g = n.gather(values);
        assert_eq!(g.dims(), [3, 2, 2]);
        assert_eq!(to_vec(g).unwrap(), vec![30.0, 31.0, 20.0, 21.0, 10.0, 11.0, 10.0, 11.0, 20.0, 21.0, 30.0, 31.0]);
        let values = matrix(&[1.0, 6.0, 5.0, 2.0, 3.0, 4.0], 3, 2, &device).unwrap();
        assert_eq!(to_vec(n.max_gather(values, max_pair)).unwrap(), vec![5.0, 4.0, 1.0, 6.0, 5.0, 4.0]);
    }

    #[test]
    fn slot_pooling_takes_the_max_over_each_groups_slots() {
        let device = cpu_device();
        // 2 groups x 3 slots over 3 rows, sample-major: group 0 holds rows 0, 2, 2; group 1 rows 1, 1, 0.
        let pooling = SlotPooling::new(&[0, 1, 2, 1, 2, 0], 2, 3, 6.0, &device).unwrap();
        assert_eq!(to_vec(pooling.weights().clone()).unwrap(), vec![2.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0]);
        let x = matrix(&[1.0, -5.0, 4.0, 0.0, 2.0, 3.0], 3, 2, &device).unwrap();
        assert_eq!(to_vec(pooling.max(x)).unwrap(), vec![2.0, 3.0, 4.0, 0.0]);
        let x = matrix(&[1.0, 2.0], 1, 2, &device).unwrap();
        assert!(matches!(pooling.check_rows(&x), Err(GranetError::Shape { .. })));
        assert!(matches!(
            SlotPooling::new(&[0, 3], 1, 3, 2.0, &device),
            Err(GranetError::IndexOutOfRange { index: 3, .. })
        ));
        assert!(matches!(SlotPooling::new(&[0, 1, 2], 2, 3, 3.0, &device), Err(GranetError::Shape { .. })));
        assert!(matches!(SlotPooling::new(&[0, 1], 1, 2, 1.0, &device), Err(GranetError::Invalid { .. })));
        assert!(matches!(SlotPooling::new(&[], 1, 2, 1.0, &device), Err(GranetError::Empty { .. })));
    }

    #[test]
    fn block_max_reduces_odd_and_even_block_counts() {
        let device = cpu_device();
        for blocks in 1..8usize {
            let values: Vec<f32> = (0..blocks * 4).map(|i| ((i * 7) % 11) as f32).collect();
            let want: Vec<f32> =
                (0..4).map(|g| (0..blocks).map(|b| values[b * 4 + g]).fold(f32::MIN, f32::max)).collect();
            let x = matrix(&values, blocks * 2, 2, &device).unwrap();
            let got = to_vec(block_max(x, 2)).unwrap();
            assert_eq!(got, want, "{blocks} blocks");
        }
    }
}
