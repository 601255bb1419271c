//! Scene generation with the real object library: settled piles stay in the bin, and the
//! same seed gives bit-identical poses.

use binpick::assets::ObjectLibrary;
use binpick::config::{self, project_file};
use binpick::scene::SceneSet;
use binpick::sim::settle::generate;

#[test]
fn paper_novel_scenes_settle_in_the_bin_and_repeat_exactly() {
    let cell = config::load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let set = SceneSet::load(&project_file("scenes/paper-novel.yaml")).unwrap();
    let specs = set.expand(cell.seeds.scenes);
    assert_eq!(specs.len(), 4);
    for spec in &specs {
        let scene = generate(&cell, &library, spec).unwrap_or_else(|e| panic!("{}: {e}", spec.name));
        let count = scene.state.objects.len() + scene.state.lost.len();
        assert!((3..=5).contains(&count), "{}: {count} objects", spec.name);
        assert!(scene.state.objects.len() >= 3, "{}: lost {:?}", spec.name, scene.state.lost);
        for o in &scene.state.objects {
            let p = o.pose.isometry().translation.vector.into();
            assert!(cell.bin.contains(&p, 0.0, 0.15), "{}: {} rests at {p}", spec.name, o.id);
        }
        let again = generate(&cell, &library, spec).unwrap();
        let poses =
            |s: &binpick::sim::Scene| s.state.objects.iter().map(|o| (o.id.clone(), o.pose)).collect::<Vec<_>>();
        assert_eq!(poses(&scene), poses(&again), "{}: same seed, different poses", spec.name);
    }
}

#[test]
fn scanning_a_real_scene_repeats_exactly_and_labels_only_its_objects() {
    let cell = config::load_cell(None).unwrap();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let set = SceneSet::load(&project_file("scenes/seen.yaml")).unwrap();
    let spec = set.find(None, 0).unwrap();
    let scene = generate(&cell, &library, &spec).unwrap();
    let scanner = binpick::sim::SimScanner::new(&cell);
    let seed = scene.capture_seed(&cell, 0);
    assert_ne!(seed, scene.capture_seed(&cell, 1), "captures of one scene get their own noise");
    let cloud = scanner.capture(&scene.scan_objects().unwrap(), seed).unwrap();
    let again = generate(&cell, &library, &spec).unwrap();
    assert_eq!(cloud, scanner.capture(&again.scan_objects().unwrap(), again.capture_seed(&cell, 0)).unwrap());
    let labels = cloud.labels.as_ref().unwrap();
    let placed: Vec<u32> = scene.state.objects.iter().map(|o| o.label).collect();
    assert!(labels.iter().all(|l| *l == binpick::geometry::BACKGROUND || placed.contains(l)));
    // A pile seen from above: most of its objects show, and objects cover a fair part of the bin.
    let seen = placed.iter().filter(|l| labels.iter().filter(|x| x == l).count() > 50).count();
    assert!(seen * 2 > placed.len(), "only {seen} of {} objects visible", placed.len());
    let on_objects = labels.iter().filter(|&&l| l != binpick::geometry::BACKGROUND).count();
    assert!(on_objects > 20_000, "{on_objects} object points");
    // Points are where the bin is: no object point far outside its footprint (objects
    // resting in the bin may lean out over the rim).
    for (p, l) in cloud.points.iter().zip(labels) {
        if *l != binpick::geometry::BACKGROUND {
            assert!(cell.bin.contains(&p.cast(), 0.05, 0.3), "object point {p} outside the bin");
        }
    }
}
