//! Scene specs (YAML) and their generation: seeded piles and packed layouts in the bin.

pub mod generate;
pub mod spec;

pub use generate::{LostObject, PlacedObject, PoseRecord, Scene, SceneError, SceneState, capture_seed, generate};
pub use spec::{GeneratorSpec, Layout, SampleRule, SceneSet, SceneSpec};
