//! Scene specs (YAML) and settled scenes as data: seeded piles and packed layouts in the bin.
//! Settling them takes the simulator: `sim::settle`.

pub mod spec;
pub mod state;

pub use spec::{GeneratorSpec, Layout, SampleRule, SceneSet, SceneSpec};
pub use state::{LostObject, PlacedObject, PoseRecord, SceneState, SettleStats, capture_seed};
