//! Every shipped YAML file loads and validates with the loader for its kind, and the shipped
//! scene sets generate.

use std::path::{Path, PathBuf};

use binpick::assets::ObjectLibrary;
use binpick::config::{self, CellConfig};
use binpick::granet::config::GraNetConfig;
use binpick::hw::real_cell::RealCell;
use binpick::robot::gripper_model::GripperGeometry;
use binpick::scene::SceneSet;

fn yaml_files(dir: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    files
}

/// Every `.yaml` under `dir` (relative to the repository), at any depth, sorted.
fn yaml_files_below(dir: &str) -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|x| x == "yaml") {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    walk(&Path::new(env!("CARGO_MANIFEST_DIR")).join(dir), &mut files);
    files.sort();
    files
}

#[test]
fn every_shipped_yaml_file_loads_with_the_loader_for_its_kind() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut loaded = 0;
    for dir in ["config", "scenes", "robots"] {
        for path in yaml_files_below(dir) {
            let name = path.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let result = match name.as_str() {
                "config/sim.yaml" => config::load::<CellConfig>(&path)
                    .map(|cell| assert!(cell.objects.join("index.yaml").is_file(), "{name}: object library missing"))
                    .map_err(|e| e.to_string()),
                "config/ur5_cell.yaml" => RealCell::load(&path).map(drop).map_err(|e| e.to_string()),
                "config/granet.yaml" => config::load::<GraNetConfig>(&path).map(drop).map_err(|e| e.to_string()),
                "config/dataset-train.yaml" | "config/dataset-train-shapes.yaml" => {
                    config::load::<binpick::app::dataset::DatasetSpecFile>(&path).map(drop).map_err(|e| e.to_string())
                }
                "config/calibration.yaml" => {
                    config::load::<binpick::calib::CalibrationConfig>(&path).map(drop).map_err(|e| e.to_string())
                }
                "robots/robotiq_2f85/gripper.yaml" => {
                    config::load::<GripperGeometry>(&path).map(drop).map_err(|e| e.to_string())
                }
                "scenes/objects/index.yaml" => {
                    ObjectLibrary::load(path.parent().unwrap()).map(drop).map_err(|e| e.to_string())
                }
                n if n.starts_with("scenes/") && path.parent() == Some(&root.join("scenes")) => {
                    SceneSet::load(&path).map(drop).map_err(|e| e.to_string())
                }
                _ => panic!("{name}: a shipped YAML file no test loads; name its loader here"),
            };
            result.unwrap_or_else(|e| panic!("{name}: {e}"));
            loaded += 1;
        }
    }
    assert!(loaded >= 10, "three configs, the gripper, the object index and five scene sets: {loaded}");
}

#[test]
fn every_shipped_scene_set_loads_and_names_library_objects() {
    let cell = config::load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap_or_else(|e| panic!("{e}"));
    let files = yaml_files("scenes");
    assert!(files.len() >= 5, "paper-novel, seen, similar, novel and train sets: {files:?}");
    for path in files {
        let set = SceneSet::load(&path).unwrap_or_else(|e| panic!("{e}"));
        for spec in set.expand(cell.seeds.scenes) {
            for id in &spec.objects {
                library.get(id).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            }
            if let Some(rule) = spec.sample {
                assert!(!library.ids_in(rule.split).is_empty(), "{}: split {} is empty", path.display(), rule.split);
            }
        }
    }
}

#[test]
fn evaluation_sets_have_thirty_scenes_of_five_to_ten_objects() {
    for name in ["seen", "similar", "novel"] {
        let set = SceneSet::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.yaml"))).unwrap();
        let scenes = set.expand(0);
        assert_eq!(scenes.len(), 30, "{name}");
        assert!(scenes.iter().all(|s| s.sample.is_some_and(|r| r.count == [5, 10] && r.split.to_string() == name)));
    }
}
