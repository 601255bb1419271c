//! The shipped GraNet model (`--model`'s default): it loads with the CPU-sized config, its
//! fast forward pass gives the outputs of the straightforward one, and its AP on the first
//! three `seen` scenes stays above a floor recorded when it was trained (a regression guard
//! for the network, the decoding and the evaluation around it).

use binpick::app::args::{PredictorArg, PredictorArgs};
use binpick::app::eval::{EvalOptions, run_with_predictor};
use binpick::assets::ObjectLibrary;
use binpick::config::{load_cell, project_file};
use binpick::granet::modules::Formulation;
use binpick::granet::predictor::default_model_dir;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::{GraNetConfig, GraNetOutput, GranetModel, GranetPredictor, Guide, SceneInput};

use crate::support::max_abs_diff;

/// AP (percent, mean over the friction levels) that `binpick eval --scenes scenes/seen.yaml
/// --predictor granet --limit 3` measured with the shipped folder (21.17), less a fifth for
/// float differences between machines and thread counts.
const AP_FLOOR: f64 = 16.9;

#[test]
fn the_shipped_model_loads_and_keeps_its_ap_on_three_seen_scenes() {
    let dir = default_model_dir();
    let model = GranetModel::load(&dir, &cpu_device()).unwrap();
    // Trained with config/granet.yaml as it is: its sizes and learning-signal options.
    assert_eq!(model.config, GraNetConfig::cpu().unwrap());
    let cell = load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let out = tempfile::tempdir().unwrap();
    let options = EvalOptions {
        scenes: vec![project_file("scenes/seen.yaml")],
        predictor: PredictorArgs { predictor: PredictorArg::Granet, command: None, model: Some(dir) },
        grasps: None,
        config: None,
        out: out.path().into(),
        limit: Some(3),
        saved: None,
        captures: 1,
        model_voxel: 0.008,
        no_collision_filter: false,
    };
    let predictor = GranetPredictor::new(model, 0);
    let report = run_with_predictor(&options, &cell, &library, Box::new(predictor)).unwrap();
    let seen = report.rows.iter().find(|r| r.split == "seen").unwrap();
    assert_eq!(seen.scenes, 3);
    let ap = 100.0 * seen.summary.as_ref().unwrap().ap;
    assert!(ap >= AP_FLOOR, "AP {ap:.2} fell below the recorded floor {AP_FLOOR}");
}

/// `Formulation::Fast` (first-axis norm statistics, the crop MLP once per distinct crop point
/// with the max before its last norm) against `Formulation::Reference` (burn's batch norm, the
/// crop MLP over every slot): on a synthetic pile the shipped model selects the same nodes,
/// grasp points and views, and its outputs agree to float rounding.
#[test]
fn the_shipped_model_gives_the_same_outputs_in_both_formulations() {
    let model = GranetModel::load(&default_model_dir(), &cpu_device()).unwrap();
    let (points, _) = synthetic_scene(&model.config, model.config.points, 10, 2);
    let input = SceneInput::new(&points, &model.config, 0).unwrap();
    let run = |f: Formulation| model.network.forward_as(&model.config, &input, Guide::Predicted, f).unwrap();
    let (fast, reference) = (run(Formulation::Fast), run(Formulation::Reference));
    assert_eq!(fast.gfe_rows, reference.gfe_rows);
    assert_eq!(fast.object_mask, reference.object_mask);
    // The grasp points are the top nodes by predicted value: two values equal to float rounding
    // may come in either order, so the per-grasp-point outputs are compared node by node.
    let by_node = |out: &GraNetOutput| {
        let mut order: Vec<usize> = (0..out.grasp_gfe_index.len()).collect();
        order.sort_by_key(|&j| out.grasp_gfe_index[j]);
        order
    };
    let (fast_order, reference_order) = (by_node(&fast), by_node(&reference));
    let pick = |values: &[u32], order: &[usize]| order.iter().map(|&j| values[j]).collect::<Vec<_>>();
    assert_eq!(pick(&fast.grasp_gfe_index, &fast_order), pick(&reference.grasp_gfe_index, &reference_order));
    assert_eq!(pick(&fast.grasp_rows, &fast_order), pick(&reference.grasp_rows, &reference_order));
    assert_eq!(pick(&fast.grasp_views, &fast_order), pick(&reference.grasp_views, &reference_order));
    // A per-grasp-point tensor's rows in node order.
    let rows = |values: Vec<f32>, order: &[usize]| {
        let width = values.len() / order.len();
        order.iter().flat_map(|&j| values[j * width..(j + 1) * width].to_vec()).collect::<Vec<_>>()
    };
    let per_point = |f: &GraNetOutput, r: &GraNetOutput, tensor: fn(&GraNetOutput) -> Vec<f32>| {
        (rows(tensor(f), &fast_order), rows(tensor(r), &reference_order))
    };
    let (views, scores, angles, widths) = (
        per_point(&fast, &reference, |o| to_vec(o.view_scores.clone()).unwrap()),
        per_point(&fast, &reference, |o| to_vec(o.operation.scores.clone()).unwrap()),
        per_point(&fast, &reference, |o| to_vec(o.operation.angle_logits.clone()).unwrap()),
        per_point(&fast, &reference, |o| to_vec(o.operation.widths.clone()).unwrap()),
    );
    let pairs = [
        ("objectness", to_vec(fast.objectness).unwrap(), to_vec(reference.objectness).unwrap()),
        ("value", to_vec(fast.value_logits).unwrap(), to_vec(reference.value_logits).unwrap()),
        ("views", views.0, views.1),
        ("scores", scores.0, scores.1),
        ("angles", angles.0, angles.1),
        ("widths", widths.0, widths.1),
    ];
    for (what, a, b) in pairs {
        assert_eq!(a.len(), b.len(), "{what}");
        let scale = b.iter().fold(0.0f32, |m, v| m.max(v.abs())).max(1.0);
        let diff = max_abs_diff(&a, &b);
        assert!(diff <= 1e-4 * scale, "{what}: differs by {diff} (largest value {scale})");
    }
}
