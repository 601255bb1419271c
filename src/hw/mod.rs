//! Real-cell adapters: the protocols of the UR5 controller (RTDE, the dashboard) and of the Robotiq gripper's
//! URCap socket, each with an in-process emulator written from the protocol facts in `docs/cell.md`, so the
//! adapters are tested without a robot; the URScript control program (`urscript`) and the `Arm` adapter (`ur_arm`); the
//! `Gripper` adapter on the Robotiq socket (`robotiq_gripper`) and the `Scanner` adapter that reads a scanner's PLY files
//! (`ply_scanner`); the real cell as its commands open it (`real_cell`: config, controller address, confirmation,
//! the arm behind the safety wrapper); `binpick cell`, which wires them into the pick loop (`ur_cell`), and
//! `binpick cell calibrate`, which runs the calibration through them (`cell_calibrate`).

pub mod cell_calibrate;
pub mod dashboard;
pub mod ply_scanner;
pub mod real_cell;
pub mod robotiq;
pub mod robotiq_gripper;
pub mod rtde;
pub(crate) mod runtime;
pub mod ur_arm;
pub mod ur_cell;
pub mod urscript;
