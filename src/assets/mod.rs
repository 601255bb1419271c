//! The object library: metadata index, surface meshes for scanning and annotation, and
//! convex pieces for physics. `import` builds it from the real meshes of PyPI packages.

pub mod convex;
pub mod import;
pub mod library;
pub mod meshio;
pub mod meshops;
pub mod shapes;
pub mod ycb_masses;

pub use library::{AssetError, LIBRARY_VERSION, ObjectInfo, ObjectLibrary, ObjectModel, Split};
