//! The real cell's adapters against the protocol emulators (and ignored real-hardware tests).

mod dashboard;
mod ply_scanner;
mod robotiq;
mod robotiq_gripper;
mod rtde;
mod ur_arm;
mod ur_cell;
mod ur_rtde_interop;
