//! The command line: the one place that uses clap and wires adapters (simulator, real cell,
//! predictors) into the domain modules. One module per command.

pub mod dataset;
