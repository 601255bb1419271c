//! The shipped GraNet model (`models/granet-cpu`): it loads with the CPU-sized config, and
//! its AP on the first three `seen` scenes stays above a floor recorded when it was trained
//! (a regression guard for the network, the decoding and the evaluation around it).

use binpick::app::args::{PredictorArg, PredictorArgs};
use binpick::app::eval::{EvalOptions, run_with_predictor};
use binpick::assets::ObjectLibrary;
use binpick::config::{load_cell, project_file};
use binpick::granet::tensor::cpu_device;
use binpick::granet::{GraNetConfig, GranetModel, GranetPredictor};

/// AP (percent, mean over the friction levels) that `binpick eval --scenes scenes/seen.yaml
/// --predictor granet --limit 3` measured with the shipped weights (6.40 since `eval` crops
/// every capture with the capture's seed; 8.51 on the crop of the predictor's seed before),
/// less a fifth for float differences between machines and thread counts.
const AP_FLOOR: f64 = 5.1;

#[test]
fn the_shipped_model_loads_and_keeps_its_ap_on_three_seen_scenes() {
    let dir = project_file("models/granet-cpu");
    let model = GranetModel::load(&dir, &cpu_device()).unwrap();
    assert_eq!(model.config, GraNetConfig::cpu().unwrap(), "trained with config/granet.yaml");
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
