//! A synthetic scene with GraNet targets — balls resting on a floor, each labelled with
//! values, view scores and grasp grids that follow from its geometry — for the network's
//! tests and benchmarks, where a real annotated scene would cost seconds to build.

use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::GraNetConfig;
use super::targets::SceneTargets;
use crate::grasp::views::grasp_views;

/// `points` points (a third on a 0.3 m floor, the rest on `balls` balls of 2-4 cm radius)
/// and their targets for a network of `config`'s label sizes.
pub fn synthetic_scene(
    config: &GraNetConfig,
    points: usize,
    balls: usize,
    seed: u64,
) -> (Vec<Point3<f32>>, SceneTargets) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let balls = balls.max(1);
    let centres: Vec<(Point3<f32>, f32)> = (0..balls)
        .map(|_| {
            let r = rng.random_range(0.02..0.04);
            (Point3::new(rng.random_range(-0.12..0.12), rng.random_range(-0.12..0.12), r), r)
        })
        .collect();
    let (views, angles, depths) = (config.views, config.angles, config.crop.depths.len());
    let directions = grasp_views(views);
    let mut cloud = Vec::with_capacity(points);
    let mut t = SceneTargets {
        objectness: Vec::with_capacity(points),
        value: Vec::with_capacity(points),
        dov: Vec::with_capacity(points),
        row: Vec::with_capacity(points),
        views,
        angles,
        depths,
        view_scores: Vec::new(),
        scores: Vec::new(),
        widths: Vec::new(),
    };
    for i in 0..points {
        if i % 3 == 0 {
            cloud.push(Point3::new(rng.random_range(-0.15..0.15), rng.random_range(-0.15..0.15), 0.0));
            t.objectness.push(false);
            t.value.push(0.0);
            t.dov.push(0);
            t.row.push(None);
            continue;
        }
        let (c, r) = centres[i % balls];
        // The upper hemisphere: what a scanner above sees.
        let mut n =
            Vector3::new(rng.random_range(-1.0..1.0f32), rng.random_range(-1.0..1.0), rng.random_range(0.05..1.0));
        n.normalize_mut();
        cloud.push(c + n * r);
        // Higher points and smaller balls are better: a value in [0, 1].
        let value = (0.5 * n.z + 0.5 * (0.04 - r) / 0.02).clamp(0.0, 1.0);
        t.objectness.push(true);
        t.value.push(value);
        t.dov.push(((value * config.value_classes as f32) as usize).min(config.value_classes - 1) as u8);
        t.row.push(Some((t.view_scores.len() / views) as u32));
        // Views from above along the normal score best; the grid prefers one angle per ball.
        t.view_scores.extend(directions.iter().map(|d| value * d.cast::<f32>().dot(&n).max(0.0)));
        let best_angle = i % balls % angles;
        for d in 0..depths {
            for a in 0..angles {
                let closeness = 1.0 - (a.abs_diff(best_angle) as f32 / angles as f32);
                t.scores.push(value * closeness * (1.0 + d as f32) / depths as f32);
                t.widths.push(2.0 * r);
            }
        }
    }
    (cloud, t)
}
