//! The real cell's adapters against the protocol emulators (and ignored real-hardware tests).

mod cell_calibrate;
mod dashboard;
mod emulated_cell;
mod fault_matrix;
mod ply_scanner;
mod robotiq;
mod robotiq_gripper;
mod rtde;
mod ur_arm;
mod ur_cell;
mod ur_rtde_interop;
