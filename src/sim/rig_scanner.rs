//! The simulated scanner behind the `Scanner` port: captures the objects of the rig's world
//! where they are now, each capture with its own seeded noise.

use std::cell::RefCell;
use std::collections::HashMap;
use std::rc::Rc;
use std::sync::Arc;

use super::rig::SimRig;
use super::scanner::{ScanObject, SimScanner};
use crate::assets::ObjectModel;
use crate::cell::{Capture, Scanner, ScannerError};
use crate::config::CellConfig;
use crate::scene::capture_seed;

/// The simulated scanner as a [`Scanner`] port over a rig's world.
pub struct SimScannerPort {
    rig: Rc<RefCell<SimRig>>,
    scanner: SimScanner,
    models: HashMap<u32, Arc<ObjectModel>>,
    viewpoint: nalgebra::Point3<f64>,
    scanner_seed: u64,
    scene_seed: u64,
    captures: u64,
}

impl SimScannerPort {
    /// A scanner over the rig's world, whose objects' models are `models` (by label); capture
    /// `i` uses the noise seed `scene::capture_seed(cell.seeds.scanner, scene_seed, i)`.
    pub fn new(
        rig: Rc<RefCell<SimRig>>,
        cell: &CellConfig,
        models: HashMap<u32, Arc<ObjectModel>>,
        scene_seed: u64,
    ) -> Self {
        let viewpoint = cell.scanner.isometry().translation.vector.into();
        let (scanner, scanner_seed) = (SimScanner::new(cell), cell.seeds.scanner);
        Self { rig, scanner, models, viewpoint, scanner_seed, scene_seed, captures: 0 }
    }
}

impl Scanner for SimScannerPort {
    fn capture(&mut self) -> Result<Capture, ScannerError> {
        // An observer sees the cell as it was scanned.
        self.rig.borrow_mut().record_step_now();
        let rig = self.rig.borrow();
        let objects = rig
            .world
            .objects()
            .iter()
            .map(|o| {
                let model = self
                    .models
                    .get(&o.label)
                    .ok_or_else(|| ScannerError::Fault(format!("no model for object {}", o.label)))?;
                let pose = rig.world.object_pose(o.label).map_err(|e| ScannerError::Fault(e.to_string()))?;
                Ok(ScanObject { mesh: &model.mesh, pose, label: o.label })
            })
            .collect::<Result<Vec<_>, ScannerError>>()?;
        let seed = capture_seed(self.scanner_seed, self.scene_seed, self.captures);
        self.captures += 1;
        let cloud = self.scanner.capture(&objects, seed).map_err(|e| ScannerError::Fault(e.to_string()))?;
        Ok(Capture { cloud, viewpoint: self.viewpoint })
    }
}
