//! Kinematics at the `k` boundary: link poses, flange and TCP, `k`'s chain and Jacobian solver.

use std::sync::PoisonError;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use super::{DOF, FLANGE_LINK, ModelError, RobotModel};

impl RobotModel {
    /// World (base frame) pose of every link at `q`, in [`Self::link_names`] order. Limits
    /// are not checked: forward kinematics is defined everywhere.
    pub fn link_poses(&self, q: &[f64; DOF]) -> Vec<Isometry3<f64>> {
        let frames = self.joint_frames(q);
        self.link_offsets.iter().map(|(after, offset)| frames[*after] * offset).collect()
    }

    /// The frame after each arm joint (index 0: the root), base frame.
    fn joint_frames(&self, q: &[f64; DOF]) -> [Isometry3<f64>; DOF + 1] {
        let mut frames = [self.root_in_base; DOF + 1];
        for (k, (step, &angle)) in self.steps.iter().zip(q).enumerate() {
            frames[k + 1] = frames[k] * step.origin * UnitQuaternion::from_axis_angle(&step.axis, angle);
        }
        frames
    }

    /// Each link's moving joints and fixed offset, from `k`'s chain: the last joint whose
    /// motion moves the link, and the link's pose in that joint's frame at q = 0.
    pub(super) fn derive_link_offsets(&self) -> Vec<(usize, Isometry3<f64>)> {
        let zero = [0.0; DOF];
        let rest = self.link_poses_via_k(&zero);
        let turned: Vec<Vec<Isometry3<f64>>> = (0..DOF)
            .map(|i| {
                let mut q = zero;
                q[i] = 1.0;
                self.link_poses_via_k(&q)
            })
            .collect();
        let frames = self.joint_frames(&zero);
        (0..rest.len())
            .map(|l| {
                let moves = |i: usize| {
                    let (a, b) = (&rest[l], &turned[i][l]);
                    (a.translation.vector - b.translation.vector).norm() > 1e-9
                        || a.rotation.angle_to(&b.rotation) > 1e-9
                };
                let after = (0..DOF).rev().find(|&i| moves(i)).map_or(0, |i| i + 1);
                (after, frames[after].inverse() * rest[l])
            })
            .collect()
    }

    /// [`Self::link_poses`] through `k`'s chain.
    fn link_poses_via_k(&self, q: &[f64; DOF]) -> Vec<Isometry3<f64>> {
        // A panic elsewhere cannot leave the chain half-set: every call sets all positions.
        let chain = self.chain.lock().unwrap_or_else(PoisonError::into_inner);
        chain.set_joint_positions_unchecked(q);
        let nodes = chain.update_transforms();
        self.links.iter().map(|&(_, node)| self.root_in_base * from_k(&nodes[node])).collect()
    }

    /// `(link name, world pose)` of every link at `q`.
    pub fn fk(&self, q: &[f64; DOF]) -> Vec<(String, Isometry3<f64>)> {
        self.link_names().map(str::to_owned).zip(self.link_poses(q)).collect()
    }

    /// Pose of the flange `tool0` at `q`: six rotations and fixed transforms, no locking.
    pub fn flange(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.joint_frames(q)[DOF] * self.flange_tail
    }

    /// `k`'s Jacobian solver started at `seed`: refines an approximate solution, and serves
    /// chains without a closed form. Succeeds only within 1e-6 m and 1e-6 rad of `tool0`.
    pub fn solve_numeric(&self, tool0: &Isometry3<f64>, seed: &[f64; DOF]) -> Result<[f64; DOF], ModelError> {
        let fail = |message: String| ModelError::NoNumericSolution { path: self.path.clone(), seed: *seed, message };
        let chain = self.chain.lock().unwrap_or_else(PoisonError::into_inner);
        let end = chain.find_link(FLANGE_LINK).ok_or_else(|| fail(format!("no `{FLANGE_LINK}` link")))?;
        let arm = k::SerialChain::from_end(end);
        arm.set_joint_positions_unchecked(seed);
        arm.update_transforms();
        use k::InverseKinematicsSolver;
        let solver = k::JacobianIkSolver::new(1e-6, 1e-6, 0.5, 200);
        // `k::Error` carries `k`'s nalgebra, which stays in this module: its message leaves.
        solver.solve(&arm, &to_k(&(self.root_in_base.inverse() * tool0))).map_err(|e| fail(e.to_string()))?;
        let q = arm.joint_positions();
        Ok(std::array::from_fn(|i| q[i]))
    }

    /// Pose of the tool centre point at `q`.
    pub fn tcp(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.flange(q) * self.flange_to_tcp
    }
}

/// The one place `k`'s nalgebra 0.30 meets ours: translation and quaternion components.
fn from_k(pose: &k::Isometry3<f64>) -> Isometry3<f64> {
    let (t, q) = (&pose.translation.vector, pose.rotation.quaternion());
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::new_unchecked(Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

fn to_k(pose: &Isometry3<f64>) -> k::Isometry3<f64> {
    let (t, q) = (&pose.translation.vector, pose.rotation.quaternion());
    k::Isometry3::from_parts(
        k::Translation3::new(t.x, t.y, t.z),
        k::UnitQuaternion::new_unchecked(k::nalgebra::Quaternion::new(q.w, q.i, q.j, q.k)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::model::urdf::pose_from;

    #[test]
    fn link_poses_from_the_joint_frames_match_k() {
        let model = RobotModel::load(&crate::config::project_file("robots/ur5/ur5.urdf")).unwrap();
        let mut q = [0.0; DOF];
        for k in 0..200 {
            q = std::array::from_fn(|i| ((k * 7 + i * 13) as f64 * 0.37).sin() * 3.0 + q[i] * 0.1);
            for (fast, slow) in model.link_poses(&q).iter().zip(model.link_poses_via_k(&q)) {
                assert!((fast.translation.vector - slow.translation.vector).norm() < 1e-12, "{q:?}");
                assert!(fast.rotation.angle_to(&slow.rotation) < 1e-12, "{q:?}");
            }
        }
    }

    #[test]
    fn planner_threads_can_share_a_model() {
        fn shareable<T: Send + Sync>() {}
        shareable::<RobotModel>();
    }

    #[test]
    fn from_k_keeps_translation_and_rotation() {
        let pose = k::Isometry3::from_parts(
            k::Translation3::new(0.1, -0.2, 0.3),
            k::UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
        );
        let ours = from_k(&pose);
        let expected = pose_from(&[0.1, -0.2, 0.3], &[0.3, -1.1, 2.0]);
        assert!((ours.translation.vector - expected.translation.vector).norm() < 1e-12);
        assert!(ours.rotation.angle_to(&expected.rotation) < 1e-12);
    }
}
