//! URDF loading: reading the file, checking the link tree and the six arm joints, building the model.

use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::Mutex;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::link_geometry::link_pieces;
use super::{BASE_LINK, DOF, FLANGE_LINK, JointInfo, LinkCollision, ModelError, RobotModel, Step};

impl RobotModel {
    /// Loads and checks a URDF: one tree of links, a `tool0` link, exactly six revolute
    /// joints, all between the root and `tool0`, and readable collision geometry.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|error| ModelError::Io { path: path.into(), error })?;
        let robot = urdf_rs::read_from_string(&text).map_err(|error| ModelError::Parse { path: path.into(), error })?;
        let tree = Tree::check(&robot, path)?;
        let to_flange = tree.path_to(FLANGE_LINK, path)?;
        let Arm { joints, steps, flange_tail } = arm_joints(&robot, &to_flange, path)?;
        let root_in_base = match tree.path_to(BASE_LINK, path) {
            Ok(to_base) => fixed_pose(&to_base, path)?.inverse(),
            Err(_) => Isometry3::identity(),
        };
        let chain = k::Chain::<f64>::from(&robot);
        let links: Vec<(String, usize)> = chain
            .iter()
            .enumerate()
            .filter_map(|(i, node)| node.link().as_ref().map(|l| (l.name.clone(), i)))
            .collect();
        let base_dir = path.parent().unwrap_or(Path::new(""));
        let mut collisions = Vec::new();
        for link in &robot.links {
            let pieces = link_pieces(link, base_dir, path)?;
            if !pieces.is_empty() {
                let index =
                    links.iter().position(|(name, _)| *name == link.name).ok_or_else(|| ModelError::Structure {
                        path: path.into(),
                        message: format!("link `{}` is not in the chain", link.name),
                    })?;
                collisions.push(LinkCollision { link: link.name.clone(), index, pieces });
            }
        }
        let mut model = Self {
            path: path.into(),
            name: robot.name.clone(),
            chain: Mutex::new(chain),
            links,
            joints,
            root_in_base,
            steps,
            link_offsets: Vec::new(),
            flange_to_tcp: Isometry3::identity(),
            flange_tail,
            collisions,
        };
        model.link_offsets = model.derive_link_offsets();
        Ok(model)
    }
}

/// The URDF's link tree, checked so that `k` (which panics or loops on broken trees) only
/// ever sees one rooted tree.
struct Tree<'a> {
    links: HashSet<&'a str>,
    /// Joint whose child each link is (absent for the root).
    parent_joint: HashMap<&'a str, &'a urdf_rs::Joint>,
}

impl<'a> Tree<'a> {
    fn check(robot: &'a urdf_rs::Robot, path: &Path) -> Result<Self, ModelError> {
        let fail = |message: String| ModelError::Structure { path: path.into(), message };
        let mut links = HashSet::new();
        for l in &robot.links {
            if !links.insert(l.name.as_str()) {
                return Err(fail(format!("link `{}` is defined twice", l.name)));
            }
        }
        let mut joint_names = HashSet::new();
        let mut parent_joint = HashMap::new();
        let mut children: HashMap<&str, Vec<&str>> = HashMap::new();
        for j in &robot.joints {
            if !joint_names.insert(j.name.as_str()) {
                return Err(fail(format!("joint `{}` is defined twice", j.name)));
            }
            for end in [&j.parent.link, &j.child.link] {
                if !links.contains(end.as_str()) {
                    return Err(fail(format!("joint `{}` names link `{end}`, which is not defined", j.name)));
                }
            }
            if let Some(other) = parent_joint.insert(j.child.link.as_str(), j) {
                return Err(fail(format!(
                    "link `{}` is the child of both `{}` and `{}`",
                    j.child.link, other.name, j.name
                )));
            }
            children.entry(j.parent.link.as_str()).or_default().push(j.child.link.as_str());
        }
        let roots: Vec<&str> =
            robot.links.iter().map(|l| l.name.as_str()).filter(|l| !parent_joint.contains_key(l)).collect();
        let [root] = roots[..] else {
            return Err(fail(format!(
                "the links do not form one tree: {} root links ({}); is a joint missing?",
                roots.len(),
                roots.join(", ")
            )));
        };
        let mut reached = HashSet::from([root]);
        let mut stack = vec![root];
        while let Some(link) = stack.pop() {
            for &child in children.get(link).into_iter().flatten() {
                if reached.insert(child) {
                    stack.push(child);
                }
            }
        }
        if reached.len() != links.len() {
            let mut cut: Vec<&str> = links.difference(&reached).copied().collect();
            cut.sort_unstable();
            return Err(fail(format!("links {} form a cycle, not reachable from root `{root}`", cut.join(", "))));
        }
        Ok(Self { links, parent_joint })
    }

    /// Joints from the root down to `link`, in order.
    fn path_to(&self, link: &str, path: &Path) -> Result<Vec<&'a urdf_rs::Joint>, ModelError> {
        if !self.links.contains(link) {
            return Err(ModelError::Structure { path: path.into(), message: format!("no link named `{link}`") });
        }
        let mut joints = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint.get(at) {
            joints.push(*j);
            at = &j.parent.link;
        }
        joints.reverse();
        Ok(joints)
    }
}

fn joint_origin(j: &urdf_rs::Joint, path: &Path) -> Result<Isometry3<f64>, ModelError> {
    let (xyz, rpy) = (&j.origin.xyz.0, &j.origin.rpy.0);
    if !xyz.iter().chain(rpy).all(|v| v.is_finite()) {
        let message = format!("origin xyz {xyz:?} rpy {rpy:?} is not finite");
        return Err(ModelError::Joint { path: path.into(), joint: j.name.clone(), message });
    }
    Ok(pose_from(xyz, rpy))
}

/// URDF origin: translation, then fixed-axis roll, pitch, yaw (as `k` reads it too).
pub(super) fn pose_from(xyz: &[f64; 3], rpy: &[f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Pose of the end of a path of fixed joints relative to its start.
fn fixed_pose(joints: &[&urdf_rs::Joint], path: &Path) -> Result<Isometry3<f64>, ModelError> {
    joints.iter().try_fold(Isometry3::identity(), |pose, j| {
        if j.joint_type != urdf_rs::JointType::Fixed {
            let message = format!("moves, but lies between the root and `{BASE_LINK}`");
            return Err(ModelError::Joint { path: path.into(), joint: j.name.clone(), message });
        }
        Ok(pose * joint_origin(j, path)?)
    })
}

/// The arm joints on the path to the flange, as checked by [`arm_joints`].
struct Arm {
    joints: Vec<JointInfo>,
    steps: [Step; DOF],
    flange_tail: Isometry3<f64>,
}

/// The six arm joints on the path to the flange, their fast-path steps, and the fixed tail.
fn arm_joints(robot: &urdf_rs::Robot, to_flange: &[&urdf_rs::Joint], path: &Path) -> Result<Arm, ModelError> {
    use urdf_rs::JointType::{Continuous, Fixed, Revolute};
    let fail =
        |j: &urdf_rs::Joint, message: String| ModelError::Joint { path: path.into(), joint: j.name.clone(), message };
    let on_path: HashSet<&str> = to_flange.iter().map(|j| j.name.as_str()).collect();
    for j in &robot.joints {
        joint_origin(j, path)?;
        if j.mimic.is_some() {
            return Err(fail(j, "mimic joints are not supported".into()));
        }
        match j.joint_type {
            Fixed => {}
            Revolute | Continuous if on_path.contains(j.name.as_str()) => {}
            Revolute | Continuous => {
                return Err(fail(j, format!("moves, but is not between the root and `{FLANGE_LINK}`")));
            }
            ref other => return Err(fail(j, format!("type {other:?} is not supported (revolute or fixed only)"))),
        }
    }
    let mut joints = Vec::new();
    let mut steps = Vec::new();
    let mut pending = Isometry3::identity();
    for j in to_flange {
        pending *= joint_origin(j, path)?;
        if j.joint_type == Fixed {
            continue;
        }
        let axis = Vector3::from(j.axis.xyz.0);
        let axis = Unit::try_new(axis, 1e-9)
            .filter(|_| axis.iter().all(|v| v.is_finite()))
            .ok_or_else(|| fail(j, format!("axis {:?} is not a direction", j.axis.xyz.0)))?;
        let (lower, upper) = match j.joint_type {
            Continuous => (f64::NEG_INFINITY, f64::INFINITY),
            _ => (j.limit.lower, j.limit.upper),
        };
        // urdf-rs reads a missing <limit> as all zeros; k then treats the joint as unlimited.
        if lower.is_nan() || upper.is_nan() || lower >= upper {
            return Err(fail(j, format!("position limits [{lower}, {upper}] are empty or missing")));
        }
        if !(j.limit.velocity > 0.0 && j.limit.velocity.is_finite()) {
            return Err(fail(j, format!("velocity limit {} is not positive", j.limit.velocity)));
        }
        joints.push(JointInfo {
            name: j.name.clone(),
            lower,
            upper,
            velocity: j.limit.velocity,
            effort: j.limit.effort,
        });
        steps.push(Step { origin: pending, axis });
        pending = Isometry3::identity();
    }
    let steps: [Step; DOF] = steps.try_into().map_err(|s: Vec<Step>| ModelError::Structure {
        path: path.into(),
        message: format!("{} revolute joints between the root and `{FLANGE_LINK}`, expected {DOF}", s.len()),
    })?;
    Ok(Arm { joints, steps, flange_tail: pending })
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;

    const TWO_LINKS: &str = r#"<robot name="t">
        <link name="a"/><link name="b"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
    </robot>"#;

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }

    #[test]
    fn broken_trees_are_errors_not_panics() {
        let dir = tempfile::tempdir().unwrap();
        let cases = [
            (TWO_LINKS.replace(r#"<link name="b"/>"#, r#"<link name="a"/>"#), "link `a` is defined twice"),
            (TWO_LINKS.replace(r#"<child link="b"/>"#, r#"<child link="c"/>"#), "names link `c`, which is not defined"),
            (TWO_LINKS.replace("</robot>", r#"<link name="c"/></robot>"#), "2 root links (a, c)"),
            (
                TWO_LINKS.replace(
                    "</robot>",
                    r#"<link name="c"/><link name="d"/>
                    <joint name="k" type="fixed"><parent link="c"/><child link="d"/></joint>
                    <joint name="l" type="fixed"><parent link="d"/><child link="c"/></joint></robot>"#,
                ),
                "links c, d form a cycle",
            ),
            (TWO_LINKS.into(), "no link named `tool0`"),
        ];
        for (text, expected) in cases {
            let path = write(dir.path(), "t.urdf", &text);
            let message = RobotModel::load(&path).unwrap_err().to_string();
            assert!(message.contains(expected) && message.contains("t.urdf"), "{message}");
        }
    }

    #[test]
    fn joints_off_the_arm_and_missing_limits_are_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let mut text = String::from(r#"<robot name="t"><link name="l0"/>"#);
        for i in 1..=6 {
            text += &format!(
                r#"<link name="l{i}"/><joint name="j{i}" type="revolute"><parent link="l{}"/><child link="l{i}"/>
                <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>"#,
                i - 1
            );
        }
        text += r#"<link name="tool0"/><joint name="f" type="fixed"><parent link="l6"/><child link="tool0"/></joint></robot>"#;
        let path = write(dir.path(), "arm.urdf", &text);
        let model = RobotModel::load(&path).unwrap();
        assert_eq!(model.joints().len(), 6);
        // No `base` link: the root is the reference frame; all axes z, so the flange stays put.
        assert!(model.flange(&[0.5; 6]).translation.vector.norm() < 1e-12);
        let limit = model.check_limits(&[0.0, 0.0, 1.5, 0.0, 0.0, 0.0]).unwrap_err().to_string();
        assert_eq!(limit, "joint 2 (j3) at 1.5000 rad is outside its limits [-1.0000, 1.0000]");

        let extra = text.replace(
            "</robot>",
            r#"<link name="x"/><joint name="side" type="revolute"><parent link="l2"/><child link="x"/>
            <limit lower="-1" upper="1" velocity="1"/></joint></robot>"#,
        );
        let no_limit = text.replacen(r#"<limit lower="-1" upper="1" velocity="1" effort="1"/>"#, "", 1);
        let five = text.replacen(r#"type="revolute""#, r#"type="fixed""#, 1);
        let prismatic = text.replacen(r#"type="revolute""#, r#"type="prismatic""#, 1);
        for (text, expected) in [
            (extra, "joint `side`: moves, but is not between the root and `tool0`"),
            (no_limit, "joint `j1`: position limits [0, 0] are empty or missing"),
            (five, "5 revolute joints between the root and `tool0`, expected 6"),
            (prismatic, "joint `j1`: type Prismatic is not supported"),
        ] {
            let message = RobotModel::load(&write(dir.path(), "arm.urdf", &text)).unwrap_err().to_string();
            assert!(message.contains(expected) && message.contains("arm.urdf"), "{message}");
        }
    }
}
