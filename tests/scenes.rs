//! Scene generation with the real object library: settled piles stay in the bin, and the
//! same seed gives bit-identical poses.

use binpick::assets::ObjectLibrary;
use binpick::config::{self, project_file};
use binpick::scene::{SceneSet, generate};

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
            |s: &binpick::scene::Scene| s.state.objects.iter().map(|o| (o.id.clone(), o.pose)).collect::<Vec<_>>();
        assert_eq!(poses(&scene), poses(&again), "{}: same seed, different poses", spec.name);
    }
}
