//! The simulator's ground truth on a pick: where every object is (in the bin, in the drop
//! zone, elsewhere), and clearing the objects that left the bin, as the trial protocol does.

use std::cell::RefCell;
use std::rc::Rc;

use nalgebra::Point3;

use super::rig::SimRig;
use super::settle::ABOVE_RIM_ALLOWANCE;
use crate::cell::trials::{Census, Referee};
use crate::config::CellConfig;

/// Slack around the drop zone's box (m).
const DROP_ZONE_SLACK: f64 = 0.05;

/// The [`Referee`] of a simulated trial: it reads the objects' poses from the rig's world.
pub struct SimReferee {
    rig: Rc<RefCell<SimRig>>,
    cell: CellConfig,
}

impl SimReferee {
    /// A referee over `rig`'s world, judging by `cell`'s bin and drop zone.
    pub fn new(rig: Rc<RefCell<SimRig>>, cell: &CellConfig) -> Self {
        Self { rig, cell: cell.clone() }
    }

    /// The library id of an object still in the world.
    pub fn id_of(&self, label: u32) -> Option<String> {
        self.rig.borrow().world.objects().iter().find(|o| o.label == label).map(|o| o.id.clone())
    }

    fn in_drop_zone(&self, p: &Point3<f64>) -> bool {
        let d = &self.cell.drop_zone;
        let top = self.cell.table.top_z;
        (0..2).all(|i| (p[i] - d.centre[i]).abs() <= d.size[i] / 2.0 + DROP_ZONE_SLACK)
            && p.z >= top - DROP_ZONE_SLACK
            && p.z <= d.centre[2] + d.size[2] / 2.0 + DROP_ZONE_SLACK
    }
}

impl Referee for SimReferee {
    fn census(&mut self) -> Census {
        let rig = self.rig.borrow();
        let mut census = Census::default();
        for o in rig.world.objects() {
            let Ok(p) = rig.world.object_position(o.label) else { continue };
            let slot = if self.cell.bin.contains(&p, 0.0, ABOVE_RIM_ALLOWANCE) {
                &mut census.in_bin
            } else if self.in_drop_zone(&p) {
                &mut census.in_drop_zone
            } else {
                &mut census.elsewhere
            };
            slot.push(o.label);
        }
        census
    }

    /// Takes out every object outside the bin (picked, dropped or knocked out), as a person
    /// clearing the cell between attempts does, and lets the bin come to rest.
    fn clear_outside_bin(&mut self) -> Census {
        let census = self.census();
        let rig = &mut *self.rig.borrow_mut();
        for label in census.in_drop_zone.iter().chain(&census.elsewhere) {
            // The labels come from the world's own list: removal cannot miss.
            let _ = rig.world.remove_object(*label);
        }
        rig.world.settle();
        census
    }
}
