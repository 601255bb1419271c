//! GraNet: graph machinery, modules, the network, its dataset and training, the shipped model.

mod batch_step;
mod dataset;
mod decode;
mod graph;
mod modules;
mod network;
mod shipped_model;
mod signal;
mod train;
