//! `binpick trials`: the simulated campaign (`sim::campaign`) with the pictures `render` draws.

use crate::render::CellPictures;
use crate::sim::campaign::{CampaignError, TrialsOptions};

/// Runs `binpick trials` (or `trials merge`); returns the summary to print.
pub fn run(options: &TrialsOptions) -> Result<String, CampaignError> {
    crate::sim::campaign::run(options, &CellPictures)
}
