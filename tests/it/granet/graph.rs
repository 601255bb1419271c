//! GraNet's graph machinery: adjacency, hop features, sampling, top-k, the cylinder crop and
//! the sizes config.

use std::collections::BTreeSet;

use nalgebra::{Point3, Vector3};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use binpick::config::{ConfigError, ConfigFile, parse};
use binpick::geometry::knn::{KnnGraph, KnnIndex};
use binpick::geometry::sampling::farthest_point_indices;
use binpick::granet::crop::NO_POINT;
use binpick::granet::*;
use binpick::grasp::views::approach_frame;

fn random_points(n: usize, seed: u64) -> Vec<Point3<f32>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| Point3::new(rng.random::<f32>() * 0.4, rng.random::<f32>() * 0.3, rng.random::<f32>() * 0.1))
        .collect()
}

#[test]
fn adjacency_of_a_hand_built_graph_matches_the_formula() {
    // 0 lists 1, 1 lists 0, 2 lists 1 (and each itself): edges 0-1, 1-2 plus self loops, so
    // the degrees are 2, 3, 2 and A_ij = 1 / sqrt(d_i d_j).
    let graph = KnnGraph { k: 2, indices: vec![0, 1, 1, 0, 2, 1], distances_squared: vec![0.0; 6] };
    let a = Adjacency::from_knn(&graph, Normalisation::Symmetric);
    let (s6, half, third) = (1.0 / 6f32.sqrt(), 0.5, 1.0 / 3.0);
    let expected = [half, s6, 0.0, s6, third, s6, 0.0, s6, half];
    for (got, want) in a.to_dense().iter().zip(expected) {
        assert!((got - want).abs() < 1e-6, "{:?}", a.to_dense());
    }
    assert_eq!(a.nnz(), 7);
    assert_eq!(a.row(1).0, &[0, 1, 2]);
    // A row that does not list itself still gets its self loop.
    let no_self = KnnGraph { k: 1, indices: vec![1, 0], distances_squared: vec![1.0; 2] };
    let a = Adjacency::from_knn(&no_self, Normalisation::Symmetric);
    assert_eq!(a.to_dense(), vec![0.5, 0.5, 0.5, 0.5]);
}

#[test]
fn adjacency_is_symmetric_with_eigenvector_sqrt_degree() {
    let points = random_points(800, 1);
    let a = Adjacency::knn(&points, 12, Normalisation::Symmetric).unwrap();
    let n = a.len();
    let mut degree = Vec::with_capacity(n);
    for i in 0..n {
        let (cols, vals) = a.row(i);
        assert!(cols.windows(2).all(|w| w[0] < w[1]), "row {i} sorted without duplicates");
        assert!(cols.contains(&(i as u32)), "self loop at {i}");
        assert!(cols.len() >= 12);
        for (&j, &v) in cols.iter().zip(vals) {
            assert_eq!(v, a.get(j as usize, i), "A[{i}][{j}] = A[{j}][{i}]");
        }
        degree.push(cols.len() as f32);
    }
    // A D^1/2 1 = D^1/2 1: the eigenvector of eigenvalue 1 of the symmetric normalisation.
    let v: Vec<f32> = degree.iter().map(|d| d.sqrt()).collect();
    let av = propagate(&a, &v, 1).unwrap();
    for (x, y) in av.iter().zip(&v) {
        assert!((x - y).abs() < 1e-4 * y, "{x} vs {y}");
    }
}

#[test]
fn constant_signals_stay_constant_on_a_regular_graph() {
    // Points on a circle: each point's 5 nearest are itself and two either side, a
    // symmetric relation, so every degree is 5 and A 1 = 1.
    let n = 60;
    let points: Vec<_> = (0..n)
        .map(|i| {
            let t = i as f32 / n as f32 * std::f32::consts::TAU;
            Point3::new(t.cos(), t.sin(), 0.0)
        })
        .collect();
    let a = Adjacency::knn(&points, 5, Normalisation::Symmetric).unwrap();
    assert!((0..n).all(|i| a.row(i).0.len() == 5));
    let x: Vec<f32> = (0..n).flat_map(|_| [2.0, -1.0, 0.5]).collect();
    let hops = hop_features(&a, &x, 3, 4).unwrap();
    assert_eq!(hops.len(), 4);
    for hop in &hops {
        for (h, x) in hop.iter().zip(&x) {
            assert!((h - x).abs() < 1e-5, "{h} vs {x}");
        }
    }
    // A non-constant signal is smoothed: its spread shrinks hop by hop.
    let ramp: Vec<f32> = (0..n).map(|i| if i < n / 2 { 1.0 } else { -1.0 }).collect();
    let hops = hop_features(&a, &ramp, 1, 2).unwrap();
    let energy = |v: &[f32]| v.iter().map(|x| x * x).sum::<f32>();
    assert!(energy(&hops[1]) < energy(&hops[0]) && energy(&hops[0]) < energy(&ramp));
}

#[test]
fn propagate_and_hops_match_a_dense_reference() {
    let points = random_points(300, 2);
    let a = Adjacency::knn(&points, 8, Normalisation::Symmetric).unwrap();
    let dense = a.to_dense();
    let n = a.len();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // 1 and 3 take the fixed-width paths, 5 the general one.
    for width in [1, 3, 5] {
        let x: Vec<f32> = (0..n * width).map(|_| rng.random::<f32>() - 0.5).collect();
        let dense_mul = |x: &[f32]| {
            let mut out = vec![0.0_f64; n * width];
            for i in 0..n {
                for j in 0..n {
                    for c in 0..width {
                        out[i * width + c] += dense[i * n + j] as f64 * x[j * width + c] as f64;
                    }
                }
            }
            out.into_iter().map(|v| v as f32).collect::<Vec<f32>>()
        };
        let hops = hop_features(&a, &x, width, 3).unwrap();
        let mut reference = x.clone();
        for hop in &hops {
            reference = dense_mul(&reference);
            for (got, want) in hop.iter().zip(&reference) {
                assert!((got - want).abs() < 1e-5, "{got} vs {want}");
            }
        }
        assert_eq!(propagate(&a, &x, width).unwrap(), hops[0]);
    }
    // The mean operator's rows sum to one.
    let m = Adjacency::knn(&points, 8, Normalisation::Mean).unwrap();
    let ones = propagate(&m, &vec![1.0; n], 1).unwrap();
    assert!(ones.iter().all(|v| (v - 1.0).abs() < 1e-6));
}

#[test]
fn permuting_the_points_permutes_the_graph() {
    let points = random_points(1000, 4);
    let mut perm: Vec<usize> = (0..points.len()).collect();
    perm.shuffle(&mut ChaCha8Rng::seed_from_u64(5));
    // permuted[i] = points[perm[i]].
    let permuted: Vec<_> = perm.iter().map(|&p| points[p]).collect();
    for norm in [Normalisation::Symmetric, Normalisation::Mean] {
        let a = Adjacency::knn(&points, 10, norm).unwrap();
        let b = Adjacency::knn(&permuted, 10, norm).unwrap();
        for i in 0..points.len() {
            let (cols, vals) = b.row(i);
            let mapped: BTreeSet<(usize, u32)> =
                cols.iter().zip(vals).map(|(&j, &v)| (perm[j as usize], v.to_bits())).collect();
            let (ocols, ovals) = a.row(perm[i]);
            let original: BTreeSet<(usize, u32)> =
                ocols.iter().zip(ovals).map(|(&j, &v)| (j as usize, v.to_bits())).collect();
            assert_eq!(mapped, original, "row {i} ({norm:?})");
        }
    }
}

#[test]
fn graph_input_errors_are_clear() {
    let points = random_points(10, 6);
    assert!(Adjacency::knn(&points, 11, Normalisation::Symmetric).unwrap_err().to_string().contains("k = 11"));
    let mut bad = points.clone();
    bad[4].x = f32::NAN;
    assert!(Adjacency::knn(&bad, 3, Normalisation::Symmetric).unwrap_err().to_string().contains("point 4"));
    assert!(Adjacency::knn(&[], 1, Normalisation::Symmetric).is_err());
}

#[test]
fn fps_matches_the_reference_and_spreads_better_than_random() {
    let points = random_points(3000, 7);
    let picked = farthest_point_sample(&points, 500).unwrap();
    let reference: Vec<u32> = farthest_point_indices(&points, 500).into_iter().map(|i| i as u32).collect();
    assert_eq!(picked, reference);
    assert_eq!(picked.iter().collect::<BTreeSet<_>>().len(), 500, "distinct");
    let min_gap = |idx: &[u32]| {
        let mut best = f32::INFINITY;
        for (a, &i) in idx.iter().enumerate() {
            for &j in &idx[a + 1..] {
                best = best.min((points[i as usize] - points[j as usize]).norm());
            }
        }
        best
    };
    let mut random: Vec<u32> = (0..3000).collect();
    random.shuffle(&mut ChaCha8Rng::seed_from_u64(8));
    random.truncate(500);
    assert!(min_gap(&picked) > 3.0 * min_gap(&random), "{} vs {}", min_gap(&picked), min_gap(&random));
    // Duplicates: distinct indices all the same, the duplicates last.
    let dup = vec![Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 0.0, 0.0)];
    assert_eq!(farthest_point_sample(&dup, 3).unwrap(), vec![0, 1, 2]);
    assert!(farthest_point_sample(&dup, 4).unwrap_err().to_string().contains("4 asked of 3"));
    let mut nan = dup.clone();
    nan[1].z = f32::NAN;
    assert!(matches!(farthest_point_sample(&nan, 1), Err(GranetError::NonFinite { index: 1, .. })));
    assert!(farthest_point_sample(&[], 0).unwrap().is_empty());
}

#[test]
fn masked_fps_samples_object_points_only() {
    let points = random_points(2000, 12);
    let mask: Vec<bool> = points.iter().map(|p| p.x < 0.2).collect();
    let picked = masked_farthest_point_sample(&points, &mask, 300).unwrap();
    assert_eq!(picked.iter().collect::<BTreeSet<_>>().len(), 300);
    assert!(picked.iter().all(|&i| mask[i as usize]));
    // Fewer object points than asked: all of them, then cycling.
    let few: Vec<bool> = (0..2000).map(|i| i % 500 == 3).collect();
    assert_eq!(masked_farthest_point_sample(&points, &few, 6).unwrap(), vec![3, 503, 1003, 1503, 3, 503]);
    // None: FPS over all points.
    let none = vec![false; 2000];
    assert_eq!(masked_farthest_point_sample(&points, &none, 50).unwrap(), farthest_point_sample(&points, 50).unwrap());
    assert!(matches!(masked_farthest_point_sample(&points, &none[..10], 5), Err(GranetError::Shape { .. })));
}

#[test]
fn top_k_and_gather_are_deterministic_and_checked() {
    let scores = [0.5, 2.0, 0.5, -1.0, 2.0, 0.7];
    assert_eq!(top_k(&scores, 4).unwrap(), vec![1, 4, 5, 0]);
    assert_eq!(top_k(&scores, 6).unwrap(), vec![1, 4, 5, 0, 2, 3]);
    assert!(top_k(&scores, 0).unwrap().is_empty());
    assert!(matches!(top_k(&scores, 7), Err(GranetError::TooMany { .. })));
    assert!(matches!(top_k(&[1.0, f32::NAN], 1), Err(GranetError::NonFinite { index: 1, .. })));
    let data = [0, 1, 2, 10, 11, 12, 20, 21, 22];
    assert_eq!(gather_rows(&data, 3, &[2, 0, 2]).unwrap(), vec![20, 21, 22, 0, 1, 2, 20, 21, 22]);
    assert!(matches!(gather_rows(&data, 3, &[3]), Err(GranetError::IndexOutOfRange { index: 3, .. })));
    assert!(matches!(gather_rows(&data, 4, &[0]), Err(GranetError::Shape { .. })));
    let points = random_points(5, 9);
    assert_eq!(gather_points(&points, &[4, 1]).unwrap(), vec![points[4], points[1]]);
    assert!(gather_points(&points, &[5]).is_err());
}

#[test]
fn crops_hold_only_cylinder_points_with_repetition() {
    let cloud = random_points(6000, 10);
    let index = KnnIndex::new(&cloud).unwrap();
    let crop = CylinderCrop::paper();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut centres: Vec<_> = (0..40).map(|_| cloud[rng.random_range(0..cloud.len())]).collect();
    let mut approaches: Vec<_> = (0..40)
        .map(|_| Vector3::new(rng.random::<f32>() - 0.5, rng.random::<f32>() - 0.5, rng.random::<f32>() - 0.5))
        .collect();
    // One grasp far from every point: an empty cylinder; one along -z (the frame's special case).
    centres.push(Point3::new(5.0, 5.0, 5.0));
    approaches.push(Vector3::x());
    centres.push(cloud[17]);
    approaches.push(-Vector3::z() * 3.0);
    let crops = cylinder_crop(&cloud, &index, &centres, &approaches, &crop).unwrap();
    assert_eq!((crops.grasps, crops.depths, crops.samples), (42, 4, 64));
    let mut some_partial = false;
    for (g, (c, a)) in centres.iter().zip(&approaches).enumerate() {
        let [x, y, z] = approach_frame(&a.cast::<f64>()).map(|v| v.cast::<f32>());
        let local = |p: &Point3<f32>| {
            let d = p - c;
            [x.dot(&d), y.dot(&d), z.dot(&d)]
        };
        for (d, &hmax) in crop.depths.iter().enumerate() {
            let inside: Vec<u32> = (0..cloud.len() as u32)
                .filter(|&i| {
                    let l = local(&cloud[i as usize]);
                    l[1] * l[1] + l[2] * l[2] < 0.05 * 0.05 && l[0] > -0.02 && l[0] < hmax
                })
                .collect();
            let slot = (g * 4 + d) * 64;
            let idx = &crops.indices[slot..slot + 64];
            let count = crops.counts[g * 4 + d] as usize;
            assert_eq!(count, inside.len().min(64), "grasp {g} depth {d}");
            if inside.is_empty() {
                assert!(idx.iter().all(|&i| i == NO_POINT));
                assert!(crops.points[slot * 3..(slot + 64) * 3].iter().all(|&v| v == 0.0));
                continue;
            }
            // The first inside points in input order, then the first repeated.
            assert_eq!(&idx[..count], &inside[..count]);
            assert!(idx[count..].iter().all(|&i| i == inside[0]));
            some_partial |= count < 64;
            for (s, &i) in idx.iter().enumerate() {
                let want = local(&cloud[i as usize]);
                let got = &crops.points[(slot + s) * 3..(slot + s) * 3 + 3];
                for (a, b) in got.iter().zip(want) {
                    assert!((a - b).abs() < 1e-6);
                }
            }
        }
    }
    assert!(some_partial, "the test covers partly filled crops");
    // Distinct rows, over all grasps and over a range: every slot's row holds its point, and
    // a grasp's rows are distinct points.
    for grasps in [0..42, 5..17] {
        let rows = crops.distinct_rows(grasps.clone());
        let groups = grasps.len() * 4;
        assert_eq!(rows.slot_rows.len(), groups * 64);
        for (local, g) in grasps.enumerate() {
            let mut held = BTreeSet::new();
            for slot in 0..4 * 64 {
                let row = rows.slot_rows[(slot % 64) * groups + local * 4 + slot / 64] as usize;
                let at = (g * 4 * 64 + slot) * 3;
                assert_eq!(&rows.points[row * 3..row * 3 + 3], &crops.points[at..at + 3]);
                held.insert(row);
            }
            let points: BTreeSet<[u32; 3]> =
                held.iter().map(|&r| [0, 1, 2].map(|i| rows.points[r * 3 + i].to_bits())).collect();
            assert_eq!(points.len(), held.len(), "grasp {g}: a point held by two rows");
        }
        assert!(rows.points.len() / 3 < groups * 64 / 2, "repeats and overlapping depths share rows");
    }
    assert!(crops.counts[40 * 4..41 * 4].iter().all(|&c| c == 0));
    assert!(crops.counts.contains(&64), "and full ones");
    // Bad input.
    assert!(cylinder_crop(&cloud, &index, &centres[..2], &approaches[..1], &crop).is_err());
    assert!(cylinder_crop(&cloud, &index, &centres[..1], &[Vector3::zeros()], &crop).is_err());
    assert!(cylinder_crop(&[], &index, &centres[..1], &approaches[..1], &crop).is_err());
    let bad = CylinderCrop { radius: f32::NAN, ..crop.clone() };
    assert!(
        cylinder_crop(&cloud, &index, &centres[..1], &approaches[..1], &bad)
            .unwrap_err()
            .to_string()
            .contains("radius")
    );
}

#[test]
fn shipped_granet_config_loads_and_bad_values_name_the_field() {
    let cpu = GraNetConfig::cpu().unwrap();
    assert_eq!((cpu.points, cpu.k, cpu.gfe_nodes, cpu.object_nodes, cpu.grasp_nodes), (4096, 16, 2048, 1024, 256));
    let loaded: GraNetConfig = binpick::config::load(&binpick::config::project_file("config/granet.yaml")).unwrap();
    assert_eq!(loaded, cpu);
    let paper = GraNetConfig::paper();
    paper.validate().unwrap();
    assert_eq!(paper.cylinder_crop(), CylinderCrop::paper());
    let yaml = yaml_serde::to_string(&paper).unwrap();
    let here = std::path::Path::new("paper.yaml");
    assert_eq!(parse::<GraNetConfig>(&yaml, here, here).unwrap(), paper);
    for (from, to, field) in [
        ("k: 16", "k: 0", "k"),
        ("grasp_nodes: 256", "grasp_nodes: 4000", "grasp_nodes"),
        ("radius: 0.05", "radius: -1", "crop.radius"),
        ("depths: [0.01, 0.02, 0.03, 0.04]", "depths: [0.02, 0.01]", "crop.depths"),
        ("hop: 32", "hop: 0", "widths.hop"),
    ] {
        let text = DEFAULT_YAML.replace(from, to);
        assert_ne!(text, DEFAULT_YAML, "{from}");
        match parse::<GraNetConfig>(&text, here, here) {
            Err(ConfigError::Invalid { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{from} -> {to}: {other:?}"),
        }
    }
    let unknown = format!("{DEFAULT_YAML}\nlayers: 3\n");
    assert!(matches!(parse::<GraNetConfig>(&unknown, here, here), Err(ConfigError::Parse { .. })));
}

const DEFAULT_YAML: &str = binpick::granet::config::DEFAULT_GRANET_YAML;
