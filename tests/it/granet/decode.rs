//! The decoding options (`decode`): more than one grasp per grasp point (the paper's grasp
//! first, then the other in-plane angles by falling score, each at its best-scoring depth), the
//! width margin, the allowed depths, the levels score and the refinement on the cloud.

use std::path::Path;

use binpick::config::{ConfigError, parse};
use binpick::geometry::PointCloud;
use binpick::granet::config::DEFAULT_GRANET_YAML;
use binpick::granet::decode::decode_grasps;
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::{DecodeConfig, GraNetConfig, GraNetOutput, GranetPredictor, GraspScore, Guide, SceneInput};
use binpick::grasp::Grasp;
use binpick::grasp::predictor::Observation;
use binpick::grasp::refine::{Refinement, refine};
use burn::tensor::activation::softmax;
use nalgebra::{Point3, Vector3};

fn per_point(config: &GraNetConfig, grasps_per_point: usize) -> GraNetConfig {
    GraNetConfig { decode: DecodeConfig { grasps_per_point, ..config.decode.clone() }, ..config.clone() }
}

/// A tiny untrained model's forward over a synthetic scene: its config, input and output.
fn tiny_forward() -> (GraNetConfig, SceneInput, GraNetOutput) {
    let config = GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() };
    let model = GranetModel::new(config.clone(), &cpu_device(), 11).unwrap();
    let (points, _) = synthetic_scene(&config, config.points, 6, 7);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.network.forward(&config, &input, Guide::Predicted).unwrap();
    (config, input, out)
}

/// The grasps of `out` decoded with `decode` in place of `config`'s.
fn decoded(config: &GraNetConfig, input: &SceneInput, out: &GraNetOutput, decode: DecodeConfig) -> Vec<Grasp> {
    decode_grasps(out, input, &GraNetConfig { decode, ..config.clone() }).unwrap()
}

/// The grasp points decoding keeps (those predicted on an object), in order.
fn on_objects(out: &GraNetOutput) -> Vec<usize> {
    let objectness = to_vec(out.objectness.clone()).unwrap();
    (0..out.grasp_rows.len())
        .filter(|&j| {
            let g = out.grasp_gfe_index[j] as usize;
            objectness[2 * g + 1] > objectness[2 * g]
        })
        .collect()
}

/// `config/granet.yaml` as shipped with `key: shipped` set to `key: value`, parsed.
fn shipped_with(key: &str, shipped: &str, value: &str) -> Result<GraNetConfig, ConfigError> {
    let text = DEFAULT_GRANET_YAML.replace(&format!("{key}: {shipped}"), &format!("{key}: {value}"));
    parse::<GraNetConfig>(&text, Path::new("granet.yaml"), Path::new("."))
}

/// Every one of `values` for the shipped `key: shipped` is refused as `decode.<key>`.
fn assert_refused(key: &str, shipped: &str, values: &[&str]) {
    for bad in values {
        let e = shipped_with(key, shipped, bad).unwrap_err();
        let field = format!("decode.{key}");
        assert!(matches!(&e, ConfigError::Invalid { field: f, .. } if *f == field), "{bad}: {e}");
    }
}

/// The angle between two grasps' in-plane axes (grasp y) about their shared approach, degrees.
fn in_plane_degrees(a: &Grasp, b: &Grasp) -> f64 {
    let (ya, yb) = (a.pose.rotation * Vector3::y(), b.pose.rotation * Vector3::y());
    ya.angle(&yb).to_degrees()
}

#[test]
fn each_point_adds_its_next_best_angles_after_the_papers_grasp() {
    let (config, input, out) = tiny_forward();
    let paper = decode_grasps(&out, &input, &config).unwrap();
    assert!(paper.len() >= 4, "too few grasp points on objects to check: {}", paper.len());
    assert_eq!(decode_grasps(&out, &input, &per_point(&config, 1)).unwrap(), paper);

    // The best score over depths of every angle of each decoded point, from the head's output.
    let (depths, angles) = (config.crop.depths.len(), config.angles);
    let scores = to_vec(out.operation.scores.clone()).unwrap();
    let kept = on_objects(&out);
    assert_eq!(kept.len(), paper.len());
    let best_of_angle = |j: usize, a: usize| {
        (0..depths).map(|d| scores[(j * depths + d) * angles + a]).fold(f32::NEG_INFINITY, f32::max)
    };

    let k = 4;
    let more = decode_grasps(&out, &input, &per_point(&config, k)).unwrap();
    assert_eq!(more.len(), k * paper.len());
    for ((group, first), &j) in more.chunks(k).zip(&paper).zip(&kept) {
        assert_eq!(&group[0], first, "a point's first grasp is the paper's");
        let approach = first.pose.rotation * Vector3::x();
        for (i, g) in group.iter().enumerate() {
            assert_eq!(g.pose.translation, first.pose.translation);
            assert!((g.pose.rotation * Vector3::x() - approach).norm() < 1e-9, "one view per point");
            for h in &group[..i] {
                assert!(in_plane_degrees(g, h) > 1.0, "two grasps of a point at one angle");
            }
        }
        let extra: Vec<f32> = group[1..].iter().map(|g| g.score as f32).collect();
        assert!(extra.windows(2).all(|w| w[0] >= w[1]), "not best first: {extra:?}");
        // No angle left out scores above the extra ones: they are the best others.
        let mut others: Vec<f32> = (0..angles).map(|a| best_of_angle(j, a)).collect();
        others.sort_by(|x, y| y.total_cmp(x));
        let lowest_kept = *extra.last().unwrap();
        let above = others.iter().filter(|&&s| s > lowest_kept).count();
        assert!(above < k, "{above} angles score above the last kept {lowest_kept}: {others:?}");
    }
    // Every angle once at most: all twelve at 12 per point.
    let all = decode_grasps(&out, &input, &per_point(&config, angles)).unwrap();
    assert_eq!(all.len(), angles * paper.len());
}

#[test]
fn grasps_per_point_is_validated_and_left_out_means_the_papers() {
    assert_eq!(shipped_with("grasps_per_point", "12", "12").unwrap().decode.grasps_per_point, 12, "the shipped file's");
    assert_refused("grasps_per_point", "12", &["0", "13"]);
    let old = DEFAULT_GRANET_YAML.split("\ndecode:").next().unwrap();
    let config = parse::<GraNetConfig>(old, Path::new("old.yaml"), Path::new(".")).unwrap();
    assert!(config.decode.is_paper());
    // Written only when not the paper's, so older folders' config.json read back unchanged.
    let json = serde_json::to_value(per_point(&config, 1)).unwrap();
    assert!(json.get("decode").is_none(), "{json}");
}

#[test]
fn the_width_margin_scales_every_opening_and_nothing_else() {
    let (config, input, out) = tiny_forward();
    let with_margin =
        |width_margin| decoded(&config, &input, &out, DecodeConfig { width_margin, ..per_point(&config, 3).decode });
    let (bare, wide) = (with_margin(1.0), with_margin(1.5));
    assert!(!bare.is_empty());
    assert_eq!(bare.len(), wide.len());
    let mut unclipped = 0;
    for (b, w) in bare.iter().zip(&wide) {
        assert_eq!((b.pose, b.depth, b.score, b.height), (w.pose, w.depth, w.score, w.height));
        // Clipped to graspnet's 0.1 m, else 1.5 times the bare width.
        let expected = (b.width * 1.5).min(0.1);
        assert!((w.width - expected).abs() < 1e-9, "{} from {}", w.width, b.width);
        unclipped += usize::from(b.width * 1.5 < 0.1);
    }
    assert!(unclipped > 0, "every width clipped: the test checks nothing");
}

#[test]
fn the_width_margin_is_validated_and_left_out_means_the_papers() {
    assert_eq!(shipped_with("width_margin", "1.3", "1.3").unwrap().decode.width_margin, 1.3, "the shipped file's");
    assert_refused("width_margin", "1.3", &["0.9", "2.5", ".nan", "-1.2"]);
    let text = DEFAULT_GRANET_YAML.replace("  width_margin: 1.3", "");
    let config = parse::<GraNetConfig>(&text, Path::new("granet.yaml"), Path::new(".")).unwrap();
    assert_eq!(config.decode.width_margin, 1.2, "graspnet-baseline's when left out");
}

#[test]
fn decoding_keeps_to_the_allowed_depths_and_takes_the_best_of_them() {
    let (config, input, out) = tiny_forward();
    let with_depths = |depths| decoded(&config, &input, &out, DecodeConfig { depths, ..per_point(&config, 4).decode });
    let every = with_depths(None);
    assert_eq!(with_depths(Some(config.crop.depths.clone())), every, "naming every depth is the paper's");
    assert!(every.iter().any(|g| g.depth < 0.015 || g.depth > 0.035), "nothing for the limit to change");
    let allowed = vec![0.02, 0.03];
    let limited = with_depths(Some(allowed.clone()));
    assert_eq!(limited.len(), every.len(), "the limit drops no grasp");
    assert!(limited.iter().all(|g| allowed.contains(&g.depth)), "a grasp outside {allowed:?}");
    // Each added grasp's depth is the better-scoring allowed one for its angle.
    let (depths, angles) = (config.crop.depths.len(), config.angles);
    let scores = to_vec(out.operation.scores.clone()).unwrap();
    let score = |j: usize, d: usize, a: usize| f64::from(scores[(j * depths + d) * angles + a]);
    for (group, &j) in limited.chunks(4).zip(&on_objects(&out)) {
        for g in &group[1..] {
            let (d, other) = if g.depth == 0.02 { (1, 2) } else { (2, 1) };
            let a = (0..angles).find(|&a| score(j, d, a) == g.score).expect("a score of no slot at its depth");
            assert!(score(j, other, a) <= g.score, "the other allowed depth scores higher");
        }
    }
}

#[test]
fn allowed_depths_must_be_crop_depths() {
    let shipped = "[0.02, 0.03]";
    assert_eq!(
        shipped_with("depths", shipped, shipped).unwrap().decode.depths,
        Some(vec![0.02, 0.03]),
        "the shipped file's"
    );
    assert_eq!(shipped_with("depths", shipped, "null").unwrap().decode.depths, None);
    assert_refused("depths", shipped, &["[]", "[0.025]", "[0.02, 0.05]"]);
}

#[test]
fn the_levels_score_weighs_each_points_grasps_by_its_view_and_value_and_nothing_else() {
    let (config, input, out) = tiny_forward();
    let with_score = |score| decoded(&config, &input, &out, DecodeConfig { score, ..per_point(&config, 3).decode });
    let (operation, levels) = (with_score(GraspScore::Operation), with_score(GraspScore::Levels));
    assert_eq!(operation.len(), levels.len());
    // The factor, from the heads: the chosen view's score (at least 0) times the expected class
    // of the point's value over the largest class.
    let view_scores = to_vec(out.view_scores.clone()).unwrap();
    let value_probabilities = to_vec(softmax(out.value_logits.clone(), 1)).unwrap();
    let classes = config.value_classes;
    let mut weighed = 0;
    for ((group_op, group_lv), &j) in operation.chunks(3).zip(levels.chunks(3)).zip(&on_objects(&out)) {
        let node = out.object_rows.iter().position(|&r| r == out.grasp_rows[j]).unwrap();
        let p = &value_probabilities[node * classes..(node + 1) * classes];
        let value = p.iter().enumerate().map(|(c, &p)| c as f32 * p).sum::<f32>() / (classes - 1) as f32;
        let view = view_scores[j * config.views + out.grasp_views[j] as usize].max(0.0);
        for (o, l) in group_op.iter().zip(group_lv) {
            assert_eq!((o.pose, o.width, o.depth), (l.pose, l.width, l.depth), "only the score changes");
            let expected = o.score * f64::from(view * value);
            assert!((l.score - expected).abs() <= 1e-6 * o.score.abs().max(1.0), "{} against {expected}", l.score);
        }
        weighed += usize::from(view > 0.0);
    }
    assert!(weighed > 0, "every view score at or below 0: the test checks nothing");
    assert_eq!(DecodeConfig::default().score, GraspScore::Operation, "the paper's by default");
    assert_eq!(shipped_with("score", "levels", "operation").unwrap().decode.score, GraspScore::Operation);
    assert!(shipped_with("score", "levels", "views").is_err());
}

#[test]
fn the_cloud_refinement_is_off_unless_asked_and_its_values_are_validated() {
    assert_eq!(shipped_with("score", "levels", "levels").unwrap().decode.refine, None, "the shipped file's");
    // After the decode section's last key (its comment sets it apart from the file's prose).
    let with = |refine: &str| shipped_with("score", "levels               #", &format!("levels\n  refine: {refine} #"));
    let asked = with("{ range_deg: 15.0, centre: true }").unwrap().decode.refine;
    assert_eq!(asked, Some(Refinement { range_deg: 15.0, centre: true, tip_clearance: None }));
    let bad = [
        ("{ range_deg: 100.0, centre: true }", "decode.refine.range_deg"),
        ("{ range_deg: .nan, centre: false }", "decode.refine.range_deg"),
        ("{ range_deg: 15.0, centre: true, tip_clearance: 0.2 }", "decode.refine.tip_clearance"),
        ("{ range_deg: 15.0, centre: true, tip_clearance: -0.01 }", "decode.refine.tip_clearance"),
    ];
    for (refine, field) in bad {
        let e = with(refine).unwrap_err();
        assert!(matches!(&e, ConfigError::Invalid { field: f, .. } if f == field), "{refine}: {e}");
    }
    assert!(with("{ range_deg: 15.0 }").is_err(), "centre is required");
}

#[test]
fn the_predictor_refines_its_decoded_grasps_on_the_cloud_it_was_given() {
    let config = GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() };
    let (points, _) = synthetic_scene(&config, config.points, 6, 7);
    let cloud = PointCloud::from_points(points.clone());
    let how = Refinement { range_deg: 15.0, centre: true, tip_clearance: Some(0.005) };
    let model = GranetModel::new(config, &cpu_device(), 11).unwrap();
    let run = |refine: Option<Refinement>| {
        let mut model = model.clone();
        model.config.decode.refine = refine;
        let observation = Observation::new(&cloud, Point3::new(0.0, 0.0, 1.0));
        GranetPredictor::new(model, 0).run(&observation).unwrap().grasps
    };
    let (plain, refined) = (run(None), run(Some(how)));
    assert!(!plain.is_empty());
    assert_eq!(refined, refine(&plain, &points, how));
    assert_ne!(refined, plain, "nothing refined: the check above could not tell the step missing");
}
