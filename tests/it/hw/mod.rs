//! The real cell's adapters against the protocol emulators (and ignored real-hardware tests).

mod arm;
mod dashboard;
mod gripper;
mod real_cell;
mod robotiq;
mod rtde;
mod scanner;
mod ur_rtde_interop;
