//! Source mesh readers for the importer: binary and ASCII STL, Wavefront OBJ with its
//! `o`/`g` groups (pybullet's procedural objects mark each convex piece with `o convex_N`).

use std::path::{Path, PathBuf};

use nalgebra::Point3;

use crate::geometry::TriMesh;

/// Why a source mesh file (STL or OBJ) could not be read.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MeshFileError {
    /// The file could not be read.
    #[error("{path}: cannot read: {error}")]
    Io {
        /// The mesh file.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
    /// A line of an ASCII STL or OBJ file could not be parsed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The mesh file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong with the line.
        message: String,
    },
    /// The file as a whole is not a mesh of its format (not UTF-8, truncated).
    #[error("{path}: {message}")]
    Format {
        /// The mesh file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// The extension is neither `.stl` nor `.obj`.
    #[error("{path}: unknown mesh format `{extension}` (expected .stl or .obj)")]
    UnknownFormat {
        /// The mesh file.
        path: PathBuf,
        /// Its extension, lower case.
        extension: String,
    },
}

/// A mesh as read from a file: a triangle soup or indexed mesh, and for OBJ files the
/// group (`o`/`g` section) of each triangle.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceMesh {
    /// The triangles, in metres after scaling.
    pub mesh: TriMesh,
    /// Group index of each triangle, numbered 0.. in file order; `None` for STL.
    pub groups: Option<Vec<u32>>,
}

/// Reads an `.stl` or `.obj` file, scaling coordinates by `scale` (to metres).
pub fn read(path: &Path, scale: f32) -> Result<SourceMesh, MeshFileError> {
    let bytes = std::fs::read(path).map_err(|error| MeshFileError::Io { path: path.into(), error })?;
    let extension = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let mut source = match extension.as_str() {
        "stl" => SourceMesh { mesh: parse_stl(&bytes, path)?, groups: None },
        "obj" => parse_obj(&bytes, path)?,
        _ => return Err(MeshFileError::UnknownFormat { path: path.into(), extension }),
    };
    for v in &mut source.mesh.vertices {
        *v *= scale;
    }
    Ok(source)
}

/// Parses STL bytes: binary when the size matches the triangle count in the header (some
/// binary files start with `solid` too), else ASCII. Returns a soup, three vertices a triangle.
pub fn parse_stl(bytes: &[u8], path: &Path) -> Result<TriMesh, MeshFileError> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if bytes.len() == 84 + 50 * count {
            return Ok(parse_binary_stl(&bytes[84..], count));
        }
    }
    if bytes.trim_ascii_start().starts_with(b"solid") {
        let text = std::str::from_utf8(bytes).map_err(|e| MeshFileError::Format {
            path: path.into(),
            message: format!("ASCII STL is not UTF-8: {e}"),
        })?;
        return parse_ascii_stl(text, path);
    }
    Err(MeshFileError::Format {
        path: path.into(),
        message: format!("{} bytes: neither a binary STL (84 + 50 n bytes) nor ASCII (`solid ...`)", bytes.len()),
    })
}

fn parse_binary_stl(records: &[u8], count: usize) -> TriMesh {
    let f32_at = |b: &[u8], i: usize| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
    let mut mesh = TriMesh::default();
    // Each 50-byte record: normal (ignored, recomputed from the winding), 3 corners, attribute.
    for (t, record) in records.chunks_exact(50).take(count).enumerate() {
        for k in 0..3 {
            let o = 12 + 12 * k;
            mesh.vertices.push(Point3::new(f32_at(record, o), f32_at(record, o + 4), f32_at(record, o + 8)));
        }
        let base = 3 * t as u32;
        mesh.triangles.push([base, base + 1, base + 2]);
    }
    mesh
}

fn parse_ascii_stl(text: &str, path: &Path) -> Result<TriMesh, MeshFileError> {
    let mut mesh = TriMesh::default();
    let mut in_facet = 0;
    for (n, line) in text.lines().enumerate() {
        let err = |message: String| MeshFileError::Parse { path: path.into(), line: n + 1, message };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("vertex") => {
                mesh.vertices.push(parse_point(&mut words, err)?);
                in_facet += 1;
            }
            Some("endfacet") => {
                if in_facet != 3 {
                    return Err(err(format!("facet has {in_facet} vertices (expected 3)")));
                }
                let base = mesh.vertices.len() as u32 - 3;
                mesh.triangles.push([base, base + 1, base + 2]);
                in_facet = 0;
            }
            _ => {}
        }
    }
    if in_facet != 0 {
        return Err(MeshFileError::Format { path: path.into(), message: "file ends inside a facet".into() });
    }
    Ok(mesh)
}

/// Parses OBJ text: `v`, `f` (any `v/vt/vn` form, negative indices, polygons fanned), and
/// `o`/`g` lines, each of which starts a new group. Other statements are ignored.
pub fn parse_obj(bytes: &[u8], path: &Path) -> Result<SourceMesh, MeshFileError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| MeshFileError::Format { path: path.into(), message: format!("OBJ is not UTF-8: {e}") })?;
    let mut mesh = TriMesh::default();
    let mut groups = Vec::new();
    // A group number is only used once a face follows, so empty groups leave no gap.
    let (mut next_group, mut group_has_faces) = (0u32, false);
    for (n, line) in text.lines().enumerate() {
        let err = |message: String| MeshFileError::Parse { path: path.into(), line: n + 1, message };
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => mesh.vertices.push(parse_point(&mut words, err)?),
            Some("o" | "g") if group_has_faces => {
                next_group += 1;
                group_has_faces = false;
            }
            Some("f") => {
                let corners = words.map(|w| obj_index(w, mesh.vertices.len(), err)).collect::<Result<Vec<u32>, _>>()?;
                if corners.len() < 3 {
                    return Err(err(format!("face has {} vertices", corners.len())));
                }
                for k in 1..corners.len() - 1 {
                    mesh.triangles.push([corners[0], corners[k], corners[k + 1]]);
                    groups.push(next_group);
                }
                group_has_faces = true;
            }
            _ => {}
        }
    }
    Ok(SourceMesh { mesh, groups: Some(groups) })
}

/// The 0-based vertex index of an OBJ face corner (`7`, `7/1`, `7//3`, `-1`), checked
/// against the `count` vertices defined so far; `err` places a message in the file.
fn obj_index(word: &str, count: usize, err: impl Fn(String) -> MeshFileError) -> Result<u32, MeshFileError> {
    let first = word.split('/').next().unwrap_or("");
    let index: i64 = first.parse().map_err(|_| err(format!("bad face corner `{word}`")))?;
    let resolved = if index < 0 { count as i64 + index } else { index - 1 };
    if index == 0 || resolved < 0 || resolved >= count as i64 {
        return Err(err(format!("face corner `{word}` does not name one of the {count} vertices defined so far")));
    }
    Ok(resolved as u32)
}

/// Three coordinates; NaN and infinities parse (the importer rejects them with the vertex named).
fn parse_point<'a>(
    words: &mut impl Iterator<Item = &'a str>,
    err: impl Fn(String) -> MeshFileError,
) -> Result<Point3<f32>, MeshFileError> {
    let mut c = [0.0f32; 3];
    for value in &mut c {
        let word = words.next().ok_or_else(|| err("expected 3 coordinates".into()))?;
        *value = word.parse().map_err(|_| err(format!("bad coordinate `{word}`")))?;
    }
    Ok(Point3::from(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    const TETRA: [[f32; 3]; 4] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    const FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

    fn binary_stl() -> Vec<u8> {
        let mut bytes = b"solid looks like ascii but is binary".to_vec();
        bytes.resize(80, 0);
        bytes.extend_from_slice(&4u32.to_le_bytes());
        for f in FACES {
            bytes.extend_from_slice(&[0; 12]);
            for i in f {
                TETRA[i].iter().for_each(|c| bytes.extend_from_slice(&c.to_le_bytes()));
            }
            bytes.extend_from_slice(&[0; 2]);
        }
        bytes
    }

    #[test]
    fn binary_stl_with_solid_header_reads_as_binary() {
        let mesh = parse_stl(&binary_stl(), Path::new("t.stl")).unwrap();
        assert_eq!((mesh.vertices.len(), mesh.triangles.len()), (12, 4));
        assert_eq!(mesh.vertices[5], Point3::new(0.0, 0.0, 1.0));
        assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-6);
    }

    #[test]
    fn ascii_stl_reads_and_reports_bad_lines() {
        let mut text = String::from("solid t\n");
        for f in FACES {
            text += "  facet normal 0 0 0\n    outer loop\n";
            for i in f {
                text += &format!("      vertex {} {} {}\n", TETRA[i][0], TETRA[i][1], TETRA[i][2]);
            }
            text += "    endloop\n  endfacet\n";
        }
        text += "endsolid t\n";
        let mesh = parse_stl(text.as_bytes(), Path::new("t.stl")).unwrap();
        assert_eq!(mesh.triangles.len(), 4);
        assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-6);

        let broken = text.replacen("vertex 1 0 0", "vertex 1 zero 0", 1);
        let message = parse_stl(broken.as_bytes(), Path::new("bad.stl")).unwrap_err().to_string();
        assert!(message.starts_with("bad.stl:") && message.contains("`zero`"), "{message}");
    }

    #[test]
    fn obj_groups_polygons_and_index_forms() {
        let text = "# two pieces\nmtllib x.mtl\no convex_0\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n\
                    f 1/1/1 2/2/2 3/3/3 4/4/4\no convex_1\ng same_piece\nv 0 0 1\nf -1 1//1 2\n";
        let source = parse_obj(text.as_bytes(), Path::new("t.obj")).unwrap();
        assert_eq!(source.mesh.triangles, vec![[0, 1, 2], [0, 2, 3], [4, 0, 1]]);
        assert_eq!(source.groups, Some(vec![0, 0, 1]));

        let message = parse_obj(b"v 0 0 0\nf 1 2 3\n", Path::new("o.obj")).unwrap_err().to_string();
        assert!(message.starts_with("o.obj:2:") && message.contains("`2`"), "{message}");
    }

    #[test]
    fn obj_nan_vertices_parse_so_the_importer_can_name_them() {
        let source = parse_obj(b"v nan nan nan\nv 0 0 0\nv 1 0 0\nf 1 2 3\n", Path::new("n.obj")).unwrap();
        assert!(source.mesh.vertices[0].x.is_nan());
        assert!(source.mesh.defect().unwrap().contains("vertex 0"));
    }

    #[test]
    fn read_scales_and_rejects_unknown_extensions() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.stl");
        std::fs::write(&path, binary_stl()).unwrap();
        let source = read(&path, 0.5).unwrap();
        assert_eq!(source.mesh.vertices[5], Point3::new(0.0, 0.0, 0.5));
        let other = dir.path().join("t.off");
        std::fs::write(&other, "OFF").unwrap();
        assert!(matches!(read(&other, 1.0), Err(MeshFileError::UnknownFormat { .. })));
    }
}
