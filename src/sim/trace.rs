//! A physics trace of one pick: per simulation step, the phase, the fingers, the pads'
//! contacts, the grip's friction and load, and where the traced object sits relative to the
//! TCP. Written as CSV (`binpick plan --scene ... --trace DIR`); `plot::write_trace_png` draws
//! the object's slip over time with the phases marked.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;

use super::gripper::SimGripper;
use super::world::CellWorld;
use crate::atomic_file::{WriteError, write_bytes};

/// Which part of a pick a step belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Moving to the grasp, gripper open.
    Approach,
    /// Closing at the grasp.
    Close,
    /// Lifting and carrying to the drop zone, gripper closed.
    Carry,
    /// Opening over the drop zone.
    Open,
    /// Moving back home after the release.
    Return,
}

impl Phase {
    /// The phase as the CSV writes it.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Approach => "approach",
            Phase::Close => "close",
            Phase::Carry => "carry",
            Phase::Open => "open",
            Phase::Return => "return",
        }
    }
}

/// One simulation step.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TraceRow {
    /// Simulated time since the trace began, s.
    pub t: f64,
    /// The pick's phase.
    pub phase: Phase,
    /// Inner distance between the pads, m.
    pub opening: f64,
    /// The gripper's own account (the Robotiq's OBJ).
    pub status: String,
    /// Per pad (+y, -y): rapier contact points.
    pub pad_points: [usize; 2],
    /// Per pad (+y, -y): the contacts' normal force (N).
    pub pad_force: [f64; 2],
    /// Per pad: the objects it touches, by label.
    pub pad_objects: [Vec<u32>; 2],
    /// The object traced (the gripped one, else the one the pads last touched).
    pub object: Option<u32>,
    /// Its centre of mass in the TCP frame (m).
    pub object_in_tcp: Option<[f64; 3]>,
    /// Its displacement in the TCP frame since the fingers stopped on it (m), until the gripper opens.
    pub slip: Option<f64>,
    /// Its rotation in the TCP frame since the fingers stopped on it (rad), until the gripper opens.
    pub turn: Option<f64>,
    /// The grip, when the pads hold the object by friction.
    pub grip: Option<super::gripper::grip::GripTrace>,
}

/// The trace being recorded.
#[derive(Debug, Default)]
pub struct PickTrace {
    /// One row per simulation step, in order.
    pub rows: Vec<TraceRow>,
    phase: Option<Phase>,
    object: Option<u32>,
    /// The traced object in the TCP frame when the fingers stopped on it.
    reference: Option<Isometry3<f64>>,
    time: f64,
}

impl PickTrace {
    /// An empty trace, no phase set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Steps recorded from now on belong to `phase`.
    pub fn set_phase(&mut self, phase: Phase) {
        self.phase = Some(phase);
    }

    /// Records the step just taken.
    pub fn record(&mut self, world: &CellWorld, gripper: &SimGripper) {
        self.time += world.time_step();
        let pads = gripper.pad_contacts();
        let grip = gripper.grip(world);
        let touched = pads[0].objects.iter().chain(&pads[1].objects).next().copied();
        if let Some(label) = grip.as_ref().map(|g| g.label).or(touched)
            && self.object != Some(label)
        {
            self.object = Some(label);
            self.reference = None;
        }
        let tcp = gripper.tcp();
        let in_tcp = self.object.and_then(|l| world.object_pose(l).ok()).map(|p| tcp.inverse() * p);
        let stopped = gripper.status() == crate::cell::ObjectStatus::Holding;
        if self.reference.is_none() && stopped {
            self.reference = in_tcp;
        }
        let holding = matches!(self.phase, Some(Phase::Close | Phase::Carry));
        let (slip, turn) = match (self.reference, in_tcp) {
            (Some(r), Some(now)) if holding => {
                let d = r.inverse() * now;
                (Some(d.translation.vector.norm()), Some(d.rotation.angle()))
            }
            _ => (None, None),
        };
        self.rows.push(TraceRow {
            t: self.time,
            phase: self.phase.unwrap_or(Phase::Approach),
            opening: gripper.opening(),
            status: format!("{:?}", gripper.status()),
            pad_points: [pads[0].points, pads[1].points],
            pad_force: [pads[0].force, pads[1].force],
            pad_objects: [pads[0].objects.clone(), pads[1].objects.clone()],
            object: self.object,
            object_in_tcp: in_tcp.map(|p| p.translation.vector.into()),
            slip,
            turn,
            grip,
        });
    }

    /// Writes the trace as CSV to `dir/name` (the folder created if missing);
    /// `plot::write_trace_png` draws it.
    pub fn write_csv(&self, dir: &Path, name: &str) -> Result<(), WriteError> {
        std::fs::create_dir_all(dir).map_err(|error| WriteError { path: dir.to_path_buf(), error })?;
        write_bytes(&dir.join(name), self.csv().as_bytes())
    }

    fn csv(&self) -> String {
        let mut out = String::from(
            "t_s,phase,opening_mm,status,pad_points_plus,pad_points_minus,pad_force_plus_n,pad_force_minus_n,\
             pad_objects_plus,pad_objects_minus,\
             object,object_x_mm,object_y_mm,object_z_mm,slip_mm,turn_deg,grip_friction,grip_capacity_n,\
             grip_capacity_nm,load_approach_n,load_across_n,load_torsion_nm,utilisation,patch_area_plus_mm2,\
             patch_area_minus_mm2,torsion_arm_plus_mm,torsion_arm_minus_mm\n",
        );
        let opt = |v: Option<f64>, scale: f64| v.map_or(String::new(), |v| format!("{:.4}", v * scale));
        for r in &self.rows {
            let p = r.object_in_tcp;
            let _ = write!(
                out,
                "{:.4},{},{:.3},{},{},{},{:.2},{:.2},{},{},{},{},{},{},{},{},",
                r.t,
                r.phase.name(),
                r.opening * 1e3,
                r.status,
                r.pad_points[0],
                r.pad_points[1],
                r.pad_force[0],
                r.pad_force[1],
                labels(&r.pad_objects[0]),
                labels(&r.pad_objects[1]),
                r.object.map_or(String::new(), |l| l.to_string()),
                opt(p.map(|p| p[0]), 1e3),
                opt(p.map(|p| p[1]), 1e3),
                opt(p.map(|p| p[2]), 1e3),
                opt(r.slip, 1e3),
                opt(r.turn, 180.0 / std::f64::consts::PI),
            );
            match &r.grip {
                Some(g) => {
                    let _ = writeln!(
                        out,
                        "{:.3},{:.3},{:.5},{:.3},{:.3},{:.5},{:.4},{:.2},{:.2},{:.3},{:.3}",
                        g.friction,
                        g.capacity_force,
                        g.capacity_torque,
                        g.load[0],
                        g.load[1],
                        g.load[2],
                        g.utilisation,
                        g.patch_area[0] * 1e6,
                        g.patch_area[1] * 1e6,
                        g.torsion_arm[0] * 1e3,
                        g.torsion_arm[1] * 1e3
                    );
                }
                None => out.push_str(",,,,,,,,,,\n"),
            }
        }
        out
    }
}

/// Labels joined by `;` for a CSV cell.
fn labels(l: &[u32]) -> String {
    l.iter().map(u32::to_string).collect::<Vec<_>>().join(";")
}
