//! Ground-truth labels as [`Grasp`]s: the valid, collision-free candidates of a scene, so
//! the AP evaluation and the pick loop can be run on ground truth.

use rayon::prelude::*;

use super::scene::SceneLabels;
use crate::grasp::Grasp;

/// Up to `per_point` grasps per annotated grasp point (lowest friction first, ties in grid
/// order), every object, best score (`1.1 - mu`) first. `usize::MAX` gives them all.
pub fn scene_grasps(scene: &SceneLabels, per_point: usize) -> Vec<Grasp> {
    let per_cell = scene.params().per_point();
    let mut grasps: Vec<Grasp> = scene
        .objects
        .iter()
        .enumerate()
        .flat_map(|(oi, o)| (0..o.points.len()).map(move |p| (oi, p)))
        .collect::<Vec<_>>()
        .into_par_iter()
        .flat_map_iter(|(oi, p)| {
            let o = &scene.objects[oi];
            let mut cells: Vec<(u8, usize)> =
                (0..per_cell).map(|c| (o.processed_level(p, c), c)).filter(|&(l, _)| l > 0).collect();
            cells.sort_unstable();
            cells.truncate(per_point);
            cells.into_iter().filter_map(move |(_, c)| scene.grasp(oi, p, c))
        })
        .collect();
    grasps.sort_by(|a, b| b.score.total_cmp(&a.score));
    grasps
}
