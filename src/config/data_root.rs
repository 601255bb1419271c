//! Where binpick's shipped data lives (`config/`, `robots/`, `scenes/`, `models/`), so that the
//! binary runs from any working directory: the `--data` flag, else `BINPICK_DATA`, else the
//! source checkout it was built from, else `<prefix>/share/binpick` beside an installed binary,
//! else the working directory.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::ConfigError;

/// The environment variable naming the data root.
pub const DATA_ENV: &str = "BINPICK_DATA";

/// A file every data root has: how a folder is recognised as one.
const MARKER: &str = "scenes/objects/index.yaml";

static FLAG: OnceLock<PathBuf> = OnceLock::new();

/// How the data root was chosen, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DataOrigin {
    /// `--data DIR`.
    Flag,
    /// The `BINPICK_DATA` environment variable.
    Environment,
    /// The source checkout the binary was built from.
    Checkout,
    /// `<prefix>/share/binpick` for a binary in `<prefix>/bin`.
    Installed,
    /// Nothing found: the working directory.
    WorkingDirectory,
}

impl std::fmt::Display for DataOrigin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DataOrigin::Flag => "from --data",
            DataOrigin::Environment => "from BINPICK_DATA",
            DataOrigin::Checkout => "the checkout the binary was built from",
            DataOrigin::Installed => "installed beside the binary",
            DataOrigin::WorkingDirectory => "the working directory: no checkout or installed data found",
        })
    }
}

/// The folder the shipped data is read from, and why that one.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataRoot {
    /// The folder holding `config/`, `robots/`, `scenes/`, `models/`.
    pub path: PathBuf,
    /// How that folder was chosen.
    pub origin: DataOrigin,
}

/// Sets the data root for this process (the `--data` flag); the first call wins.
pub fn set_data_root(path: PathBuf) {
    let _ = FLAG.set(path);
}

/// The data root by the rules of this module's doc.
pub fn data_root() -> DataRoot {
    let env = std::env::var_os(DATA_ENV).filter(|v| !v.is_empty()).map(PathBuf::from);
    let installed = std::env::current_exe().ok().and_then(|exe| Some(exe.parent()?.parent()?.join("share/binpick")));
    let mut root = choose(FLAG.get().cloned(), env, Path::new(env!("CARGO_MANIFEST_DIR")), installed);
    if root.origin == DataOrigin::WorkingDirectory {
        // Absolute, so that errors name the folder that was searched.
        root.path = std::env::current_dir().unwrap_or_default();
    }
    root
}

/// The choice itself, apart from the process's state (for tests); the working directory's
/// path is left empty.
fn choose(flag: Option<PathBuf>, env: Option<PathBuf>, checkout: &Path, installed: Option<PathBuf>) -> DataRoot {
    if let Some(path) = flag {
        return DataRoot { path, origin: DataOrigin::Flag };
    }
    if let Some(path) = env {
        return DataRoot { path, origin: DataOrigin::Environment };
    }
    if checkout.join(MARKER).is_file() {
        return DataRoot { path: checkout.to_path_buf(), origin: DataOrigin::Checkout };
    }
    match installed.filter(|p| p.join(MARKER).is_file()) {
        Some(path) => DataRoot { path, origin: DataOrigin::Installed },
        None => DataRoot { path: PathBuf::new(), origin: DataOrigin::WorkingDirectory },
    }
}

/// A shipped file or folder (`config/...`, `scenes/...`) under the data root.
pub fn project_file(relative: &str) -> PathBuf {
    data_root().path.join(relative)
}

/// Checks that the data root holds binpick's data; the error names the folder, how it was
/// chosen and how to choose another.
pub fn check_data_root() -> Result<DataRoot, ConfigError> {
    let root = data_root();
    if root.path.join(MARKER).is_file() {
        Ok(root)
    } else {
        let path = std::path::absolute(&root.path).unwrap_or(root.path);
        Err(ConfigError::DataRoot { path, origin: root.origin })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checkout() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
    }

    #[test]
    fn the_flag_wins_over_the_environment_and_the_environment_over_the_checkout() {
        let (flag, env) = (PathBuf::from("/a"), PathBuf::from("/b"));
        assert_eq!(choose(Some(flag.clone()), Some(env.clone()), &checkout(), None).path, flag);
        let chosen = choose(None, Some(env.clone()), &checkout(), None);
        assert_eq!((chosen.path, chosen.origin), (env, DataOrigin::Environment));
        assert_eq!(choose(None, None, &checkout(), None).origin, DataOrigin::Checkout);
    }

    #[test]
    fn without_a_checkout_the_installed_data_then_the_working_directory() {
        let gone = Path::new("/nonexistent/binpick-checkout");
        let chosen = choose(None, None, gone, Some(checkout()));
        assert_eq!((chosen.path, chosen.origin), (checkout(), DataOrigin::Installed));
        let chosen = choose(None, None, gone, Some(PathBuf::from("/nonexistent/share/binpick")));
        assert_eq!(chosen.origin, DataOrigin::WorkingDirectory);
        assert_eq!(chosen.path, PathBuf::new());
    }
}
