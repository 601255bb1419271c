//! `binpick assets robot`: builds a shipped robot description (`robots/ur5/`) from a ROS
//! description package. The URDF text is kept as it is (joints, origins, limits, inertials)
//! except that visual elements are dropped and every collision mesh becomes a few convex
//! pieces (VHACD) in `collision/<link>.ply`, referenced by a relative path.

use std::collections::HashMap;
use std::fmt;
use std::path::{Path, PathBuf};

use nalgebra::Point3;

use super::model::{ModelError, RobotModel};
use crate::assets::convex::{self, ConvexError, Decomposition, VhacdOptions};
use crate::assets::meshio::{self, MeshFileError};
use crate::assets::meshops;
use crate::geometry::TriMesh;
use crate::geometry::ply::{self, PlyError};

/// Options of a robot description import (`binpick assets robot`).
#[derive(Debug, Clone)]
pub struct RobotImportOptions {
    /// The package's URDF (expanded from xacro: xacro is not run here).
    pub urdf: PathBuf,
    /// `NAME=DIR`: the folder that `package://NAME/` stands for (repeatable).
    pub packages: Vec<(String, PathBuf)>,
    /// Output folder: `<out>/<name>` and `<out>/collision/<link>.ply`.
    pub out: PathBuf,
    /// File name of the written URDF.
    pub name: String,
    /// Convex pieces per collision mesh at most.
    pub max_pieces: u32,
    /// VHACD voxels along a mesh's longest side.
    pub resolution: u32,
    /// Hulls with more vertices are simplified to about this many before the pieces are
    /// grown back over every mesh vertex.
    pub max_hull_vertices: usize,
    /// Source label for the URDF's header comment.
    pub source: String,
}

/// Why a robot description could not be converted.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DescriptionError {
    /// A file or folder could not be read, written or created.
    #[error("{path}: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// The source URDF is not valid URDF XML.
    #[error("{path}: not a valid URDF: {error}")]
    Parse {
        /// The source URDF.
        path: PathBuf,
        /// The URDF parser's error.
        error: urdf_rs::UrdfError,
    },
    /// A collision mesh of the source could not be found, read, decomposed or replaced.
    #[error("{urdf}: link `{link}`: mesh `{filename}`: {defect}")]
    Mesh {
        /// The source URDF.
        urdf: PathBuf,
        /// The link the mesh belongs to.
        link: String,
        /// The mesh's filename as the URDF writes it.
        filename: String,
        /// What went wrong.
        defect: MeshDefect,
    },
    /// A command-line option has an unusable value.
    #[error("--{option} {value}: {reason}")]
    Option {
        /// The option's name, without `--`.
        option: &'static str,
        /// The value given.
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// A convex piece file could not be written.
    #[error(transparent)]
    Ply(#[from] PlyError),
    /// The written description does not load back as a robot model.
    #[error("the written description does not load back: {0}")]
    Output(#[from] ModelError),
}

/// Why one collision mesh of the source could not be converted.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshDefect {
    /// A `package://` URI without a path after the package name.
    #[error("a package URI needs a path after the package name")]
    NoPathInPackage,
    /// A `package://NAME/` URI whose package was not given with `--package NAME=DIR`.
    #[error("package `{0}` is not given (--package {0}=DIR)")]
    UnknownPackage(String),
    /// The mesh file could not be read.
    #[error(transparent)]
    Read(#[from] MeshFileError),
    /// VHACD, or growing its pieces over the mesh, failed.
    #[error(transparent)]
    Convex(#[from] ConvexError),
    /// The filename does not occur verbatim in the URDF text (an escaped spelling, say), so
    /// it cannot be replaced by the converted file's.
    #[error("not found verbatim in the URDF text")]
    NotVerbatim,
}

/// One converted collision mesh.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvertedMesh {
    /// The link the mesh belongs to.
    pub link: String,
    /// The PLY file of its convex pieces.
    pub file: PathBuf,
    /// Triangles of the source mesh.
    pub source_triangles: usize,
    /// Convex pieces written.
    pub pieces: usize,
    /// Hull vertices of all pieces together.
    pub hull_vertices: usize,
    /// Farthest a source vertex lies outside every piece, metres (0 after covering, up to
    /// the hull tolerance).
    pub worst_outside: f64,
}

/// What a robot description import wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotImportSummary {
    /// The written URDF.
    pub urdf: PathBuf,
    /// Every converted collision mesh, in link order.
    pub meshes: Vec<ConvertedMesh>,
}

impl fmt::Display for RobotImportSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{:<16} {:>9} {:>6} {:>9} {:>12}  file", "link", "triangles", "pieces", "vertices", "outside mm")?;
        for m in &self.meshes {
            writeln!(
                f,
                "{:<16} {:>9} {:>6} {:>9} {:>12.2}  {}",
                m.link,
                m.source_triangles,
                m.pieces,
                m.hull_vertices,
                m.worst_outside * 1e3,
                m.file.display()
            )?;
        }
        writeln!(f, "wrote {} (loads back with {} collision meshes)", self.urdf.display(), self.meshes.len())
    }
}

/// Converts the description and checks that the result loads with a piece set per mesh.
pub fn run(options: &RobotImportOptions) -> Result<RobotImportSummary, DescriptionError> {
    let vhacd = vhacd_options(options)?;
    let source = &options.urdf;
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |error| DescriptionError::Io { path, error }
    };
    let text = std::fs::read_to_string(source).map_err(io(source))?;
    let robot =
        urdf_rs::read_from_string(&text).map_err(|error| DescriptionError::Parse { path: source.clone(), error })?;
    let collision_dir = options.out.join("collision");
    std::fs::create_dir_all(&collision_dir).map_err(io(&collision_dir))?;

    let mut text = drop_elements(&text, "visual");
    // Keyed by the source filename: a mesh shared by several links is converted once.
    let mut converted: HashMap<String, String> = HashMap::new();
    let mut meshes = Vec::new();
    for link in &robot.links {
        let mesh_collisions = link.collision.iter().filter_map(|c| match &c.geometry {
            urdf_rs::Geometry::Mesh { filename, .. } => Some(filename),
            _ => None,
        });
        for (i, filename) in mesh_collisions.enumerate() {
            if converted.contains_key(filename) {
                continue;
            }
            let fail = |defect: MeshDefect| DescriptionError::Mesh {
                urdf: source.clone(),
                link: link.name.clone(),
                filename: filename.clone(),
                defect,
            };
            let mesh_path = resolve(filename, source, &options.packages).map_err(fail)?;
            let mesh = meshio::read(&mesh_path, 1.0).map_err(|e| fail(e.into()))?.mesh;
            let welded = meshops::weld(&mesh);
            let mut pieces = convex::vhacd(&welded, &vhacd).map_err(|e| fail(e.into()))?;
            cover(&mut pieces, &welded.vertices).map_err(|e| fail(e.into()))?;
            let relative = if i == 0 {
                format!("collision/{}.ply", link.name)
            } else {
                format!("collision/{}_{i}.ply", link.name)
            };
            let (packed, piece_of) = pieces.packed();
            let file = options.out.join(&relative);
            ply::write_mesh(&file, &packed, Some(&piece_of))?;
            meshes.push(ConvertedMesh {
                link: link.name.clone(),
                file,
                source_triangles: mesh.triangles.len(),
                pieces: pieces.pieces.len(),
                hull_vertices: packed.vertices.len(),
                worst_outside: worst_outside(&welded.vertices, &pieces),
            });
            text = replace_attribute_value(&text, filename, &relative).map_err(fail)?;
            converted.insert(filename.clone(), relative);
        }
    }
    let text = with_header(&text, &options.source, source);
    let urdf = options.out.join(&options.name);
    std::fs::write(&urdf, text).map_err(io(&urdf))?;
    let model = RobotModel::load(&urdf)?;
    for m in &meshes {
        let loaded = model.collisions().iter().find(|c| c.link == m.link).map_or(0, |c| c.pieces.len());
        if loaded < m.pieces {
            return Err(ModelError::Structure {
                path: urdf,
                message: format!("link `{}` loads {loaded} pieces, {} were written", m.link, m.pieces),
            }
            .into());
        }
    }
    Ok(RobotImportSummary { urdf, meshes })
}

fn vhacd_options(options: &RobotImportOptions) -> Result<VhacdOptions, DescriptionError> {
    let bad = |option, value: String, reason: &str| DescriptionError::Option { option, value, reason: reason.into() };
    if !(1..=64).contains(&options.max_pieces) {
        return Err(bad("max-pieces", options.max_pieces.to_string(), "must be 1 to 64"));
    }
    if !(16..=256).contains(&options.resolution) {
        return Err(bad("resolution", options.resolution.to_string(), "must be 16 to 256"));
    }
    if options.max_hull_vertices < 8 {
        return Err(bad("max-hull-vertices", options.max_hull_vertices.to_string(), "must be at least 8"));
    }
    Ok(VhacdOptions {
        resolution: options.resolution,
        max_pieces: options.max_pieces,
        max_hull_vertices: options.max_hull_vertices,
        ..VhacdOptions::default()
    })
}

/// A mesh filename as a path: `package://NAME/...` through the given packages, `file://`
/// and plain paths relative to the URDF's folder.
fn resolve(filename: &str, urdf: &Path, packages: &[(String, PathBuf)]) -> Result<PathBuf, MeshDefect> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (name, inside) = rest.split_once('/').ok_or(MeshDefect::NoPathInPackage)?;
        let (_, dir) =
            packages.iter().find(|(n, _)| n == name).ok_or_else(|| MeshDefect::UnknownPackage(name.into()))?;
        return Ok(dir.join(inside));
    }
    let plain = filename.strip_prefix("file://").unwrap_or(filename);
    Ok(urdf.parent().unwrap_or(Path::new("")).join(plain))
}

/// The text without `<tag ...>...</tag>` elements (and their indentation and line break).
fn drop_elements(text: &str, tag: &str) -> String {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest
        .match_indices(&open)
        .map(|(i, _)| i)
        .find(|&i| rest[i + open.len()..].starts_with(|c: char| c.is_whitespace() || c == '>'))
    {
        let Some(end) = rest[start..].find(&close).map(|e| start + e + close.len()) else { break };
        out.push_str(rest[..start].trim_end_matches([' ', '\t']));
        rest = &rest[end..];
        rest = rest.strip_prefix("\r\n").or_else(|| rest.strip_prefix('\n')).unwrap_or(rest);
    }
    out.push_str(rest);
    out
}

/// Replaces the attribute value `old` (in either quote style) by `new`; an error when it
/// does not occur (an escaped spelling in the source, say).
fn replace_attribute_value(text: &str, old: &str, new: &str) -> Result<String, MeshDefect> {
    let mut out = text.to_owned();
    for q in ['"', '\''] {
        out = out.replace(&format!("{q}{old}{q}"), &format!("{q}{new}{q}"));
    }
    if out == text { Err(MeshDefect::NotVerbatim) } else { Ok(out) }
}

/// A comment saying where the file comes from, after the XML declaration.
fn with_header(text: &str, source: &str, urdf: &Path) -> String {
    let name = urdf.file_name().map_or_else(|| urdf.display().to_string(), |n| n.to_string_lossy().into_owned());
    let comment = format!(
        "<!-- Converted by `binpick assets robot` from {source}, {name}:\n     \
         visual elements dropped; collision meshes replaced by convex pieces (collision/<link>.ply,\n     \
         per-vertex `piece`). Links, joints, origins, axes, limits and inertials are the package's\n     \
         own. See LICENSE-NOTES.md. -->\n"
    );
    match text.strip_prefix("<?xml").and_then(|_| text.find("?>")) {
        Some(end) => {
            let end = end + 2;
            let after = text[end..].strip_prefix('\n').unwrap_or(&text[end..]);
            format!("{}\n{comment}{after}", &text[..end])
        }
        None => format!("{comment}{text}"),
    }
}

/// Points closer than this to a piece count as inside it.
const COVER_TOLERANCE: f64 = 1e-5;

/// Grows the pieces until every mesh vertex lies in one: VHACD and hull simplification
/// undercut the surface by a few millimetres, and collision pieces must not. Each outside
/// vertex joins the hull of the piece it is nearest to.
fn cover(pieces: &mut Decomposition, points: &[Point3<f32>]) -> Result<(), ConvexError> {
    let mut extra = vec![Vec::new(); pieces.pieces.len()];
    for p in points {
        let (piece, outside) = nearest_piece(pieces, p);
        if outside > COVER_TOLERANCE {
            extra[piece].push(*p);
        }
    }
    for (piece, extra) in pieces.pieces.iter_mut().zip(extra).filter(|(_, e)| !e.is_empty()) {
        let all: Vec<Point3<f32>> = piece.vertices.iter().copied().chain(extra).collect();
        *piece = convex::hull(&all)?;
    }
    Ok(())
}

/// The piece a point is least outside of, and how far outside it is (0 or less inside).
fn nearest_piece(pieces: &Decomposition, p: &Point3<f32>) -> (usize, f64) {
    let p = p.coords.cast::<f64>();
    pieces
        .pieces
        .iter()
        .map(|h| hull_planes(h).iter().map(|(n, d)| n.dot(&p) - d).fold(f64::NEG_INFINITY, f64::max))
        .enumerate()
        .fold((0, f64::INFINITY), |best, (i, d)| if d < best.1 { (i, d) } else { best })
}

/// Farthest any point lies outside all pieces (0 when every point is inside one).
fn worst_outside(points: &[Point3<f32>], pieces: &Decomposition) -> f64 {
    points.iter().map(|p| nearest_piece(pieces, p).1.max(0.0)).fold(0.0, f64::max)
}

/// Outward unit normals and offsets of a closed hull's faces.
fn hull_planes(hull: &TriMesh) -> Vec<(nalgebra::Vector3<f64>, f64)> {
    (0..hull.triangles.len())
        .filter_map(|t| {
            let [a, b, c] = hull.corners(t).map(|p| p.coords.cast::<f64>());
            let n = (b - a).cross(&(c - a)).try_normalize(1e-12)?;
            Some((n, n.dot(&a)))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visuals_are_dropped_with_their_lines() {
        let text =
            "<link name=\"a\">\n  <visual>\n    <geometry/>\n  </visual>\n  <visuals_keep/>\n  <collision/>\n</link>\n";
        assert_eq!(drop_elements(text, "visual"), "<link name=\"a\">\n  <visuals_keep/>\n  <collision/>\n</link>\n");
    }

    #[test]
    fn filenames_are_replaced_and_resolved() {
        let text = r#"<mesh filename="package://p/m/a.stl"/>"#;
        assert_eq!(
            replace_attribute_value(text, "package://p/m/a.stl", "collision/a.ply").unwrap(),
            r#"<mesh filename="collision/a.ply"/>"#
        );
        assert!(replace_attribute_value(text, "b.stl", "x").is_err());
        let packages = [("p".to_string(), PathBuf::from("/pkg"))];
        let urdf = Path::new("/d/r.urdf");
        assert_eq!(resolve("package://p/m/a.stl", urdf, &packages).unwrap(), Path::new("/pkg/m/a.stl"));
        assert_eq!(resolve("m/a.stl", urdf, &packages).unwrap(), Path::new("/d/m/a.stl"));
        assert!(resolve("package://q/a.stl", urdf, &packages).unwrap_err().to_string().contains("--package q=DIR"));
    }

    #[test]
    fn header_goes_after_the_declaration() {
        let out = with_header("<?xml version=\"1.0\"?>\n<robot/>\n", "pkg 1.0", Path::new("x/r.urdf"));
        assert!(
            out.starts_with("<?xml version=\"1.0\"?>\n<!-- Converted by `binpick assets robot` from pkg 1.0, r.urdf")
        );
        assert!(out.ends_with("-->\n<robot/>\n"));
    }

    #[test]
    fn coverage_is_measured_and_covering_grows_pieces_over_outside_points() {
        let cube = crate::geometry::shapes::cuboid([0.5; 3], [0.0; 3]);
        let pieces = Decomposition { pieces: vec![convex::hull(&cube.vertices).unwrap()], dropped: 0 };
        assert_eq!(worst_outside(&[Point3::new(0.1, 0.2, -0.3)], &pieces), 0.0);
        let outside = Point3::new(0.75, 0.0, 0.0);
        assert!((worst_outside(&[outside], &pieces) - 0.25).abs() < 1e-6);
        let mut grown = pieces.clone();
        cover(&mut grown, &[outside, Point3::origin()]).unwrap();
        assert_eq!(worst_outside(&[outside], &grown), 0.0);
        assert!((grown.volume() - 1.0 - 0.25 / 3.0).abs() < 1e-5, "a pyramid of height 0.25 on a unit face");
    }
}
