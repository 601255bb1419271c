//! Dropout with masks drawn from a generator of the calling thread, seeded per sample.
//!
//! burn's `Dropout::forward` draws its masks from the backend's one global generator; with the
//! samples of a batch on threads of their own (`granet::batch_step`) the order of those draws,
//! and so every mask, would depend on the threads' timing. Here each thread has its own
//! generator, which a training step seeds before each sample's forward pass ([`seed_thread`]),
//! so the masks, and a run's weights, are the same whichever thread runs a sample. The layer
//! itself stays burn's `Dropout` (its probability and training flag), so model records are
//! unchanged.

use std::cell::RefCell;

use burn::nn::Dropout;
use burn::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

thread_local! {
    static MASKS: RefCell<ChaCha8Rng> = RefCell::new(ChaCha8Rng::seed_from_u64(0));
}

/// Seeds this thread's dropout masks (before a sample's forward pass).
pub fn seed_thread(seed: u64) {
    MASKS.with(|rng| *rng.borrow_mut() = ChaCha8Rng::seed_from_u64(seed));
}

/// `x` with each element zeroed with the layer's probability and the rest scaled by
/// 1 / (1 - p), as burn's `Dropout::forward`; unchanged where that is (the layer not training,
/// a device without autodiff, p = 0).
pub fn apply(layer: &Dropout, x: Tensor<2>) -> Tensor<2> {
    let device = x.device();
    if !layer.training.is_enabled() || !device.is_autodiff() || layer.prob == 0.0 {
        return x;
    }
    let keep = 1.0 - layer.prob;
    let [rows, width] = x.dims();
    let mask: Vec<f32> = MASKS.with(|rng| {
        let mut rng = rng.borrow_mut();
        (0..rows * width).map(|_| if rng.random::<f64>() < keep { (1.0 / keep) as f32 } else { 0.0 }).collect()
    });
    x * Tensor::<2>::from_data(TensorData::new(mask, [rows, width]), &device)
}
