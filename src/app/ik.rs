//! `binpick ik`: every joint solution of the UR5 for a tool pose, and the one chosen.

use std::path::Path;

use super::Error;

/// Which frame `--pose` gives.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum IkFrame {
    /// The gripper's TCP, between the pads.
    Tcp,
    /// The arm's flange (tool0).
    Flange,
}

/// A pose given on the command line as x y z (m) roll pitch yaw (degrees); clap ensures six.
pub(crate) fn pose_arg(v: &[f64]) -> nalgebra::Isometry3<f64> {
    crate::geometry::PoseSpec { xyz: [v[0], v[1], v[2]], rpy_deg: [v[3], v[4], v[5]] }.isometry()
}

/// Prints every IK solution for a pose and the one the planner would choose.
pub fn ik(pose: &[f64], frame: IkFrame, near_deg: Option<&[f64]>, config: Option<&Path>) -> Result<(), Error> {
    let cell = crate::config::load_cell(config)?;
    let model = crate::robot::model::RobotModel::from_cell(&cell)?;
    let ur5 = crate::robot::ik::Ur5::new(model.joint_range());
    let target = pose_arg(pose);
    let tool0 = match frame {
        IkFrame::Tcp => target * model.flange_to_tcp().inverse(),
        IkFrame::Flange => target,
    };
    let near: [f64; 6] = match near_deg {
        Some(q) => std::array::from_fn(|i| q[i].to_radians()),
        None => cell.robot.home_deg.map(f64::to_radians),
    };
    let solutions = ur5.inverse(&tool0, &near);
    if solutions.is_empty() {
        let t = tool0.translation.vector;
        return Err(Error::Unreachable { x: t.x, y: t.y, z: t.z });
    }
    let best = ur5.best(&tool0, &near);
    println!("{} solutions (degrees, joints shoulder_pan .. wrist_3):", solutions.len());
    for q in solutions.as_slice() {
        let mark = if Some(*q) == best { "  <- chosen (nearest, away from singularities)" } else { "" };
        println!("  {}{mark}", q.map(|v| format!("{:8.2}", v.to_degrees())).join(" "));
    }
    Ok(())
}
