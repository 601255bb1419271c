//! The shipped UR5 description (`robots/ur5/`): joints and limits as the URDF states them,
//! flange poses against the UR5 DH parameters of docs/robot.md (by hand and by an independent DH
//! product), the TCP, collision pieces per link, and clear errors for broken URDF files.

use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::path::{Path, PathBuf};

use binpick::robot::model::{ModelError, RobotModel};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

const D1: f64 = 0.089159;
const A2: f64 = -0.425;
const A3: f64 = -0.39225;
const D4: f64 = 0.10915;
const D5: f64 = 0.09465;
const D6: f64 = 0.0823;

fn urdf_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/ur5/ur5.urdf")
}

fn model() -> RobotModel {
    RobotModel::load(&urdf_path()).unwrap()
}

/// The UR5's DH chain (Hawkins 2013): T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
fn dh_flange(q: &[f64; 6]) -> Isometry3<f64> {
    let d = [D1, 0.0, 0.0, D4, D5, D6];
    let a = [0.0, A2, A3, 0.0, 0.0, 0.0];
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    (0..6).fold(Isometry3::identity(), |t, i| {
        t * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q[i])
            * Translation3::new(a[i], 0.0, d[i])
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha[i])
    })
}

fn assert_close(what: &str, got: Vector3<f64>, expected: [f64; 3]) {
    let expected = Vector3::from(expected);
    assert!((got - expected).amax() < 1e-6, "{what}: got {got:?}, expected {expected:?}");
}

/// Flange position and its x, y, z axes in the base frame.
fn assert_flange(model: &RobotModel, q: [f64; 6], p: [f64; 3], x: [f64; 3], y: [f64; 3], z: [f64; 3]) {
    let pose = model.flange(&q);
    let r = pose.rotation.to_rotation_matrix();
    assert_close(&format!("position at {q:?}"), pose.translation.vector, p);
    for (i, axis) in [x, y, z].into_iter().enumerate() {
        assert_close(&format!("axis {i} at {q:?}"), r.matrix().column(i).into_owned(), axis);
    }
}

#[test]
fn shipped_urdf_has_six_revolute_joints_with_the_package_limits() {
    let model = model();
    assert_eq!(model.name(), "ur5");
    let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    );
    // docs/robot.md: +-2 pi on every joint; this package (like the ROS 2 description) limits the
    // elbow to +-pi. The file writes them to 11 decimals (6.28318530718, 3.14159265359).
    // Velocities are the package's 3.15 / 3.2 rad/s, not exactly pi.
    let limit = [TAU, TAU, PI, TAU, TAU, TAU];
    let velocity = [3.15, 3.15, 3.15, 3.2, 3.2, 3.2];
    let effort = [150.0, 150.0, 150.0, 28.0, 28.0, 28.0];
    for (i, j) in model.joints().iter().enumerate() {
        assert!((j.lower + limit[i]).abs() < 1e-11 && (j.upper - limit[i]).abs() < 1e-11, "{j:?}");
        assert_eq!((j.velocity, j.effort), (velocity[i], effort[i]), "{}", j.name);
    }
    assert!(model.check_limits(&[6.0, -6.0, 3.0, 6.2, -6.2, 0.0]).is_ok());
    let message = model.check_limits(&[0.0, 0.0, 3.4, 0.0, 0.0, 0.0]).unwrap_err().to_string();
    assert_eq!(message, "joint 2 (elbow_joint) at 3.4000 rad is outside its limits [-3.1416, 3.1416]");
    for frame in ["world", "base_link", "base", "shoulder_link", "wrist_3_link", "ee_link", "tool0"] {
        assert!(model.link_names().any(|l| l == frame), "no link {frame}");
    }
}

#[test]
fn flange_matches_the_dh_model_at_hand_checked_configurations() {
    let model = model();
    // q = 0: the arm lies along -x. x = a2 + a3 = -0.81725; y = -(d4 + d6) = -0.19145 (wrist
    // offsets along -y); z = d1 - d5 = -0.005491. R06 = Rx(pi/2) (the alphas sum to pi/2
    // about x): flange z along -y.
    assert_flange(&model, [0.0; 6], [-0.81725, -0.19145, -0.005491], [1., 0., 0.], [0., 0., 1.], [0., -1., 0.]);
    // Shoulder pan +pi/2 turns everything about z: (x, y) -> (-y, x).
    let q = [FRAC_PI_2, 0., 0., 0., 0., 0.];
    assert_flange(&model, q, [0.19145, -0.81725, -0.005491], [0., 1., 0.], [0., 0., 1.], [1., 0., 0.]);
    // Shoulder lift -pi/2 (about z1 = -y: Ry(pi/2) about the shoulder at height d1): the arm
    // points up. (x, y, z) -> (z, y, -x) applied to the q = 0 offset (-0.81725, -0.19145,
    // -d5): (-0.09465, -0.19145, 0.81725 + d1 = 0.906409).
    let q = [0., -FRAC_PI_2, 0., 0., 0., 0.];
    assert_flange(&model, q, [-0.09465, -0.19145, 0.906409], [0., 0., -1.], [1., 0., 0.], [0., -1., 0.]);
    // The cell's home (0, -90, 90, -90, -90, 0) deg: upper arm up to the elbow at z = d1 +
    // 0.425 = 0.514159, forearm back along -x to x = a3 = -0.39225, d4 along -y, d5 along
    // -x (x = -0.4869), d6 down (z = 0.514159 - 0.0823 = 0.431859); flange z points down.
    let home = [0., -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, 0.];
    assert_flange(&model, home, [-0.4869, -0.10915, 0.431859], [0., 1., 0.], [1., 0., 0.], [0., 0., -1.]);
    // Wrist 2 +pi/2 turns the last link about the wrist 2 axis (-z through (a2 + a3, -d4)):
    // the d6 offset (0, -d6, 0) becomes (-d6, 0, 0): x = -0.81725 - 0.0823 = -0.89955.
    let q = [0., 0., 0., 0., FRAC_PI_2, 0.];
    assert_flange(&model, q, [-0.89955, -0.10915, -0.005491], [0., -1., 0.], [0., 0., 1.], [-1., 0., 0.]);
    // Wrist 3 +pi/2 only turns the flange about its own z (-y): R = Rx(pi/2) Rz(pi/2).
    let q = [0., 0., 0., 0., 0., FRAC_PI_2];
    assert_flange(&model, q, [-0.81725, -0.19145, -0.005491], [0., 0., 1.], [-1., 0., 0.], [0., -1., 0.]);
}

#[test]
fn flange_fast_path_fk_and_dh_agree_everywhere() {
    let model = model();
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..200 {
        let q: [f64; 6] = std::array::from_fn(|_| {
            // xorshift: a deterministic spread over [-2 pi, 2 pi].
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 * PI - 2.0 * PI
        });
        let dh = dh_flange(&q);
        let fast = model.flange(&q);
        let tool0 = model.fk(&q).into_iter().find(|(l, _)| l == "tool0").unwrap().1;
        for pose in [fast, tool0] {
            assert!((pose.translation.vector - dh.translation.vector).amax() < 1e-6, "{q:?}");
            assert!(pose.rotation.angle_to(&dh.rotation) < 1e-6, "{q:?}");
        }
    }
}

#[test]
fn every_link_pose_follows_its_joint() {
    let model = model();
    let poses = model.fk(&[0.0; 6]);
    let at = |link: &str| poses.iter().find(|(l, _)| l == link).unwrap().1.translation.vector;
    // The URDF's base_link is the controller's base turned by pi about z; both at the origin.
    assert_close("base_link", at("base_link"), [0.0, 0.0, 0.0]);
    assert_close("shoulder", at("shoulder_link"), [0.0, 0.0, D1]);
    // ur_description's link frames sit on the joint axes, offset along y by the shoulder
    // (0.13585) and elbow (0.1197) offsets; in the base frame those point along -y.
    assert_close("upper arm", at("upper_arm_link"), [0.0, -0.13585, D1]);
    assert_close("forearm", at("forearm_link"), [A2, -0.13585 + 0.1197, D1]);
    assert_close("wrist 1", at("wrist_1_link"), [A2 + A3, -D4 + 0.093, D1]);
    assert_close("wrist 2", at("wrist_2_link"), [A2 + A3, -D4, D1]);
    assert_close("wrist 3", at("wrist_3_link"), [A2 + A3, -D4, D1 - D5]);
}

#[test]
fn tcp_is_the_flange_times_the_configured_offset() {
    let cell = binpick::config::load_cell(None).unwrap();
    let model = RobotModel::from_cell(&cell).unwrap();
    let home = cell.robot.home_deg.map(f64::to_radians);
    // Home flange (-0.4869, -0.10915, 0.431859) with z down; the 2F-85 TCP is 0.15 m along it.
    assert_close("tcp", model.tcp(&home).translation.vector, [-0.4869, -0.10915, 0.281859]);
    assert_eq!(model.flange_to_tcp().translation.vector, Vector3::new(0.0, 0.0, 0.15));
}

#[test]
fn every_arm_link_has_convex_pieces_near_its_origin() {
    let model = model();
    let with_pieces: Vec<&str> = model.collisions().iter().map(|c| c.link.as_str()).collect();
    let arm = [
        "base_link",
        "shoulder_link",
        "upper_arm_link",
        "forearm_link",
        "wrist_1_link",
        "wrist_2_link",
        "wrist_3_link",
    ];
    for link in arm {
        assert!(with_pieces.contains(&link), "{link} has no collision pieces");
    }
    let names: Vec<&str> = model.link_names().collect();
    let poses = model.link_poses(&[0.0; 6]);
    for c in model.collisions() {
        assert_eq!(names[c.index], c.link);
        assert!(!c.pieces.is_empty(), "{}", c.link);
        let mut centroid = Vector3::zeros();
        let mut count = 0.0;
        for piece in &c.pieces {
            assert!(piece.len() >= 4, "{}: a piece of {} points", c.link, piece.len());
            for p in piece {
                assert!(p.coords.norm() < 0.5, "{}: point {p:?} is {} m from the link origin", c.link, p.coords.norm());
                centroid += (poses[c.index] * p.cast::<f64>()).coords;
                count += 1.0;
            }
        }
        // The meshes sit where the links are: at q = 0 the upper arm spans x 0 .. a2, the
        // forearm a2 .. a2 + a3 (so their centres are near the middles, -0.21 and -0.62).
        let centre = centroid / count;
        match c.link.as_str() {
            "upper_arm_link" => assert!((centre.x - A2 / 2.0).abs() < 0.08, "upper arm centre {centre:?}"),
            "forearm_link" => assert!((centre.x - (A2 + A3 / 2.0)).abs() < 0.08, "forearm centre {centre:?}"),
            _ => {}
        }
    }
    // One hull would fill the elbow's crook: the long links need a few pieces.
    for link in ["upper_arm_link", "forearm_link"] {
        let pieces = model.collisions().iter().find(|c| c.link == link).unwrap().pieces.len();
        assert!(pieces >= 3, "{link} has {pieces} pieces");
    }
}

/// Writes `text` into a temporary copy of the description folder (so mesh paths resolve).
fn broken(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("collision")).unwrap();
    for entry in std::fs::read_dir(urdf_path().with_file_name("collision")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.path().join("collision").join(entry.file_name())).unwrap();
    }
    let path = dir.path().join("ur5.urdf");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

fn load_error(text: &str) -> String {
    let (_dir, path) = broken(text);
    let error = RobotModel::load(&path).unwrap_err();
    let message = error.to_string();
    assert!(message.contains(&path.display().to_string()), "error does not name the file: {message}");
    message
}

#[test]
fn broken_urdf_files_are_clear_errors() {
    let text = std::fs::read_to_string(urdf_path()).unwrap();
    assert!(load_error(&text[..text.len() / 2]).contains("not a valid URDF"));

    let start = text.find(r#"<joint name="elbow_joint""#).unwrap();
    let end = start + text[start..].find("</joint>").unwrap() + "</joint>".len();
    let no_elbow = format!("{}{}", &text[..start], &text[end..]);
    let message = load_error(&no_elbow);
    assert!(
        message.contains("2 root links (forearm_link, world)")
            || message.contains("2 root links (world, forearm_link)")
    );
    assert!(message.contains("is a joint missing?"), "{message}");

    let message = load_error(&text.replace("collision/forearm_link.ply", "collision/nothing.ply"));
    assert!(message.contains("link `forearm_link`") && message.contains("nothing.ply"), "{message}");

    let message = load_error(&text.replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#));
    assert!(message.contains("joint `shoulder_lift_joint`: axis [0.0, 0.0, 0.0] is not a direction"), "{message}");

    let missing = Path::new("/nonexistent/ur5.urdf");
    let error = RobotModel::load(missing).unwrap_err();
    assert!(
        matches!(error, ModelError::Io { .. }) && error.to_string().starts_with("/nonexistent/ur5.urdf: cannot read")
    );
}
