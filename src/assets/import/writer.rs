//! Writing the library: meshes, convex pieces, `index.yaml` last, and removing orphaned meshes.

use std::path::{Path, PathBuf};

use tracing::info;

use super::ImportError;
use super::pipeline::ProcessedObject;
use super::sources::{Candidate, list_dir};
use crate::assets::library::{LIBRARY_VERSION, LibraryIndex, ObjectInfo, ObjectLibrary, Split};
use crate::assets::ycb_masses;
use crate::geometry::ply;

/// Six significant digits: the index stays readable and its text stable.
fn round6(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// Writes the meshes, then `index.yaml` (last, through a temporary file), then removes the
/// meshes of objects that are no longer in the index.
pub(super) fn write_library(
    out: &Path,
    accepted: &[(Candidate, ProcessedObject, Split)],
    density: f64,
) -> Result<Vec<ObjectInfo>, ImportError> {
    for sub in ["mesh", "convex"] {
        let dir = out.join(sub);
        std::fs::create_dir_all(&dir).map_err(|error| ImportError::Io { path: dir, error })?;
    }
    let mut objects = Vec::new();
    for (c, p, split) in accepted {
        let mesh_path = PathBuf::from(format!("mesh/{}.ply", c.id));
        let convex_path = PathBuf::from(format!("convex/{}.ply", c.id));
        ply::write_mesh(&out.join(&mesh_path), &p.mesh, None)?;
        let (hulls, piece_of) = p.decomposition.packed();
        ply::write_mesh(&out.join(&convex_path), &hulls, Some(&piece_of))?;
        let volume = round6(p.volume);
        // YCB objects weigh what the YCB set publishes (density follows); the others, and YCB
        // parts without a published figure, get the importer's density.
        let published = c.id.strip_prefix("ycb-").and_then(ycb_masses::published_mass);
        let (mass, density) = match published {
            Some(mass) => (mass, round6(mass / volume)),
            None => (round6(volume * density), density),
        };
        objects.push(ObjectInfo {
            id: c.id.clone(),
            name: c.name.clone(),
            source: c.source.clone(),
            licence: c.licence.into(),
            split: *split,
            size: p.size.map(round6),
            min_width: round6(p.min_width),
            volume,
            density,
            mass,
            mesh: mesh_path,
            convex: convex_path,
            pieces: p.decomposition.pieces.len(),
            triangles: p.mesh.triangles.len(),
        });
    }
    let index_path = ObjectLibrary::index_path(out);
    let index = LibraryIndex { version: LIBRARY_VERSION, objects };
    let yaml = yaml_serde::to_string(&index).map_err(|error| ImportError::Index { path: index_path.clone(), error })?;
    let text = format!("# Written by `binpick assets import`; sources and licences in ATTRIBUTION.md.\n{yaml}");
    crate::atomic_file::write_bytes(&index_path, text.as_bytes())
        .map_err(|e| ImportError::Io { path: e.path, error: e.error })?;
    remove_orphans(out, &index.objects)?;
    Ok(index.objects)
}

fn remove_orphans(out: &Path, objects: &[ObjectInfo]) -> Result<(), ImportError> {
    let wanted: std::collections::HashSet<PathBuf> =
        objects.iter().flat_map(|o| [out.join(&o.mesh), out.join(&o.convex)]).collect();
    for sub in ["mesh", "convex"] {
        for path in list_dir(&out.join(sub))? {
            if path.extension().is_some_and(|e| e == "ply") && !wanted.contains(&path) {
                info!("removing {} (no longer in the index)", path.display());
                std::fs::remove_file(&path).map_err(|error| ImportError::Io { path: path.clone(), error })?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_six_digits() {
        assert_eq!(round6(0.123456789), 0.123457);
        assert_eq!(round6(1.23456789e-5), 1.23457e-5);
    }
}
