//! Fuzzing every reader of outside bytes (see `support::fuzz`): PLY clouds (ASCII, binary
//! little- and big-endian, organised scanner frames) and meshes, RTDE packets in both
//! directions, dashboard and Robotiq replies, the YAML configs and scene files, grasp `.npy`
//! and `.json`, dataset samples, the label cache and GraNet model folders. Each test runs
//! 10,000 mutated inputs (`BINPICK_FUZZ_INPUTS` sets another count) and fails on any panic,
//! input taking more than a second of CPU, or allocation the input cannot justify; the long run is
//! `BINPICK_FUZZ_INPUTS=1000000 cargo test --release --test it fuzz:: -- --nocapture`
//! (docs/reliability.md).

use std::path::{Path, PathBuf};

use binpick::calib::CalibrationConfig;
use binpick::config::{CellConfig, ConfigFile, load_cell, parse, project_file};
use binpick::geometry::PointCloud;
use binpick::geometry::ply::{Unit, parse_cloud, parse_mesh, write_cloud, write_mesh, write_scan};
use binpick::geometry::shapes::cuboid;
use binpick::granet::GraNetConfig;
use binpick::granet::dataset::{Sample, read_sample, write_sample};
use binpick::granet::model_folder::GranetModel;
use binpick::granet::synthetic::synthetic_scene;
use binpick::granet::tensor::cpu_device;
use binpick::grasp::annotate::{LabelParams, annotate_object, read_labels, write_labels};
use binpick::grasp::{Grasp, parse_json, parse_npy, write_json, write_npy};
use binpick::hw::dashboard::command::{Command, robot_mode_from_name, safety_mode_from_name};
use binpick::hw::real_cell::RealCellConfig;
use binpick::hw::robotiq::protocol::{Var, parse_get_reply};
use binpick::hw::rtde::packet::{ClientPacket, Protocol, ServerPacket};
use binpick::scene::{SceneSet, SceneState};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::support::fuzz::{Target, fuzz, inputs};

/// Inputs per reader in the test suite.
const CI_INPUTS: usize = 10_000;

fn run(target: Target) {
    let n = inputs(CI_INPUTS);
    let findings = fuzz(&target, n, 0x5eed);
    println!(
        "{}: {} inputs, slowest {:.1} ms of CPU, largest allocation {} KiB, {} failures",
        target.name,
        findings.inputs,
        findings.slowest.as_secs_f64() * 1e3,
        findings.largest_alloc >> 10,
        findings.failures.len()
    );
    findings.assert_clean(target.name);
}

fn bytes_of(write: impl FnOnce(&Path)) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("seed");
    write(&path);
    std::fs::read(&path).unwrap()
}

/// Readers that take a path: each thread writes its input to its own file first.
fn via_file(dir: &Path, name: &str, input: &[u8]) -> PathBuf {
    let path = dir.join(format!("{name}-{:?}", std::thread::current().id()).replace(['(', ')'], ""));
    std::fs::write(&path, input).unwrap();
    path
}

fn small_cloud() -> PointCloud {
    let points: Vec<Point3<f32>> = (0..24).map(|i| Point3::new(i as f32 * 0.01, 0.02 * (i % 5) as f32, 0.3)).collect();
    let normals = Some(points.iter().map(|_| Vector3::z()).collect());
    let labels = Some((0..points.len() as u32).map(|i| i % 3).collect());
    PointCloud { points, normals, labels }
}

fn ascii_cloud() -> Vec<u8> {
    let mut text = String::from(
        "ply\nformat ascii 1.0\ncomment scanner frame, mm\nelement vertex 6\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n",
    );
    for i in 0..6 {
        text += &format!("{} {} 1000.5 0 0 -1\n", i * 10, -i * 3);
    }
    text.into_bytes()
}

/// A big-endian organised frame: 3 x 2 pixels, two invalid (zeros, NaN), colour and intensity.
fn organised_big_endian_cloud() -> Vec<u8> {
    let mut bytes = b"ply\nformat binary_big_endian 1.0\nobj_info Width: 3\nobj_info Height: 2\nelement vertex 6\n\
        property float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n\
        property uchar blue\nproperty float intensity\nend_header\n"
        .to_vec();
    for p in [
        [100.0f32, 50.0, 1000.0],
        [0.0; 3],
        [-120.0, 40.0, 980.0],
        [f32::NAN; 3],
        [0.0, -60.0, 1010.0],
        [30.0, 0.0, 995.0],
    ] {
        for c in p {
            bytes.extend_from_slice(&c.to_be_bytes());
        }
        bytes.extend_from_slice(&[200, 100, 50]);
        bytes.extend_from_slice(&0.5f32.to_be_bytes());
    }
    bytes
}

#[test]
fn ply_clouds() {
    let cloud = small_cloud();
    let colours = vec![[10, 20, 30]; cloud.len()];
    let seeds = vec![
        bytes_of(|p| write_scan(p, &cloud).unwrap()),
        bytes_of(|p| write_cloud(p, &cloud, &colours).unwrap()),
        ascii_cloud(),
        organised_big_endian_cloud(),
    ];
    let origin = Path::new("fuzz.ply");
    run(Target {
        name: "ply-cloud",
        seeds,
        read: &|input| {
            let _ = parse_cloud(input, Unit::Millimetres, origin);
        },
    });
}

#[test]
fn ply_meshes() {
    let cube = cuboid([0.02, 0.03, 0.04], [0.0; 3]);
    let pieces: Vec<u16> = (0..cube.vertices.len() as u16).map(|i| i % 2).collect();
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
        element face 4\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n\
        3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
        .to_vec();
    let seeds = vec![
        bytes_of(|p| write_mesh(p, &cube, None).unwrap()),
        bytes_of(|p| write_mesh(p, &cube, Some(&pieces)).unwrap()),
        ascii,
    ];
    let origin = Path::new("fuzz.ply");
    run(Target {
        name: "ply-mesh",
        seeds,
        read: &|input| {
            let _ = parse_mesh(input, origin);
        },
    });
}

#[test]
fn rtde_packets_from_clients() {
    let packets = [
        ClientPacket::RequestProtocolVersion(2),
        ClientPacket::GetUrControlVersion,
        ClientPacket::SetupOutputs {
            frequency: Some(125.0),
            names: vec!["actual_q".into(), "robot_mode".into(), "output_int_register_0".into()],
        },
        ClientPacket::SetupInputs { names: vec!["input_double_register_0".into(), "input_int_register_1".into()] },
        ClientPacket::Start,
        ClientPacket::Pause,
        ClientPacket::Data { recipe_id: 1, payload: (0..20).collect() },
    ];
    let mut seeds = Vec::new();
    for proto in [Protocol::V1, Protocol::V2] {
        seeds.extend(packets.iter().filter_map(|p| p.encode(proto).ok()));
    }
    run(Target {
        name: "rtde-client",
        seeds,
        read: &|input| {
            for proto in [Protocol::V1, Protocol::V2] {
                let _ = ClientPacket::decode(input, proto);
            }
        },
    });
}

#[test]
fn rtde_packets_from_the_controller() {
    use binpick::hw::rtde::packet::SetupType;
    use binpick::hw::rtde::types::RtdeType;
    let packets = [
        ServerPacket::ProtocolVersionAccepted(true),
        ServerPacket::SetupOutputsReply {
            recipe_id: Some(1),
            types: vec![SetupType::Type(RtdeType::Vector6d), SetupType::NotFound],
        },
        ServerPacket::SetupInputsReply {
            recipe_id: 2,
            types: vec![SetupType::Type(RtdeType::Double), SetupType::InUse],
        },
        ServerPacket::StartAccepted(true),
        ServerPacket::PauseAccepted(false),
        ServerPacket::Data { recipe_id: Some(1), payload: (0..48).collect() },
    ];
    let mut seeds = Vec::new();
    for proto in [Protocol::V1, Protocol::V2] {
        seeds.extend(packets.iter().filter_map(|p| p.encode(proto).ok()));
    }
    run(Target {
        name: "rtde-server",
        seeds,
        read: &|input| {
            for proto in [Protocol::V1, Protocol::V2] {
                let _ = ServerPacket::decode(input, proto);
            }
        },
    });
}

#[test]
fn dashboard_lines_and_replies() {
    let seeds: Vec<Vec<u8>> = [
        "robotmode",
        "safetystatus",
        "power on",
        "brake release",
        "load binpick.urp",
        "play",
        "stop",
        "Robotmode: RUNNING",
        "Safetystatus: PROTECTIVE_STOP",
        "IDLE",
        "NORMAL",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    run(Target {
        name: "dashboard",
        seeds,
        read: &|input| {
            let line = String::from_utf8_lossy(input);
            let _ = Command::parse(&line);
            let _ = robot_mode_from_name(line.trim());
            let _ = safety_mode_from_name(line.trim());
        },
    });
}

#[test]
fn robotiq_replies() {
    let seeds: Vec<Vec<u8>> = ["ACT 1", "STA 3", "OBJ 2", "POS 255", "PRE 128", "FLT 0", "?", "ack"]
        .iter()
        .map(|s| s.as_bytes().to_vec())
        .collect();
    let vars = [Var::Act, Var::Gto, Var::Pos, Var::Spe, Var::For, Var::Sta, Var::Obj, Var::Pre, Var::Flt];
    run(Target {
        name: "robotiq",
        seeds,
        read: &|input| {
            let reply = String::from_utf8_lossy(input);
            for var in vars {
                let _ = parse_get_reply(var, &reply);
            }
        },
    });
}

fn yaml_target<T: ConfigFile>(name: &'static str, files: &[&str]) {
    let seeds: Vec<Vec<u8>> = files.iter().map(|f| std::fs::read(project_file(f)).unwrap()).collect();
    let base = project_file("config");
    run(Target {
        name,
        seeds,
        read: &|input| {
            if let Ok(text) = std::str::from_utf8(input) {
                let _ = parse::<T>(text, Path::new("fuzz.yaml"), &base);
            }
        },
    });
}

#[test]
fn cell_configs() {
    yaml_target::<CellConfig>("cell-config", &["config/sim.yaml"]);
}

#[test]
fn real_cell_configs() {
    yaml_target::<RealCellConfig>("real-cell-config", &["config/ur5_cell.yaml"]);
}

#[test]
fn calibration_and_granet_configs() {
    yaml_target::<CalibrationConfig>("calibration-config", &["config/calibration.yaml"]);
    yaml_target::<GraNetConfig>("granet-config", &["config/granet.yaml"]);
}

#[test]
fn scene_files() {
    yaml_target::<SceneSet>("scene-set", &["scenes/paper-novel.yaml", "scenes/novel.yaml"]);
    let cell = load_cell(None).unwrap();
    let library = binpick::assets::ObjectLibrary::load(&cell.objects).unwrap();
    let spec = &SceneSet::load(&project_file("scenes/paper-novel.yaml")).unwrap().expand(1)[0];
    let state = binpick::sim::settle::generate(&cell, &library, spec).unwrap().state;
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("state.yaml");
    std::fs::write(&saved, yaml_serde::to_string(&state).unwrap()).unwrap();
    let _: SceneState = binpick::config::load(&saved).unwrap();
    run(Target {
        name: "scene-state",
        seeds: vec![std::fs::read(&saved).unwrap()],
        read: &|input| {
            if let Ok(text) = std::str::from_utf8(input) {
                let _ = parse::<SceneState>(text, Path::new("fuzz.yaml"), dir.path());
            }
        },
    });
}

fn grasps() -> Vec<Grasp> {
    (0..5)
        .map(|i| Grasp {
            pose: Isometry3::new(Vector3::new(0.5, -0.1, 0.05 * i as f64), Vector3::new(0.3, 1.9, -0.7)),
            width: 0.04,
            height: 0.02,
            depth: 0.03,
            score: 0.1 * i as f64,
            object: Some(i),
        })
        .collect()
}

#[test]
fn grasp_files() {
    let npy = bytes_of(|p| write_npy(p, &grasps()).unwrap());
    let json = bytes_of(|p| write_json(p, &grasps()).unwrap());
    let rows = serde_json::to_vec(&grasps().iter().map(Grasp::to_graspnet).collect::<Vec<_>>()).unwrap();
    let origin = Path::new("fuzz.npy");
    run(Target {
        name: "grasp-npy",
        seeds: vec![npy],
        read: &|input| {
            let _ = parse_npy(input, origin);
        },
    });
    run(Target {
        name: "grasp-json",
        seeds: vec![json, rows],
        read: &|input| {
            if let Ok(text) = std::str::from_utf8(input) {
                let _ = parse_json(text, origin);
            }
        },
    });
}

#[test]
fn dataset_samples() {
    let config = GraNetConfig::tiny();
    let (points, targets) = synthetic_scene(&config, config.points + 50, 3, 7);
    let name = Sample::name_of("fuzz", 0);
    let sample = Sample { name, points, viewpoint: Point3::new(0.0, 0.0, 1.0), targets };
    let seed = bytes_of(|p| write_sample(p, &sample).unwrap());
    let dir = tempfile::tempdir().unwrap();
    run(Target {
        name: "dataset-sample",
        seeds: vec![seed],
        read: &|input| {
            let _ = read_sample(&via_file(dir.path(), "fuzz-0.bpds", input));
        },
    });
}

#[test]
fn label_cache_files() {
    let cell = load_cell(None).unwrap();
    let params = LabelParams {
        max_points: 4,
        views: 20,
        angles: 4,
        ..LabelParams::from_config(&cell.grasping.annotation).unwrap()
    };
    let labels = annotate_object("box", &cuboid([0.02, 0.015, 0.03], [0.0; 3]), &params, None).unwrap();
    let seed = bytes_of(|p| write_labels(p, &labels).unwrap());
    let dir = tempfile::tempdir().unwrap();
    run(Target {
        name: "label-cache",
        seeds: vec![seed],
        read: &|input| {
            let _ = read_labels(&via_file(dir.path(), "labels.bin", input));
        },
    });
}

#[test]
fn granet_model_folders() {
    let model_dir = tempfile::tempdir().unwrap();
    GranetModel::new(GraNetConfig::tiny(), &cpu_device(), 1).unwrap().save(model_dir.path()).unwrap();
    let files: Vec<(String, Vec<u8>)> = std::fs::read_dir(model_dir.path())
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
        .collect();
    // Each input replaces one file of an otherwise valid folder (the first byte says which).
    let seeds: Vec<Vec<u8>> =
        (0..files.len()).map(|i| std::iter::once(i as u8).chain(files[i].1.iter().copied()).collect()).collect();
    let root = tempfile::tempdir().unwrap();
    run(Target {
        name: "granet-model",
        seeds,
        read: &|input| {
            let Some((&which, body)) = input.split_first() else { return };
            let folder = root.path().join(format!("{:?}", std::thread::current().id()).replace(['(', ')'], ""));
            std::fs::create_dir_all(&folder).unwrap();
            for (i, (name, bytes)) in files.iter().enumerate() {
                let content = if i == which as usize % files.len() { body } else { bytes.as_slice() };
                std::fs::write(folder.join(name), content).unwrap();
            }
            let _ = GranetModel::load(&folder, &cpu_device());
        },
    });
}
