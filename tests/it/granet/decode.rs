//! Decoding more than one grasp per grasp point (`decode.grasps_per_point`): the paper's grasp
//! first, then the other in-plane angles by falling score, each at its best-scoring depth.

use std::path::Path;

use binpick::config::{ConfigError, parse};
use binpick::granet::config::DEFAULT_GRANET_YAML;
use binpick::granet::decode::decode_grasps;
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::{cpu_device, to_vec};
use binpick::granet::{DecodeConfig, GraNetConfig, Guide, SceneInput};
use binpick::grasp::Grasp;
use nalgebra::Vector3;

fn per_point(config: &GraNetConfig, grasps_per_point: usize) -> GraNetConfig {
    GraNetConfig { decode: DecodeConfig { grasps_per_point }, ..config.clone() }
}

/// The angle between two grasps' in-plane axes (grasp y) about their shared approach, degrees.
fn in_plane_degrees(a: &Grasp, b: &Grasp) -> f64 {
    let (ya, yb) = (a.pose.rotation * Vector3::y(), b.pose.rotation * Vector3::y());
    ya.angle(&yb).to_degrees()
}

#[test]
fn each_point_adds_its_next_best_angles_after_the_papers_grasp() {
    let config = GraNetConfig { dropout: 0.0, ..GraNetConfig::tiny() };
    let model = GranetModel::new(config.clone(), &cpu_device(), 11).unwrap();
    let (points, _) = synthetic_scene(&config, config.points, 6, 7);
    let input = SceneInput::new(&points, &config, 0).unwrap();
    let out = model.network.forward(&config, &input, Guide::Predicted).unwrap();
    let paper = decode_grasps(&out, &input, &config).unwrap();
    assert!(paper.len() >= 4, "too few grasp points on objects to check: {}", paper.len());
    assert_eq!(decode_grasps(&out, &input, &per_point(&config, 1)).unwrap(), paper);

    // The best score over depths of every angle of each decoded point, from the head's output.
    let (depths, angles) = (config.crop.depths.len(), config.angles);
    let scores = to_vec(out.operation.scores.clone()).unwrap();
    let objectness = to_vec(out.objectness.clone()).unwrap();
    let kept: Vec<usize> = (0..out.grasp_rows.len())
        .filter(|&j| {
            let g = out.grasp_gfe_index[j] as usize;
            objectness[2 * g + 1] > objectness[2 * g]
        })
        .collect();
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
    let yaml = |value: &str| {
        let text = DEFAULT_GRANET_YAML.replace("grasps_per_point: 12", &format!("grasps_per_point: {value}"));
        parse::<GraNetConfig>(&text, Path::new("granet.yaml"), Path::new("."))
    };
    assert_eq!(yaml("12").unwrap().decode.grasps_per_point, 12, "the shipped file's");
    for bad in ["0", "13"] {
        let e = yaml(bad).unwrap_err();
        assert!(matches!(&e, ConfigError::Invalid { field, .. } if field == "decode.grasps_per_point"), "{bad}: {e}");
    }
    let old = DEFAULT_GRANET_YAML.split("\ndecode:").next().unwrap();
    let config = parse::<GraNetConfig>(old, Path::new("old.yaml"), Path::new(".")).unwrap();
    assert!(config.decode.is_paper());
    // Written only when not the paper's, so older folders' config.json read back unchanged.
    let json = serde_json::to_value(per_point(&config, 1)).unwrap();
    assert!(json.get("decode").is_none(), "{json}");
}
