//! The collision filter between prediction and planning: graspnet-baseline's model-free
//! detector (cloud points counted inside the gripper's volumes, in voxels) plus the
//! gripper's boxes against the bin and table as parry shapes. parry's glam types stay in
//! this module (poses cross over by `geometry::convert`).
//!
//! A grasp collides with the cloud when the voxelised points inside its fingers, palm and
//! approach corridor exceed `threshold` times the volume of those boxes counted in voxels
//! (`volume / voxel^3`), as graspnet-baseline's `ModelFreeCollisionDetector::detect`.
//!
//! Against the cell the closing region counts too: the space between the fingers, from the
//! fingertips to the palm, as tall as the fingers. A grasp that holds a bin wall or the
//! floor there (fingers either side of a wall top, fingertips down on the floor) would close
//! on the cell, not on an object, whatever the cloud says: it is rejected as
//! [`CollisionRejection::ClosesOnCell`].

use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::intersection_test;
use rapier3d::parry::shape::Cuboid;
use rayon::prelude::*;

use super::Grasp;
use super::gripper::{GraspBox, GripperBoxes, JawGripper, Part};
use crate::config::{CellConfig, ConfigError, FilterConfig, FilterGripper, Obstacle};
use crate::geometry::PointCloud;
use crate::geometry::convert::pose_to_rapier;
use crate::geometry::sampling::voxel_down_sample;
use crate::robot::gripper_model::GripperGeometry;

/// Grid cells hold this many voxels along each side.
const CELL_VOXELS: f32 = 2.0;
/// Upper bound on grid cells; a cloud spread wider gets coarser cells.
const MAX_CELLS: usize = 1 << 21;

/// Why a grasp was rejected.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CollisionRejection {
    /// More cloud points inside the gripper than `allowed`; `part` held the most (counting
    /// stops once the limit is passed).
    Cloud {
        /// Points counted inside the gripper before counting stopped.
        points: usize,
        /// Points allowed: `threshold` times the gripper's volume in voxels.
        allowed: f64,
        /// The part holding the most points.
        part: Part,
    },
    /// A gripper box intersects a fixed obstacle.
    Obstacle {
        /// The gripper part that hits it.
        part: Part,
        /// The obstacle's name, e.g. `bin wall +x`.
        obstacle: String,
    },
    /// The closing region (between the fingers, fingertips to palm) holds a fixed obstacle: the
    /// fingers would close on the bin or the table.
    ClosesOnCell {
        /// The obstacle's name.
        obstacle: String,
    },
    /// Fewer points between the fingers than the empty threshold asks.
    Empty {
        /// Points between the fingers.
        points: usize,
        /// Points asked for: `empty_threshold` times the closing volume in voxels.
        needed: f64,
    },
    /// The grasp itself is malformed (non-finite pose, negative width).
    Invalid {
        /// What is malformed.
        reason: String,
    },
}

impl std::fmt::Display for CollisionRejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CollisionRejection::Cloud { points, allowed, part } => {
                write!(f, "{points}+ cloud points in the gripper (allowed {allowed:.1}), most in the {}", part.name())
            }
            CollisionRejection::Obstacle { part, obstacle } => write!(f, "the {} hits the {obstacle}", part.name()),
            CollisionRejection::ClosesOnCell { obstacle } => {
                write!(f, "the fingers would close on the {obstacle} (it lies between them)")
            }
            CollisionRejection::Empty { points, needed } => {
                write!(f, "empty: {points} points between the fingers, needs {needed:.1}")
            }
            CollisionRejection::Invalid { reason } => write!(f, "invalid grasp: {reason}"),
        }
    }
}

/// Grasps the filter kept, and the rest with their reasons, both in input order.
#[derive(Debug, Clone, Default)]
pub struct Filtered {
    /// Grasps that passed, in input order.
    pub kept: Vec<Grasp>,
    /// Grasps that did not, with why, in input order.
    pub rejected: Vec<(Grasp, CollisionRejection)>,
}

/// Voxelised cloud points bucketed in a uniform grid (cells in x-fastest order).
struct PointGrid {
    points: Vec<Vector3<f32>>,
    /// `starts[c]..starts[c + 1]` are the points of cell `c`.
    starts: Vec<u32>,
    origin: Vector3<f32>,
    cell: f32,
    dims: [usize; 3],
}

struct ObstacleShape {
    obstacle: Obstacle,
    pose: Pose,
    shape: Cuboid,
    /// Base frame to the box's own frame, and its half extents there: the quick test.
    to_local: Isometry3<f64>,
    half: Vector3<f64>,
}

/// The bin's cavity (bin frame): a grasp entirely inside it cannot touch the bin or table.
struct Cavity {
    to_bin: Isometry3<f64>,
    half_xy: [f64; 2],
    floor_z: f64,
}

/// The collision filter for one cloud: voxelised points in a grid plus the cell's obstacles.
pub struct CollisionFilter {
    grid: PointGrid,
    gripper: JawGripper,
    config: FilterConfig,
    obstacles: Vec<ObstacleShape>,
    cavity: Option<Cavity>,
}

impl CollisionFilter {
    /// A filter for `cloud` (any frame; `cell`'s obstacles must be in the same frame, the base
    /// frame) with the given gripper; `cell = None` tests the cloud only.
    pub fn new(cloud: &PointCloud, gripper: JawGripper, config: &FilterConfig, cell: Option<&CellConfig>) -> Self {
        let voxel = config.voxel as f32;
        let points = voxel_down_sample(&cloud.points, voxel);
        let obstacles = cell.map_or_else(Vec::new, |c| {
            c.obstacles(false)
                .into_iter()
                .map(|(obstacle, half, pose)| ObstacleShape {
                    obstacle,
                    pose: pose_to_rapier(&pose),
                    shape: Cuboid::new(Vector::new(half.x as f32, half.y as f32, half.z as f32)),
                    to_local: pose.inverse(),
                    half,
                })
                .collect()
        });
        let cavity = cell.map(|c| {
            let (lo, hi) = c.bin.inner_box();
            Cavity { to_bin: c.bin.isometry().inverse(), half_xy: [hi.x, hi.y], floor_z: lo.z }
        });
        Self { grid: PointGrid::new(points, voxel * CELL_VOXELS), gripper, config: *config, obstacles, cavity }
    }

    /// The filter the cell config asks for: its gripper (`grasping.filter.gripper`), the
    /// cell's bin and table.
    pub fn from_cell(cloud: &PointCloud, cell: &CellConfig) -> Result<Self, ConfigError> {
        let gripper = filter_gripper(cell, &GripperGeometry::load(&cell.gripper.geometry)?);
        Ok(Self::new(cloud, gripper, &cell.grasping.filter, Some(cell)))
    }

    /// The gripper whose volumes are tested.
    pub fn gripper(&self) -> &JawGripper {
        &self.gripper
    }

    /// Voxelised points the filter tests against.
    pub fn point_count(&self) -> usize {
        self.grid.points.len()
    }

    /// Checks one grasp against the cloud and the cell.
    pub fn check(&self, grasp: &Grasp) -> Result<(), CollisionRejection> {
        let finite =
            grasp.pose.translation.vector.iter().chain(grasp.pose.rotation.coords.iter()).all(|v| v.is_finite());
        let sizes_ok = [grasp.width, grasp.height, grasp.depth].iter().all(|v| v.is_finite() && *v >= 0.0);
        if !(finite && sizes_ok) {
            let reason = format!("pose {:?}, width {}, depth {}", grasp.pose, grasp.width, grasp.depth);
            return Err(CollisionRejection::Invalid { reason });
        }
        let boxes = self.gripper.boxes(grasp.width, grasp.depth, grasp.height, self.config.approach_corridor);
        self.check_obstacles(&grasp.pose, &boxes)?;
        let voxel3 = self.config.voxel.powi(3);
        let allowed = self.config.threshold * boxes.solid.iter().map(GraspBox::volume).sum::<f64>() / voxel3;
        let mut counts = [0usize; 4];
        let limit = allowed.floor() as usize;
        let mut total = 0;
        for (i, b) in boxes.solid.iter().enumerate() {
            counts[i] = self.grid.count_in(&grasp.pose, b, limit - total);
            total += counts[i];
            if total > limit {
                let worst = (0..4).max_by_key(|&j| counts[j]).unwrap_or(i);
                return Err(CollisionRejection::Cloud { points: total, allowed, part: boxes.solid[worst].part });
            }
        }
        if self.config.empty_threshold > 0.0 {
            let needed = self.config.empty_threshold * boxes.inner.volume() / voxel3;
            let points = self.grid.count_in(&grasp.pose, &boxes.inner, usize::MAX - 1);
            if (points as f64) < needed {
                return Err(CollisionRejection::Empty { points, needed });
            }
        }
        Ok(())
    }

    /// Each grasp's verdict, in parallel.
    pub fn check_all(&self, grasps: &[Grasp]) -> Vec<Result<(), CollisionRejection>> {
        grasps.par_iter().with_min_len(16).map(|g| self.check(g)).collect()
    }

    /// Splits `grasps` into those that pass and those that do not.
    pub fn filter(&self, grasps: Vec<Grasp>) -> Filtered {
        let verdicts = self.check_all(&grasps);
        let mut out = Filtered::default();
        for (grasp, verdict) in grasps.into_iter().zip(verdicts) {
            match verdict {
                Ok(()) => out.kept.push(grasp),
                Err(why) => out.rejected.push((grasp, why)),
            }
        }
        out
    }

    /// The closing region first (what the fingers would close on), then every solid box.
    fn check_obstacles(&self, pose: &Isometry3<f64>, boxes: &GripperBoxes) -> Result<(), CollisionRejection> {
        // The closing region lies within the fingers' hull: inside the cavity with them.
        if self.obstacles.is_empty() || self.inside_cavity(pose, &boxes.solid) {
            return Ok(());
        }
        if let Some(o) = self.first_hit(pose, &boxes.inner) {
            return Err(CollisionRejection::ClosesOnCell { obstacle: o.obstacle.to_string() });
        }
        for b in &boxes.solid {
            if let Some(o) = self.first_hit(pose, b) {
                return Err(CollisionRejection::Obstacle { part: b.part, obstacle: o.obstacle.to_string() });
            }
        }
        Ok(())
    }

    /// The first obstacle that box `b` of the grasp frame `pose` intersects. A box apart from
    /// an obstacle along one of the obstacle's axes is passed over before parry is asked.
    fn first_hit(&self, pose: &Isometry3<f64>, b: &GraspBox) -> Option<&ObstacleShape> {
        let box_pose = pose * Isometry3::translation(b.centre().x, b.centre().y, b.centre().z);
        let half = b.half();
        let mut parry_box = None;
        self.obstacles.iter().find(|o| {
            let local = o.to_local * box_pose;
            let reach = local.rotation.to_rotation_matrix().into_inner().abs() * half;
            let c = local.translation.vector;
            if (0..3).any(|i| c[i].abs() > o.half[i] + reach[i]) {
                return false;
            }
            let (parry_pose, shape) = parry_box.get_or_insert_with(|| {
                (pose_to_rapier(&box_pose), Cuboid::new(Vector::new(half.x as f32, half.y as f32, half.z as f32)))
            });
            intersection_test(parry_pose, shape, &o.pose, &o.shape).map_or(true, |hit| hit.intersecting)
        })
    }

    /// Whether every corner of every box lies inside the bin's cavity (open at the top), which
    /// is convex, so the boxes touch neither the bin nor the table below it.
    fn inside_cavity(&self, pose: &Isometry3<f64>, boxes: &[GraspBox; 4]) -> bool {
        let Some(c) = &self.cavity else { return false };
        let to_bin = c.to_bin * pose;
        boxes.iter().all(|b| {
            (0..8).all(|k| {
                let corner = Point3::new(
                    if k & 1 == 0 { b.min.x } else { b.max.x },
                    if k & 2 == 0 { b.min.y } else { b.max.y },
                    if k & 4 == 0 { b.min.z } else { b.max.z },
                );
                let p = to_bin * corner;
                p.x.abs() < c.half_xy[0] && p.y.abs() < c.half_xy[1] && p.z > c.floor_z
            })
        })
    }
}

/// The gripper `grasping.filter.gripper` names, the cell's given its loaded `geometry`.
pub fn filter_gripper(cell: &CellConfig, geometry: &GripperGeometry) -> JawGripper {
    match cell.grasping.filter.gripper {
        FilterGripper::Graspnet => JawGripper::graspnet(),
        FilterGripper::Cell => JawGripper::from_geometry(geometry, cell.robot.flange_to_tcp.isometry().translation.z),
    }
}

impl PointGrid {
    fn new(points: Vec<Point3<f32>>, cell: f32) -> Self {
        let (lo, hi) =
            points.iter().fold((Vector3::repeat(f32::INFINITY), Vector3::repeat(f32::NEG_INFINITY)), |(lo, hi), p| {
                (lo.inf(&p.coords), hi.sup(&p.coords))
            });
        if points.is_empty() {
            return Self { points: Vec::new(), starts: vec![0, 0], origin: Vector3::zeros(), cell, dims: [1, 1, 1] };
        }
        let mut cell = cell;
        let dims = loop {
            let dims = [0, 1, 2].map(|i| ((hi[i] - lo[i]) / cell).floor() as usize + 1);
            if dims.iter().product::<usize>() <= MAX_CELLS {
                break dims;
            }
            cell *= 2.0;
        };
        let index_of = |p: &Point3<f32>| {
            let c = [0, 1, 2].map(|i| (((p[i] - lo[i]) / cell) as usize).min(dims[i] - 1));
            c[0] + dims[0] * (c[1] + dims[1] * c[2])
        };
        let mut starts = vec![0u32; dims.iter().product::<usize>() + 1];
        for p in &points {
            starts[index_of(p) + 1] += 1;
        }
        for i in 1..starts.len() {
            starts[i] += starts[i - 1];
        }
        let mut fill = starts.clone();
        let mut sorted = vec![Vector3::zeros(); points.len()];
        for p in &points {
            let slot = &mut fill[index_of(p)];
            sorted[*slot as usize] = p.coords;
            *slot += 1;
        }
        Self { points: sorted, starts, origin: lo, cell, dims }
    }

    /// Points strictly inside box `b` of the grasp frame `pose`; stops counting past `limit`.
    fn count_in(&self, pose: &Isometry3<f64>, b: &GraspBox, limit: usize) -> usize {
        let r = pose.rotation.to_rotation_matrix().into_inner().cast::<f32>();
        let t = pose.translation.vector.cast::<f32>();
        let (min, max) = (b.min.cast::<f32>(), b.max.cast::<f32>());
        let (centre, half) = ((min + max) / 2.0, (max - min) / 2.0);
        // The box's world bounds give the cells to visit; a cell whose bounding sphere misses
        // the box is skipped before its points are transformed.
        let world_centre = r * centre + t;
        let world_half = r.abs() * half;
        let cell_radius = self.cell * 0.866_026;
        let range = |i: usize| {
            let lo = ((world_centre[i] - world_half[i] - self.origin[i]) / self.cell).floor().max(0.0) as usize;
            let hi = ((world_centre[i] + world_half[i] - self.origin[i]) / self.cell).floor();
            (lo, if hi < 0.0 { None } else { Some((hi as usize).min(self.dims[i] - 1)) })
        };
        let (rx, ry, rz) = (range(0), range(1), range(2));
        let (Some(hx), Some(hy), Some(hz)) = (rx.1, ry.1, rz.1) else { return 0 };
        let rt = r.transpose();
        let mut count = 0;
        for z in rz.0..=hz {
            for y in ry.0..=hy {
                for x in rx.0..=hx {
                    let cell_centre =
                        self.origin + Vector3::new(x as f32 + 0.5, y as f32 + 0.5, z as f32 + 0.5) * self.cell;
                    let local = rt * (cell_centre - t) - centre;
                    if (0..3).any(|i| local[i].abs() > half[i] + cell_radius) {
                        continue;
                    }
                    let c = x + self.dims[0] * (y + self.dims[1] * z);
                    for p in &self.points[self.starts[c] as usize..self.starts[c + 1] as usize] {
                        let q = rt * (p - t);
                        if (0..3).all(|i| min[i] < q[i] && q[i] < max[i]) {
                            count += 1;
                            if count > limit {
                                return count;
                            }
                        }
                    }
                }
            }
        }
        count
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Rotation3, Translation3, UnitQuaternion};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    use super::*;
    use crate::config::load_cell;
    use crate::geometry::sampling::sample_surface;
    use crate::geometry::shapes::cuboid;

    const CONFIG: FilterConfig = FilterConfig {
        gripper: FilterGripper::Graspnet,
        voxel: 0.005,
        approach_corridor: 0.05,
        threshold: 0.01,
        empty_threshold: 0.0,
    };

    /// A top-down grasp at `at` (approach -z), closing along `closing_x` ? x : y.
    fn top_down(at: [f64; 3], width: f64, closing_x: bool) -> Grasp {
        let x = -Vector3::z();
        let y = if closing_x { Vector3::x() } else { Vector3::y() };
        let r = Rotation3::from_basis_unchecked(&[x, y, x.cross(&y)]);
        Grasp {
            pose: Isometry3::from_parts(
                Translation3::new(at[0], at[1], at[2]),
                UnitQuaternion::from_rotation_matrix(&r),
            ),
            width,
            height: 0.02,
            depth: 0.02,
            score: 1.0,
            object: None,
        }
    }

    /// A 4 x 6 x 8 cm box standing on the origin, as a dense surface cloud.
    fn box_cloud() -> PointCloud {
        PointCloud::from_points(sample_surface(&cuboid([0.02, 0.03, 0.04], [0.0, 0.0, 0.04]), 20_000, 3))
    }

    #[test]
    fn a_grasp_across_a_box_passes_and_one_too_narrow_hits_it() {
        let filter = CollisionFilter::new(&box_cloud(), JawGripper::graspnet(), &CONFIG, None);
        assert_eq!(filter.check(&top_down([0.0, 0.0, 0.08], 0.06, true)), Ok(()));
        let narrow = filter.check(&top_down([0.0, 0.0, 0.08], 0.03, true));
        assert!(
            matches!(narrow, Err(CollisionRejection::Cloud { part: Part::FingerMinusY | Part::FingerPlusY, .. })),
            "{narrow:?}"
        );
        // Closing along y the box is 6 cm wide: a 5 cm opening puts the fingers in it.
        assert!(filter.check(&top_down([0.0, 0.0, 0.08], 0.05, false)).is_err());
        assert_eq!(filter.check(&top_down([0.0, 0.0, 0.08], 0.075, false)), Ok(()));
    }

    #[test]
    fn empty_grasps_are_rejected_when_asked() {
        let config = FilterConfig { empty_threshold: 0.01, ..CONFIG };
        let filter = CollisionFilter::new(&box_cloud(), JawGripper::graspnet(), &config, None);
        assert_eq!(filter.check(&top_down([0.0, 0.0, 0.08], 0.06, true)), Ok(()));
        let air = filter.check(&top_down([0.3, 0.0, 0.08], 0.06, true));
        assert!(matches!(air, Err(CollisionRejection::Empty { points: 0, .. })), "{air:?}");
    }

    #[test]
    fn a_finger_inside_a_bin_wall_collides_and_one_beside_it_does_not() {
        let cell = load_cell(None).unwrap();
        let filter = CollisionFilter::new(&PointCloud::default(), JawGripper::graspnet(), &CONFIG, Some(&cell));
        let bin = cell.bin.isometry();
        let hi = cell.bin.inner_box().1;
        let wall_x = hi.x + cell.bin.wall_thickness / 2.0;
        let grasp_at = |x: f64| {
            let p = bin * Point3::new(x, 0.0, hi.z - 0.01);
            top_down([p.x, p.y, p.z], 0.04, true)
        };
        // Closing along x with a 4 cm opening, the +y finger (towards +x) spans x + (0.02, 0.03):
        // here 5.5 mm into the 1 cm wall, the space between the fingers 0.5 mm short of it.
        let inside = filter.check(&grasp_at(wall_x - 0.0255));
        assert!(
            matches!(&inside, Err(CollisionRejection::Obstacle { part: Part::FingerPlusY, obstacle }) if obstacle == "bin wall +x"),
            "{inside:?}"
        );
        assert_eq!(filter.check(&grasp_at(hi.x - 0.035)), Ok(()), "finger 5 mm short of the wall");
    }

    /// The cell filter (the 2F-85's boxes), for grasps tested fully open as the loop tests them.
    fn cell_filter(cloud: &PointCloud) -> (CellConfig, CollisionFilter) {
        let cell = load_cell(None).unwrap();
        let filter = CollisionFilter::from_cell(cloud, &cell).unwrap();
        (cell, filter)
    }

    #[test]
    fn a_grasp_straddling_a_wall_top_closes_on_the_cell() {
        let cell = load_cell(None).unwrap();
        let filter = CollisionFilter::new(&PointCloud::default(), JawGripper::graspnet(), &CONFIG, Some(&cell));
        let bin = cell.bin.isometry();
        let hi = cell.bin.inner_box().1;
        let wall_x = hi.x + cell.bin.wall_thickness / 2.0;
        // Centred on the +x wall, closing across it, fingertips 1.5 cm below the rim: the fingers
        // pass either side of the wall and the palm stays above it.
        let straddle = |along_x: bool| {
            let p = bin * Point3::new(wall_x, 0.0, hi.z + 0.005);
            filter.check(&top_down([p.x, p.y, p.z], 0.04, along_x))
        };
        let across = straddle(true);
        assert!(
            matches!(&across, Err(CollisionRejection::ClosesOnCell { obstacle }) if obstacle == "bin wall +x"),
            "{across:?}"
        );
        assert!(across.unwrap_err().to_string().contains("close on the bin wall +x"));
        // The same grasp closing along the wall puts the fingers into it.
        assert!(matches!(
            straddle(false),
            Err(CollisionRejection::Obstacle { .. } | CollisionRejection::ClosesOnCell { .. })
        ));
        // Lifted until the fingertips clear the rim by 5 mm, nothing of the cell is between them.
        let p = bin * Point3::new(wall_x, 0.0, hi.z + 0.025);
        assert_eq!(filter.check(&top_down([p.x, p.y, p.z], 0.04, true)), Ok(()));

        // The cell's 2F-85, fully open, across the -y wall: the loop's case.
        let (cell, filter) = cell_filter(&PointCloud::default());
        let wall_y = -(hi.y + cell.bin.wall_thickness / 2.0);
        let p = bin * Point3::new(0.0, wall_y, hi.z + 0.005);
        let open = top_down([p.x, p.y, p.z], cell.gripper.stroke, false);
        let verdict = filter.check(&open);
        assert!(
            matches!(&verdict, Err(CollisionRejection::ClosesOnCell { obstacle }) if obstacle == "bin wall -y"),
            "{verdict:?}"
        );
    }

    #[test]
    fn a_grasp_closing_on_the_bin_floor_is_rejected() {
        let cell = load_cell(None).unwrap();
        let filter = CollisionFilter::new(&PointCloud::default(), JawGripper::graspnet(), &CONFIG, Some(&cell));
        let bin = cell.bin.isometry();
        let lo = cell.bin.inner_box().0;
        // Fingertips (2 cm past the grasp point) 5 mm into the floor.
        let p = bin * Point3::new(0.0, 0.0, lo.z + 0.015);
        let floor = filter.check(&top_down([p.x, p.y, p.z], 0.04, true));
        assert!(
            matches!(&floor, Err(CollisionRejection::ClosesOnCell { obstacle }) if obstacle == "bin floor"),
            "fingertips 5 mm into the floor: {floor:?}"
        );
        // 5 mm above it they are free.
        let p = bin * Point3::new(0.0, 0.0, lo.z + 0.025);
        assert_eq!(filter.check(&top_down([p.x, p.y, p.z], 0.04, true)), Ok(()));
    }

    #[test]
    fn a_grasp_on_an_object_in_the_middle_of_the_bin_passes() {
        // The 4 x 6 x 8 cm box standing on the bin floor at the bin's centre.
        let cell = load_cell(None).unwrap();
        let bin = cell.bin.isometry();
        let floor = bin * Point3::new(0.0, 0.0, cell.bin.inner_box().0.z);
        let cloud = PointCloud::from_points(
            box_cloud().points.iter().map(|p| (p.cast::<f64>() + floor.coords).cast::<f32>()).collect(),
        );
        let (cell, filter) = cell_filter(&cloud);
        // Top-down across its 4 cm side, fully open, fingertips 2 cm below its top.
        let top = floor + Vector3::z() * 0.08;
        let grasp = top_down([top.x, top.y, top.z], cell.gripper.stroke, true);
        assert_eq!(filter.check(&grasp), Ok(()));
        // Opened only 3 cm, the fingers come down into the box: the cloud rejects it.
        let narrow = filter.check(&top_down([top.x, top.y, top.z], 0.03, true));
        assert!(matches!(narrow, Err(CollisionRejection::Cloud { .. })), "{narrow:?}");
    }

    #[test]
    fn grid_counts_match_a_brute_force_count() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let points: Vec<Point3<f32>> = (0..3000)
            .map(|_| Point3::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1), rng.random_range(0.0..0.1)))
            .collect();
        let cloud = PointCloud::from_points(points);
        let config = FilterConfig { voxel: 0.002, ..CONFIG };
        let filter = CollisionFilter::new(&cloud, JawGripper::graspnet(), &config, None);
        let voxelised = voxel_down_sample(&cloud.points, 0.002);
        for _ in 0..200 {
            let pose = Isometry3::new(
                Vector3::new(rng.random_range(-0.1..0.1), rng.random_range(-0.1..0.1), rng.random_range(0.0..0.1)),
                Vector3::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
            );
            let width = rng.random_range(0.01..0.1);
            let boxes = JawGripper::graspnet().boxes(width, 0.03, 0.02, 0.05);
            for b in boxes.solid.iter().chain([&boxes.inner]) {
                let brute = voxelised
                    .iter()
                    .filter(|p| b.contains(&pose.inverse_transform_point(&p.cast::<f64>()).coords))
                    .count();
                let counted = filter.grid.count_in(&pose, b, usize::MAX - 1);
                assert!(counted.abs_diff(brute) <= 1, "{:?}: grid {counted}, brute force {brute}", b.part);
            }
        }
    }

    #[test]
    fn malformed_grasps_are_rejected_not_checked() {
        let filter = CollisionFilter::new(&box_cloud(), JawGripper::graspnet(), &CONFIG, None);
        let mut g = top_down([0.0, 0.0, 0.08], 0.06, true);
        g.width = f64::NAN;
        assert!(matches!(filter.check(&g), Err(CollisionRejection::Invalid { .. })));
        g.width = 0.06;
        g.pose.translation.vector.x = f64::INFINITY;
        assert!(matches!(filter.check(&g), Err(CollisionRejection::Invalid { .. })));
    }
}
