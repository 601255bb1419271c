//! Processing one mesh (clean, measure, filter, decimate, decompose, re-centre), over many in parallel.

use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use rayon::prelude::*;
use tracing::{info, warn};

use super::sources::Candidate;
use super::{ImportError, ImportRejection};
use crate::assets::convex::{self, Decomposition, VhacdOptions};
use crate::assets::meshio::SourceMesh;
use crate::assets::meshops;
use crate::geometry::TriMesh;

/// Which objects are kept, by their principal widths (metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeLimits {
    /// The smallest width must fit between the open fingers.
    pub max_min_width: f64,
    /// Below this the object is a sheet the fingers cannot get around (a plate edge is ~15 mm).
    pub min_min_width: f64,
    /// Below this the object is a bead the fingers and the scanner barely resolve.
    pub min_extent: f64,
    /// Below this, m^3, the object is a wire frame (some procedural objects are) whose
    /// sub-gram mass makes the simulation stiff.
    pub min_volume: f64,
}

impl Default for SizeLimits {
    fn default() -> Self {
        Self { max_min_width: 0.083, min_min_width: 0.004, min_extent: 0.03, min_volume: 1e-6 }
    }
}

/// How an object's convex pieces are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieceSource {
    /// One hull per OBJ group (`o convex_N` in pybullet's procedural objects).
    Groups,
    /// parry's VHACD on the decimated surface, capped in pieces and hull vertices.
    Vhacd,
}

/// Processing knobs, independent of where the meshes come from.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessParams {
    /// Surface meshes with over 1.5 x this many triangles are decimated to about this many.
    pub target_triangles: usize,
    /// VHACD settings for meshes whose pieces come from VHACD.
    pub vhacd: VhacdOptions,
    /// Which objects are kept, by size.
    pub limits: SizeLimits,
}

/// One object, processed: everything in the object frame (origin at the centre of mass).
#[derive(Debug, Clone)]
pub struct ProcessedObject {
    /// Decimated surface mesh.
    pub mesh: TriMesh,
    /// Convex pieces for physics, in the object frame.
    pub decomposition: Decomposition,
    /// Volume of the closed mesh, or of the convex pieces when the mesh is not closed.
    pub volume: f64,
    /// Whether the cleaned mesh is closed (every edge shared by two triangles).
    pub watertight: bool,
    /// Axis-aligned extent.
    pub size: [f64; 3],
    /// Smallest extent over the principal axes and the source frame's axes.
    pub min_width: f64,
    /// Where the centre of mass was in the source frame (the shift applied is its negative).
    pub source_centre: Vector3<f64>,
}

/// Cleans, measures, filters, decimates and decomposes one mesh and moves it into its
/// centre-of-mass frame.
pub fn process(
    source: SourceMesh,
    pieces: PieceSource,
    params: &ProcessParams,
) -> Result<ProcessedObject, ImportRejection> {
    if let Some(defect) = source.mesh.defect() {
        return Err(ImportRejection::Defect(defect));
    }
    let mut mesh = meshops::weld(&source.mesh);
    if mesh.triangles.len() < 4 {
        return Err(ImportRejection::Defect(format!("only {} non-degenerate triangles", mesh.triangles.len())));
    }
    let widths = meshops::principal_widths(&mesh);
    let extent = meshops::extent(&mesh);
    // Principal axes are arbitrary where two widths are alike (a square brick), so the
    // source frame's axes, often the object's own, are tried too.
    let min_width = extent.into_iter().fold(widths[0], f64::min);
    if min_width <= 1e-6 {
        return Err(ImportRejection::Defect(format!("flat: principal widths {widths:?} m, extent {extent:?} m")));
    }
    let limits = &params.limits;
    let largest = extent.into_iter().fold(0.0, f64::max);
    if min_width > limits.max_min_width {
        return Err(ImportRejection::TooWide { min_width, limit: limits.max_min_width });
    }
    if min_width < limits.min_min_width {
        return Err(ImportRejection::TooThin { min_width, limit: limits.min_min_width });
    }
    if largest < limits.min_extent {
        return Err(ImportRejection::TooSmall { extent: largest, limit: limits.min_extent });
    }
    let watertight = meshops::is_closed(&mesh);
    if watertight {
        meshops::orient_outward(&mut mesh);
    }
    let mut surface = meshops::decimate(&mesh, params.target_triangles);
    let mut decomposition = match (pieces, &source.groups) {
        // Groups index the source triangles, so hull those (welding does not move points).
        (PieceSource::Groups, Some(groups)) => convex::from_groups(&source.mesh, groups)?,
        (PieceSource::Groups, None) => return Err(ImportRejection::NoGroups),
        (PieceSource::Vhacd, _) => convex::vhacd(&surface, &params.vhacd)?,
    };
    let (volume, centre) = if watertight && mesh.signed_volume() > 0.0 {
        (mesh.signed_volume(), mesh.solid_centroid())
    } else {
        (decomposition.volume(), decomposition.centroid())
    };
    if volume < limits.min_volume {
        return Err(ImportRejection::TooLittle { volume, limit: limits.min_volume });
    }
    let shift = -centre.coords.cast::<f32>();
    surface.translate(shift);
    decomposition.translate(shift);
    Ok(ProcessedObject {
        size: extent,
        mesh: surface,
        decomposition,
        volume,
        watertight,
        min_width,
        source_centre: centre.coords,
    })
}

pub(super) fn progress_bar(len: u64) -> ProgressBar {
    let style = ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} {elapsed} {msg}")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    ProgressBar::new(len).with_style(style.progress_chars("=> "))
}

/// Imports candidates in parallel; results come back in candidate order (determinism).
pub(super) fn import_all(
    candidates: &[Candidate],
    params: &ProcessParams,
    bar: &ProgressBar,
) -> Vec<Result<ProcessedObject, ImportError>> {
    candidates
        .par_iter()
        .map(|c| {
            let result = c.mesh().and_then(|source| {
                process(source, c.pieces, params)
                    .map_err(|reason| ImportError::Rejected { path: c.origin_path(), reason })
            });
            bar.inc(1);
            result
        })
        .collect()
}

/// The first `wanted` candidates that import, in order: rejected ones are replaced by the next.
/// Warns, naming `what`, when fewer are valid.
pub(super) fn take_first_valid(
    what: &str,
    candidates: &[Candidate],
    wanted: usize,
    params: &ProcessParams,
    skipped: &mut Vec<(String, String)>,
    bar: &ProgressBar,
) -> Vec<(Candidate, ProcessedObject)> {
    let wanted = wanted.min(candidates.len());
    let mut kept = Vec::new();
    let mut next = 0;
    while kept.len() < wanted && next < candidates.len() {
        let batch = &candidates[next..(next + wanted - kept.len()).min(candidates.len())];
        next += batch.len();
        let before = kept.len();
        let results = import_all(batch, params, bar);
        kept.extend(keep_valid(batch, results, skipped, bar));
        // Rejected candidates are replaced by the next ones: keep the bar's total true.
        bar.inc_length((batch.len() - (kept.len() - before)).min(candidates.len() - next) as u64);
    }
    if kept.len() < wanted {
        bar.suspend(|| warn!("only {} valid {what} of the {wanted} asked for", kept.len()));
    }
    kept
}

/// Pairs candidates with their processed objects, logging and recording the rejected ones.
pub(super) fn keep_valid(
    candidates: &[Candidate],
    results: Vec<Result<ProcessedObject, ImportError>>,
    skipped: &mut Vec<(String, String)>,
    bar: &ProgressBar,
) -> Vec<(Candidate, ProcessedObject)> {
    let mut kept = Vec::new();
    for (c, result) in candidates.iter().zip(results) {
        match result {
            Ok(p) => {
                tracing::debug!(
                    "{}: watertight {}, volume {:.3e} m^3, {} pieces",
                    c.id,
                    p.watertight,
                    p.volume,
                    p.decomposition.pieces.len()
                );
                if p.decomposition.dropped > 0 {
                    bar.suspend(|| info!("{}: dropped {} negligible convex pieces", c.id, p.decomposition.dropped));
                }
                kept.push((c.clone(), p));
            }
            Err(e) => {
                bar.suspend(|| warn!("skipping {}: {e}", c.id));
                skipped.push((c.id.clone(), e.to_string()));
            }
        }
    }
    kept
}
