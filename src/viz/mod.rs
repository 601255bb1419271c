//! Recordings of what the cell did, for a viewer: [`rerun::RerunRecorder`] writes the pick
//! loop's observations (`cell::observer`) as a Rerun `.rrd` file. Compiled only with the
//! `rerun` feature, so the default build carries none of the Rerun SDK.

pub mod rerun;
