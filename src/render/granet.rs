//! Pictures of GraNet's intermediate outputs (the paper's Fig. 4 rows): the input cloud in
//! grey with the GFE nodes coloured by predicted objectness, and with the object nodes
//! coloured by predicted value (expected DoV class), both blue (low) to red (high).

use std::path::Path;

use burn::tensor::activation::softmax;

use super::{RenderError, ramp_colour, render_coloured_png};
use crate::geometry::PointCloud;
use crate::granet::GranetError;
use crate::granet::network::expected_class;
use crate::granet::predictor::GranetRun;
use crate::granet::tensor::to_vec;

const GREY: [u8; 3] = [200, 200, 200];

/// Why a picture of GraNet's stages could not be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StagePictureError {
    /// GraNet failed on the cloud.
    #[error(transparent)]
    Granet(#[from] GranetError),
    /// The cloud picture could not be drawn or written.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Writes `objects` (objectness of the GFE nodes) and `values` (value of the object nodes).
pub fn write_stage_pngs(
    run: &GranetRun,
    objects: &Path,
    values: &Path,
    size: [u32; 2],
) -> Result<(), StagePictureError> {
    let input = &run.input;
    let out = &run.output;
    let cloud = PointCloud::from_points(input.points.iter().map(|p| p + input.centre).collect());
    let probability = to_vec(softmax(out.objectness.clone(), 1))?;
    let mut colours = vec![GREY; cloud.len()];
    for (i, &row) in out.gfe_rows.iter().enumerate() {
        colours[row as usize] = ramp_colour(probability[2 * i + 1]);
    }
    render_coloured_png(objects, &cloud, &colours, size)?;
    let [_, classes] = out.value_logits.dims();
    let expected = expected_class(out.value_logits.clone())?;
    let mut colours = vec![GREY; cloud.len()];
    for (&row, &value) in out.object_rows.iter().zip(&expected) {
        colours[row as usize] = ramp_colour(value / (classes - 1).max(1) as f32);
    }
    render_coloured_png(values, &cloud, &colours, size)?;
    Ok(())
}
