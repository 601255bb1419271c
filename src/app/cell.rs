//! `binpick cell`: the real UR5 cell (`hw::real_cell`) with the pictures `render` draws.

use std::io::{BufRead, Write};

use crate::hw::real_cell::{CellOptions, RealCellError};
use crate::render::CellPictures;

/// Runs `binpick cell`: questions go to `output`, answers come from `input`; returns the
/// summary to print.
pub fn run(options: &CellOptions, input: &mut dyn BufRead, output: &mut dyn Write) -> Result<String, RealCellError> {
    crate::hw::real_cell::run(options, input, output, &CellPictures)
}
