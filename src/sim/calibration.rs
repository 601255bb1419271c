//! The simulated cell for calibration (issue 15): a kinematic arm that holds a sphere at an
//! offset in its TCP frame, and the simulated scanner that sees the sphere and the gripper
//! through its ordinary capture (range, projector shadows, grazing dropout, depth noise).
//!
//! The scanner may stand elsewhere than the calibration is told: the captures are reported
//! the way a real adapter with that (stale) `scanner_to_base` would report them, points moved
//! into the base frame through the told pose, so the calibration has to find the real one.
//! The arm's links are not scanned (the tool points at the scanner, the arm lies behind it);
//! the gripper's palm and fingers are, and they occlude and clutter the sphere's neighbourhood.

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::{Isometry3, Point3, Vector3};

use super::scanner::{ScanObject, SimScanner};
use crate::cell::{Arm, ArmError, Capture, Scanner, ScannerError};
use crate::config::CellConfig;
use crate::geometry::TriMesh;
use crate::geometry::shapes::{cuboid, ellipsoid};
use crate::robot::gripper_model::GripperGeometry;
use crate::robot::model::RobotModel;
use crate::robot::timing::TimedTrajectory;
use crate::scene::capture_seed;

/// The sphere's mesh: UV slices and stacks (3.75 degree facets on a 20 mm sphere sag by
/// 0.01 mm, far below the depth noise).
const SPHERE_SLICES: u32 = 96;
const SPHERE_STACKS: u32 = 48;
/// Labels of the scanned parts (any non-background labels).
const SPHERE_LABEL: u32 = 1;
const GRIPPER_LABEL: u32 = 2;
/// Scene seed mixed into the capture seeds.
const CALIBRATION_SCENE_SEED: u64 = 15;
/// Joint tolerance of a trajectory's start against where the arm is, rad.
const START_TOLERANCE: f64 = 1e-6;

/// The sphere the simulated tool holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldSphere {
    /// Diameter, m.
    pub diameter: f64,
    /// Centre in the TCP frame, m (the unknown the calibration solves along).
    pub centre_in_tcp: Vector3<f64>,
}

struct State {
    q: [f64; 6],
    /// Moves left before the arm faults (for tests of a fault mid-calibration).
    fault_after: Option<usize>,
}

/// The simulated calibration cell: build it, then take its [`Arm`] and [`Scanner`] ports.
pub struct CalibrationSim {
    state: Rc<RefCell<State>>,
    model: RobotModel,
    scanner: SimScanner,
    sphere: TriMesh,
    sphere_in_tcp: Vector3<f64>,
    /// Gripper boxes in the flange frame.
    gripper: Vec<TriMesh>,
    /// Real scanner frame to the reported frame: `told * real^-1`.
    report: Isometry3<f64>,
    viewpoint: Point3<f64>,
    scanner_seed: u64,
}

/// The simulated arm: joints jump to each span's end (kinematics only, no physics).
pub struct SimCalibrationArm(Rc<RefCell<State>>);
/// The simulated scanner seeing the held sphere.
pub struct SimCalibrationScanner {
    sim: CalibrationSim,
    captures: u64,
}

impl CalibrationSim {
    /// The cell `real` (its scanner where it really is), reported through `told_scanner_to_base`,
    /// the arm at `q` holding `sphere` with its fingers closed on it.
    pub fn new(
        real: &CellConfig,
        told_scanner_to_base: &Isometry3<f64>,
        sphere: HeldSphere,
        q: [f64; 6],
    ) -> Result<Self, crate::calib::CalibError> {
        let robot = |e: &dyn std::fmt::Display| crate::calib::CalibError::Robot(e.to_string());
        let model = RobotModel::from_cell(real).map_err(|e| robot(&e))?;
        let geometry = GripperGeometry::load(&real.gripper.geometry)?;
        let tcp_z = model.flange_to_tcp().translation.z;
        let opening = sphere.diameter.min(real.gripper.stroke);
        let mut boxes = vec![geometry.palm()];
        boxes.extend([true, false].into_iter().filter_map(|plus| geometry.finger(tcp_z, opening, plus)));
        let gripper =
            boxes.iter().map(|b| cuboid(b.half.cast::<f32>().into(), b.centre.cast::<f32>().into())).collect();
        let r = (sphere.diameter / 2.0) as f32;
        Ok(Self {
            state: Rc::new(RefCell::new(State { q, fault_after: None })),
            model,
            scanner: SimScanner::new(real),
            sphere: ellipsoid([r; 3], SPHERE_SLICES, SPHERE_STACKS),
            sphere_in_tcp: sphere.centre_in_tcp,
            gripper,
            report: told_scanner_to_base * real.scanner.isometry().inverse(),
            viewpoint: told_scanner_to_base.translation.vector.into(),
            scanner_seed: real.seeds.scanner,
        })
    }

    /// The arm faults on its `n`-th move from now (0: the next).
    pub fn fault_after(self, n: usize) -> Self {
        self.state.borrow_mut().fault_after = Some(n);
        self
    }

    /// The arm and scanner ports.
    pub fn into_ports(self) -> (SimCalibrationArm, SimCalibrationScanner) {
        (SimCalibrationArm(self.state.clone()), SimCalibrationScanner { sim: self, captures: 0 })
    }

    /// Where the sphere's centre really is now, base frame.
    pub fn sphere_centre(&self) -> Point3<f64> {
        self.model.tcp(&self.state.borrow().q) * Point3::from(self.sphere_in_tcp)
    }
}

impl Arm for SimCalibrationArm {
    fn configuration(&mut self) -> Result<[f64; 6], ArmError> {
        Ok(self.0.borrow().q)
    }

    fn execute(&mut self, trajectory: &TimedTrajectory, span: [f64; 2]) -> Result<(), ArmError> {
        let mut state = self.0.borrow_mut();
        if let Some(n) = state.fault_after.as_mut() {
            if *n == 0 {
                return Err(ArmError::Fault("simulated protective stop".into()));
            }
            *n -= 1;
        }
        let start = trajectory.state_at(span[0]).0;
        if state.q.iter().zip(&start).any(|(a, b)| (a - b).abs() > START_TOLERANCE) {
            return Err(ArmError::NotAtStart { actual: state.q, start });
        }
        state.q = trajectory.state_at(span[1]).0;
        Ok(())
    }
}

impl SimCalibrationScanner {
    /// A capture with the arm at `q`: for a stand-in scanner beside an arm this simulation does
    /// not drive (an emulated controller's), whose joints say where the sphere is.
    pub fn capture_at(&mut self, q: [f64; 6]) -> Result<Capture, ScannerError> {
        self.sim.state.borrow_mut().q = q;
        self.capture()
    }
}

impl Scanner for SimCalibrationScanner {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        let sim = &self.sim;
        let q = sim.state.borrow().q;
        let (flange, tcp) = (sim.model.flange(&q), sim.model.tcp(&q));
        let mut objects = vec![ScanObject {
            mesh: &sim.sphere,
            pose: tcp * Isometry3::translation(sim.sphere_in_tcp.x, sim.sphere_in_tcp.y, sim.sphere_in_tcp.z),
            label: SPHERE_LABEL,
        }];
        objects.extend(sim.gripper.iter().map(|mesh| ScanObject { mesh, pose: flange, label: GRIPPER_LABEL }));
        let seed = capture_seed(sim.scanner_seed, CALIBRATION_SCENE_SEED, self.captures);
        self.captures += 1;
        let mut cloud = sim.scanner.capture(&objects, seed).map_err(|e| ScannerError::Fault(e.to_string()))?;
        let report = sim.report.cast::<f32>();
        for p in &mut cloud.points {
            *p = report * *p;
        }
        if let Some(normals) = &mut cloud.normals {
            for n in normals {
                *n = report.rotation * *n;
            }
        }
        Ok(Capture { cloud, viewpoint: sim.viewpoint })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::calib::sphere::{SphereSearch, find_sphere};
    use crate::calib::{CalibrationConfig, poses};
    use crate::config::load_cell;
    use crate::geometry::PointCloud;

    #[test]
    fn the_scanner_sees_the_held_sphere_where_it_is() {
        let cell = load_cell(None).unwrap();
        let config = CalibrationConfig::default();
        let home = cell.robot.home_deg.map(f64::to_radians);
        let plan = poses::generate(&cell, &cell.scanner.isometry(), &config, &home).unwrap();
        for diameter in [0.04, 0.025] {
            let sphere = HeldSphere { diameter, centre_in_tcp: Vector3::new(0.004, -0.003, 0.02) };
            let sim = CalibrationSim::new(&cell, &cell.scanner.isometry(), sphere, plan.poses[0].q).unwrap();
            let truth = sim.sphere_centre();
            let (_, mut scanner) = sim.into_ports();
            let capture = scanner.capture().unwrap();
            let labels = capture.cloud.labels.as_ref().unwrap();
            let on: Vec<_> =
                capture.cloud.points.iter().zip(labels).filter(|(_, l)| **l == SPHERE_LABEL).map(|(p, _)| *p).collect();
            let gripper = labels.iter().filter(|l| **l == GRIPPER_LABEL).count();
            let far = on.iter().map(|p| ((p.cast::<f64>() - truth).norm() - diameter / 2.0).abs()).fold(0.0, f64::max);
            println!(
                "diameter {diameter}: {} sphere points (worst {:.2} mm off), {gripper} gripper points",
                on.len(),
                far * 1e3
            );
            assert!(on.len() > 300 && far < 3e-3);
            let search = SphereSearch::from_config(&config, truth);
            let fit = find_sphere(&PointCloud::from_points(on.clone()), &search);
            println!("{fit:?}");
        }
    }
}
