//! Every shipped YAML file loads and validates, and the shipped scene sets generate.

use std::path::{Path, PathBuf};

use binpick::assets::ObjectLibrary;
use binpick::config::{self, CellConfig};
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

#[test]
fn every_shipped_cell_config_loads() {
    let configs: Vec<PathBuf> = yaml_files("config").into_iter().filter(|p| p.ends_with("sim.yaml")).collect();
    assert!(!configs.is_empty());
    for path in configs {
        let cell: CellConfig = config::load(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(cell.objects.join("index.yaml").is_file(), "{}: object library missing", path.display());
    }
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
