//! The simulation: the scanner, the arm and the closed loop of `binpick trials`.

mod arm;
mod scanner;
mod soak;
mod trials;
