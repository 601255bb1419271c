//! The simulated scanner against scenes whose geometry the tests know exactly, and the
//! cloud pictures.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use binpick::config::{CellConfig, load_cell};
use binpick::geometry::shapes::{cuboid, ellipsoid};
use binpick::geometry::{BACKGROUND, PointCloud, TriMesh};
use binpick::render::{ColourBy, RenderError, render_cloud_png};
use binpick::sim::{ScanError, ScanObject, SimScanner};

/// The default cell at a quarter of the pixels (same field of view).
fn cell() -> CellConfig {
    let mut cell = load_cell(None).expect("embedded cell config");
    cell.scanner.resolution = [516, 386];
    cell
}

fn pose(xyz: [f64; 3], scaled_axis: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_scaled_axis(Vector3::from(scaled_axis)),
    )
}

/// Four objects in the bin (floor top at z = 0.01), one tilted and one on another.
fn meshes() -> [TriMesh; 3] {
    [cuboid([0.04, 0.03, 0.02], [0.0; 3]), ellipsoid([0.04, 0.03, 0.025], 24, 16), cuboid([0.02, 0.02, 0.06], [0.0; 3])]
}

fn objects(m: &[TriMesh; 3]) -> Vec<ScanObject<'_>> {
    vec![
        ScanObject { mesh: &m[0], pose: pose([0.40, -0.06, 0.03], [0.0, 0.0, 0.4]), label: 1 },
        ScanObject { mesh: &m[1], pose: pose([0.55, 0.05, 0.04], [0.3, 0.2, 1.0]), label: 2 },
        ScanObject { mesh: &m[2], pose: pose([0.62, -0.07, 0.07], [0.5, 0.0, 0.0]), label: 3 },
        ScanObject { mesh: &m[1], pose: pose([0.40, -0.06, 0.075], [0.0, 0.0, -0.7]), label: 4 },
    ]
}

/// Closest point on triangle `abc` to `p` (Ericson, Real-Time Collision Detection 5.1.5).
fn closest_on_triangle(p: Vector3<f64>, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>) -> Vector3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

fn distance_to_mesh(p: &Point3<f32>, object: &ScanObject) -> f64 {
    let local = object.pose.inverse_transform_point(&p.cast::<f64>()).coords;
    (0..object.mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = object.mesh.corners(t).map(|v| v.coords.cast::<f64>());
            (local - closest_on_triangle(local, a, b, c)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// Distance from `p` to the nearest of the table top and the bin's slabs.
fn distance_to_background(p: &Point3<f32>, cell: &CellConfig) -> f64 {
    let p = p.cast::<f64>();
    let box_distance = |local: Point3<f64>, half: Vector3<f64>, centre: Point3<f64>| {
        ((local - centre).abs() - half).sup(&Vector3::zeros()).norm()
    };
    let t = &cell.table;
    let table = box_distance(
        p,
        Vector3::new(t.size[0] / 2.0, t.size[1] / 2.0, t.thickness / 2.0),
        Point3::new(t.centre_xy[0], t.centre_xy[1], t.top_z - t.thickness / 2.0),
    );
    let local = cell.bin.isometry().inverse_transform_point(&p);
    cell.bin.slabs().into_iter().map(|(half, centre)| box_distance(local, half, centre)).fold(table, f64::min)
}

fn camera_origin(cell: &CellConfig) -> Point3<f32> {
    Point3::from(cell.scanner.isometry().translation.vector.cast::<f32>())
}

#[test]
fn points_lie_on_their_labelled_surface() {
    let m = meshes();
    let objects = objects(&m);
    for sigma in [0.0, 5e-4] {
        let mut cell = cell();
        cell.scanner.depth_noise_sigma = sigma;
        let cloud = SimScanner::new(&cell).capture(&objects, 3).unwrap();
        let labels = cloud.labels.as_ref().unwrap();
        assert!(cloud.len() > 100_000 && cloud.channels_consistent(), "{} points", cloud.len());
        for label in 0..=4 {
            assert!(labels.iter().filter(|&&l| l == label).count() > 100, "label {label} is barely seen");
        }
        // f32 coordinates at about 1 m limit the noise-free case.
        let tolerance = 4.0 * sigma + 2e-5;
        let distances: Vec<f64> = cloud
            .points
            .iter()
            .zip(labels)
            .map(|(p, &label)| match label {
                BACKGROUND => distance_to_background(p, &cell),
                l => distance_to_mesh(p, &objects[(l - 1) as usize]),
            })
            .collect();
        let worst = distances.iter().copied().fold(0.0, f64::max);
        assert!(worst <= tolerance, "sigma {sigma}: a point is {worst} m off its surface");
        if sigma > 0.0 {
            // The noise is really there: a fair share of points sit over 1 sigma off.
            let off = distances.iter().filter(|&&d| d > sigma).count();
            assert!(off as f64 > 0.05 * cloud.len() as f64, "sigma {sigma}: only {off} points show noise");
        }
    }
}

#[test]
fn points_come_in_row_major_pixel_order() {
    let m = meshes();
    let cell = cell();
    let cloud = SimScanner::new(&cell).capture(&objects(&m), 3).unwrap();
    let to_camera = cell.scanner.isometry().inverse();
    let camera = cell.scanner.camera();
    let pixels: Vec<(i64, i64)> = cloud
        .points
        .iter()
        .map(|p| {
            let (u, v) = camera.project(&(to_camera * p.cast::<f64>())).unwrap();
            (v.round() as i64, u.round() as i64)
        })
        .collect();
    assert!(pixels.windows(2).all(|w| w[0] < w[1]), "pixels repeat or go backwards");
}

#[test]
fn normals_are_unit_and_face_the_camera() {
    let m = meshes();
    // Inward-wound triangles as well: normals follow the camera, not the winding.
    let mut inside_out = cuboid([0.03, 0.02, 0.02], [0.0; 3]);
    inside_out.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let mut scene = objects(&m);
    scene.push(ScanObject { mesh: &inside_out, pose: pose([0.6, 0.08, 0.03], [0.0, 0.0, 0.3]), label: 5 });
    let cell = cell();
    let cloud = SimScanner::new(&cell).capture(&scene, 3).unwrap();
    assert!(cloud.labels.as_ref().unwrap().contains(&5));
    let camera = camera_origin(&cell);
    for (p, n) in cloud.points.iter().zip(cloud.normals.as_ref().unwrap()) {
        assert!((n.norm() - 1.0).abs() < 1e-5, "normal {n} at {p} is not unit");
        assert!(n.dot(&(p - camera)) < 0.0, "normal {n} at {p} faces away from the camera");
    }
}

/// Whether the segment `a`-`b` passes through the axis-aligned box `[lo, hi]`.
fn segment_hits_box(a: Vector3<f64>, b: Vector3<f64>, lo: Vector3<f64>, hi: Vector3<f64>) -> bool {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let d = b - a;
    for k in 0..3 {
        let (p, q) = ((lo[k] - a[k]) / d[k], (hi[k] - a[k]) / d[k]);
        t0 = t0.max(p.min(q));
        t1 = t1.min(p.max(q));
    }
    t0 <= t1
}

#[test]
fn projector_shadow_removes_points_the_camera_sees() {
    let cell = cell();
    let scanner = SimScanner::new(&cell);
    let half = [0.03f32, 0.03, 0.1];
    let tower = cuboid(half, [0.0; 3]);
    let occluder = [ScanObject { mesh: &tower, pose: pose([0.5, 0.0, 0.11], [0.0; 3]), label: 1 }];
    let centre = Vector3::new(0.5, 0.0, 0.11);
    let grown = |m: f64| {
        let h = Vector3::new(half[0] as f64 + m, half[1] as f64 + m, half[2] as f64 + m);
        (centre - h, centre + h)
    };
    let camera = camera_origin(&cell).coords.cast::<f64>();
    let projector = cell.scanner.projector_position().coords;
    let floor_points = |cloud: &PointCloud| -> Vec<Vector3<f64>> {
        let labels = cloud.labels.as_ref().unwrap();
        cloud
            .points
            .iter()
            .zip(labels)
            .filter(|(p, l)| **l == BACKGROUND && (p.z - 0.01).abs() < 0.003)
            .map(|(p, _)| p.coords.cast::<f64>())
            .collect()
    };
    // Floor points the tower hides from the projector only (2 mm margins against the noise).
    let (inner_lo, inner_hi) = grown(-0.002);
    let (outer_lo, outer_hi) = grown(0.002);
    let shadowed = |p: &Vector3<f64>| segment_hits_box(*p, projector, inner_lo, inner_hi);
    let seen = |p: &Vector3<f64>| !segment_hits_box(*p, camera, outer_lo, outer_hi);

    let open = floor_points(&scanner.capture(&[], 1).unwrap());
    let expected = open.iter().filter(|p| shadowed(p) && seen(p)).count();
    assert!(expected > 200, "the test scene should put {expected} seen floor points in the shadow");

    let cloud = scanner.capture(&occluder, 1).unwrap();
    let floor = floor_points(&cloud);
    let in_shadow = floor.iter().filter(|p| shadowed(p)).count();
    assert_eq!(in_shadow, 0, "{in_shadow} floor points lie in the tower's projector shadow");
    // The floor on the projector side of the tower is still there, and so is the tower.
    let beside = floor.iter().filter(|p| p.x > 0.54 && p.x < 0.6 && p.y.abs() < 0.02).count();
    assert!(beside > 100, "only {beside} floor points beside the tower");
    assert!(cloud.labels.unwrap().contains(&1));
}

#[test]
fn same_seed_same_cloud_whatever_the_threads() {
    let m = meshes();
    let objects = objects(&m);
    let scanner = SimScanner::new(&cell());
    let a = scanner.capture(&objects, 11).unwrap();
    let b = scanner.capture(&objects, 11).unwrap();
    assert_eq!(a, b);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let single = pool.install(|| scanner.capture(&objects, 11).unwrap());
    assert_eq!(a, single, "one thread gives another cloud");
    let other = scanner.capture(&objects, 12).unwrap();
    assert_eq!(other.labels, a.labels, "the seed moves points, it does not change what is seen");
    let moved = a.points.iter().zip(&other.points).filter(|(p, q)| p != q).count();
    assert!(moved > a.len() / 2, "a different seed moved only {moved} of {} points", a.len());
}

#[test]
fn working_range_clips_near_and_far() {
    let mut cell = cell();
    cell.scanner.depth_noise_sigma = 0.0;
    let camera = camera_origin(&cell);
    let tower = cuboid([0.03, 0.03, 0.12], [0.0; 3]);
    // Top at z = 0.25, 0.75 m from the camera.
    let objects = [ScanObject { mesh: &tower, pose: pose([0.5, 0.0, 0.13], [0.0; 3]), label: 1 }];
    let in_footprint = |p: &Point3<f32>| (p.x - 0.5).abs() < 0.025 && p.y.abs() < 0.025;

    let full = SimScanner::new(&cell).capture(&objects, 1).unwrap();
    assert!(full.points.iter().filter(|p| p.z < 0.005).count() > 10_000, "the table is seen");
    assert!(full.points.iter().filter(|p| in_footprint(p)).count() > 50, "the tower top is seen");

    cell.scanner.range = [0.8, 0.95];
    let clipped = SimScanner::new(&cell).capture(&objects, 1).unwrap();
    for p in &clipped.points {
        let d = (p - camera).norm();
        assert!((0.8..=0.95).contains(&d), "point {p} is {d} m away, outside the range");
        // The tower top is too near, and it still hides the floor behind it.
        assert!(!in_footprint(p), "point {p} seen through a too-near surface");
    }
    // The bin rim (z = 0.16, about 0.85 m away) stays.
    assert!(clipped.points.iter().filter(|p| (p.z - 0.16).abs() < 1e-3).count() > 100);
}

#[test]
fn grazing_views_drop_out() {
    let m = meshes();
    let objects = objects(&m);
    let mut cell = cell();
    let camera = camera_origin(&cell);
    let wide = SimScanner::new(&cell).capture(&objects, 1).unwrap();
    cell.scanner.grazing_limit_deg = 12.0;
    let narrow = SimScanner::new(&cell).capture(&objects, 1).unwrap();
    assert!(narrow.len() > 1000 && narrow.len() < wide.len() / 2, "{} of {} points", narrow.len(), wide.len());
    for (p, n) in narrow.points.iter().zip(narrow.normals.as_ref().unwrap()) {
        let angle = (-n.dot(&(p - camera).normalize())).acos().to_degrees();
        assert!(angle <= 12.01, "point {p} seen at {angle} deg from its normal");
    }
}

#[test]
fn bad_objects_are_errors() {
    let scanner = SimScanner::new(&cell());
    let mut mesh = cuboid([0.02; 3], [0.0; 3]);
    let background = [ScanObject { mesh: &mesh, pose: pose([0.5, 0.0, 0.05], [0.0; 3]), label: BACKGROUND }];
    assert!(matches!(scanner.capture(&background, 1), Err(ScanError::BadObject { index: 0, .. })));
    mesh.triangles.push([0, 1, 42]);
    let broken = [ScanObject { mesh: &mesh, pose: pose([0.5, 0.0, 0.05], [0.0; 3]), label: 1 }];
    let message = scanner.capture(&broken, 1).unwrap_err().to_string();
    assert!(message.contains("42") && message.contains("label 1"), "{message}");
}

#[test]
fn render_writes_two_panel_png_of_requested_size() {
    let m = meshes();
    let cloud = SimScanner::new(&cell()).capture(&objects(&m), 1).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scan.png");
    render_cloud_png(&path, &cloud, ColourBy::Label, [640, 240]).unwrap();
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!((info.width, info.height, info.color_type), (640, 240, png::ColorType::Rgb));
    // Both panels show points: pixels coloured like object labels, not paper or grey.
    let coloured = |x0: usize, x1: usize| {
        (0..240)
            .flat_map(|y| (x0..x1).map(move |x| (y * 640 + x) * 3))
            .filter(|&i| {
                let [r, g, b] = [rgb[i], rgb[i + 1], rgb[i + 2]].map(i32::from);
                (r - g).abs().max((g - b).abs()).max((r - b).abs()) > 40
            })
            .count()
    };
    assert!(coloured(0, 320) > 500 && coloured(320, 640) > 500, "{} / {}", coloured(0, 320), coloured(320, 640));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "a temporary file was left behind");
}

#[test]
fn render_rejects_empty_cloud_and_bad_size() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.png");
    let err = render_cloud_png(&path, &PointCloud::default(), ColourBy::Auto, [640, 240]).unwrap_err();
    assert!(matches!(err, RenderError::EmptyCloud { .. }) && err.to_string().contains("empty.png"), "{err}");
    let cloud = PointCloud::from_points(vec![Point3::origin()]);
    let err = render_cloud_png(&path, &cloud, ColourBy::Height, [640, 0]).unwrap_err();
    assert!(err.to_string().contains("640 x 0"), "{err}");
    assert!(!path.exists());
}

#[test]
fn the_scanner_port_sees_the_rigs_world_with_each_capture_seeded_like_the_scene() {
    use binpick::assets::ObjectLibrary;
    use binpick::cell::Scanner;
    use binpick::robot::model::RobotModel;
    use binpick::scene::SceneSet;
    use binpick::sim::gripper::GripperSpec;
    use binpick::sim::rig::SimRig;
    use binpick::sim::rig_scanner::SimScannerPort;
    use binpick::sim::settle::generate;

    let cell = cell();
    let library = ObjectLibrary::load(&cell.objects).unwrap();
    let set = SceneSet::load(&binpick::config::project_file("scenes/paper-novel.yaml")).unwrap();
    let scene = generate(&cell, &library, &set.expand(cell.seeds.scenes)[0]).unwrap();
    let scanner = SimScanner::new(&cell);
    let expected: Vec<PointCloud> = (0..2)
        .map(|i| scanner.capture(&scene.scan_objects().unwrap(), scene.capture_seed(&cell, i)).unwrap())
        .collect();
    let home = cell.robot.home_deg.map(f64::to_radians);
    let spec = GripperSpec::from_cell(&cell).unwrap();
    let rig = SimRig::new(scene.world, RobotModel::from_cell(&cell).unwrap(), &home, spec).unwrap();
    let (rig, _arm, _gripper) = rig.into_ports();
    let mut port = SimScannerPort::new(rig, &cell, scene.models, scene.state.seed);
    let first = port.capture().unwrap();
    assert_eq!(first.cloud, expected[0], "the objects where the rig left them, with the scene's first seed");
    assert_eq!(port.capture().unwrap().cloud, expected[1], "the second capture gets the second seed");
    assert!((first.viewpoint - Point3::from(cell.scanner.isometry().translation.vector)).norm() < 1e-12);
}
