//! Real-cell adapters: the protocols of the UR5 controller (RTDE, the dashboard) and of the Robotiq gripper's
//! URCap socket, each with an in-process emulator written from the protocol facts in `docs/cell.md`, so the
//! adapters are tested without a robot; the URScript control program (`urscript`) and the `Arm` adapter (`arm`); the
//! `Gripper` adapter on the Robotiq socket (`gripper`) and the `Scanner` adapter that reads a scanner's PLY files
//! (`scanner`); `binpick cell`, which wires them into the pick loop (`real_cell`).

pub mod arm;
pub mod dashboard;
pub mod gripper;
pub mod real_cell;
pub mod robotiq;
pub mod rtde;
pub mod runtime;
pub mod scanner;
pub mod urscript;
