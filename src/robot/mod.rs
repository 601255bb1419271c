//! The UR5: its URDF chain (forward kinematics of every link), analytic inverse
//! kinematics, and jerk-limited trajectory timing.
