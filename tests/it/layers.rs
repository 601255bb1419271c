//! The one-way house (issue 17): every `crate::<module>` path in `src/` names a module of its
//! own layer or a lower one. Imports never run up the layers.
//!
//! The layers, lowest first (the one table of them, [`LAYERS`]):
//!
//! | layer | modules            | what it is                                              |
//! |-------|--------------------|---------------------------------------------------------|
//! | 0     | `atomic_file`, `geometry` | file writing, points, meshes, poses, PLY                |
//! | 1     | `config`           | the cell configuration                                  |
//! | 2     | `assets`, `scene`  | the object library; scene specs and states as data      |
//! | 3     | `robot`            | the UR5: model, kinematics, planning, timing            |
//! | 4     | `grasp`            | grasps, predictors, labels, AP evaluation               |
//! | 5     | `granet`           | the GraNet network, its samples and training loop       |
//! | 6     | `cell`, `calib`    | the pick loop against ports (arm, gripper, scanner); calibrating the cell through them |
//! | 7     | `sim`, `hw`        | the adapters: the rapier simulation and the real cell   |
//! | 8     | `viz`, `render`, `plot` | pictures and plots                                 |
//! | 9     | `app`              | the command line: clap, wiring adapters                 |
//! | 10    | `main`, `lib`      | the binary and the crate root                           |
//!
//! What is read, as `issue 17`'s counting script reads it: every `.rs` file under `src/`,
//! named by its top-level module (`src/grasp/eval/protocol.rs` is `grasp`); each file is cut at
//! its first `#[cfg(test)] mod tests` (tests may reach anywhere), files named `tests.rs` are
//! left out for the same reason, and every `crate::<name>` on a remaining line counts.
//! Grouped imports (`use crate::{a, b::c}`) count each top-level name in the group.

use std::path::{Path, PathBuf};

/// The layers, lowest first; a module may name its own layer's modules and lower ones.
const LAYERS: &[&[&str]] = &[
    &["atomic_file", "geometry"],
    &["config"],
    &["assets", "scene"],
    &["robot"],
    &["grasp"],
    &["granet"],
    &["cell", "calib"],
    &["sim", "hw"],
    &["viz", "render", "plot"],
    &["app"],
    &["main", "lib"],
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The text before the first `#[cfg(test)]` that is followed (after whitespace) by `mod tests`.
fn before_tests(text: &str) -> &str {
    let marker = "#[cfg(test)]";
    let mut from = 0;
    while let Some(at) = text[from..].find(marker) {
        let start = from + at;
        let rest = &text[start + marker.len()..];
        if rest.trim_start().starts_with("mod tests") {
            return &text[..start];
        }
        from = start + marker.len();
    }
    text
}

fn is_name_char(c: char) -> bool {
    c.is_ascii_lowercase() || c == '_'
}

/// The top-level module names a line reaches through `crate::`.
fn crate_names(line: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut rest = line;
    while let Some(at) = rest.find("crate::") {
        rest = &rest[at + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            // `crate::{a, b::c, d::{e, f}}`: the names at depth one.
            let mut depth = 1;
            let mut start_of_item = true;
            let mut chars = group.char_indices().peekable();
            while let Some((i, c)) = chars.next() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => start_of_item = true,
                    c if start_of_item && depth == 1 && is_name_char(c) => {
                        let name: String = group[i..].chars().take_while(|&c| is_name_char(c)).collect();
                        names.push(name);
                        start_of_item = false;
                    }
                    c if c.is_whitespace() => {}
                    _ => start_of_item = false,
                }
            }
        } else {
            let name: String = rest.chars().take_while(|&c| is_name_char(c)).collect();
            if !name.is_empty() {
                names.push(name);
            }
        }
    }
    names
}

/// Every import that runs up the layers, as `file:line: from -> to`.
fn upward_imports(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    let mut up = Vec::new();
    for path in files {
        let rel = path.strip_prefix(src).unwrap();
        if rel.file_name().is_some_and(|n| n == "tests.rs") {
            continue;
        }
        let first = rel.components().next().unwrap().as_os_str().to_str().unwrap();
        let top = first.strip_suffix(".rs").unwrap_or(first);
        let Some(own) = rank(top) else { continue };
        let text = std::fs::read_to_string(&path).unwrap();
        for (n, line) in before_tests(&text).lines().enumerate() {
            for name in crate_names(line) {
                if rank(&name).is_some_and(|r| r > own) {
                    up.push(format!("src/{}:{}: {top} -> {name}", rel.display(), n + 1));
                }
            }
        }
    }
    up
}

#[test]
fn no_import_runs_up_the_layers() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let up = upward_imports(&src);
    assert!(up.is_empty(), "{} imports run up the layers (see tests/it/layers.rs):\n{}", up.len(), up.join("\n"));
}

#[test]
fn every_top_level_module_has_a_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for entry in std::fs::read_dir(&src).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_str().unwrap().to_string();
        if path.is_dir() || path.extension().is_some_and(|e| e == "rs") {
            assert!(rank(&name).is_some(), "src/{name}: add it to a layer in tests/it/layers.rs");
        }
    }
}

#[test]
fn the_reader_finds_plain_and_grouped_paths_and_skips_tests() {
    assert_eq!(crate_names("use crate::sim::CellWorld;"), ["sim"]);
    assert_eq!(
        crate_names("let x = crate::render::point_colours(c, crate::render::ColourBy::Auto);"),
        ["render", "render"]
    );
    assert_eq!(crate_names("use crate::{geometry::Pose, sim::{a, b}, cell};"), ["geometry", "sim", "cell"]);
    assert!(crate_names("use super::x;").is_empty());
    let text = "use crate::a;\n#[cfg(test)]\nmod tests {\n use crate::b;\n}\n";
    assert_eq!(before_tests(text), "use crate::a;\n");
    assert_eq!(before_tests("#[cfg(test)]\nmod helpers;\nuse crate::c;"), "#[cfg(test)]\nmod helpers;\nuse crate::c;");
}
