//! Voxel downsampling of the observed cloud, with the cloud's normals averaged per voxel.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};

use super::Observation;
use crate::geometry::sampling::voxel_key;

/// Voxel means of the finite points (first-met voxel order), with the cloud's normals
/// averaged per voxel when asked for and present.
pub(super) fn downsample(
    observation: &Observation,
    voxel: f32,
    keep_normals: bool,
) -> (Vec<Point3<f32>>, Option<Vec<Vector3<f32>>>) {
    let cloud = observation.cloud();
    let normals = cloud.normals.as_ref().filter(|_| keep_normals);
    let mut slots: HashMap<[i32; 3], usize> = HashMap::with_capacity(cloud.len() / 4);
    let mut sums: Vec<(Vector3<f64>, Vector3<f64>, u32)> = Vec::new();
    for (k, p) in cloud.points.iter().enumerate() {
        if !p.coords.iter().all(|c| c.is_finite()) {
            continue;
        }
        let slot = *slots.entry(voxel_key(p, voxel)).or_insert_with(|| {
            sums.push((Vector3::zeros(), Vector3::zeros(), 0));
            sums.len() - 1
        });
        let (sum, normal, n) = &mut sums[slot];
        *sum += p.coords.cast::<f64>();
        if let Some(normals) = normals {
            *normal += normals[k].cast::<f64>();
        }
        *n += 1;
    }
    let points = sums.iter().map(|(s, _, n)| Point3::from((s / f64::from(*n)).cast::<f32>())).collect();
    let normals = normals.map(|_| {
        let view = observation.viewpoint().cast::<f32>();
        sums.iter()
            .map(|(s, n, count)| {
                let p = Point3::from((s / f64::from(*count)).cast::<f32>());
                n.cast::<f32>().try_normalize(1e-6).unwrap_or_else(|| (view - p).normalize())
            })
            .collect()
    });
    (points, normals)
}
