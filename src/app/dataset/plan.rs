//! What a dataset is made of, from the command line, a dataset spec file or an earlier
//! folder's `dataset.json`: the cell config and [`DatasetOptions`], which `dataset.json`
//! records whole so that the folder regenerates from it alone.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::GenerateOptions;
use crate::app::Error;
use crate::config::{CellConfig, ConfigFile, Invalid, project_file, resolve};
use crate::granet::dataset::{DATASET_FILE, DatasetError, DatasetInfo, FORMAT_VERSION, SAMPLE_EXTENSION, read_info};
use crate::scene::{SceneSet, SceneSpec};

/// The options a dataset follows from, besides the cell config: the scene set itself (not
/// its file, which may change), how many of its scenes, views per scene and the view seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetOptions {
    /// The scene set, in full.
    pub scene_set: SceneSet,
    /// The first `scenes` scenes of the set.
    pub scenes: usize,
    /// Captures per scene: view 0 from the configured scanner, the others moved.
    pub views: usize,
    /// Seed of the view poses.
    pub seed: u64,
}

/// A dataset spec file (`config/dataset-*.yaml`): the scene set's file (relative to the spec
/// file), and scenes, views and seed as [`DatasetOptions`] has them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetSpecFile {
    /// The scene set's YAML, relative to the spec file.
    pub scene_set: PathBuf,
    /// The first `scenes` scenes of the set.
    pub scenes: usize,
    /// Captures per scene.
    pub views: usize,
    /// Seed of the view poses.
    #[serde(default)]
    pub seed: u64,
}

impl ConfigFile for DatasetSpecFile {
    fn resolve_paths(&mut self, base: &Path) {
        resolve(base, &mut self.scene_set);
    }

    fn validate(&self) -> Result<(), Invalid> {
        if self.scenes == 0 {
            return Err(Invalid::new("scenes", self.scenes, "must be 1 or more"));
        }
        if self.views == 0 {
            return Err(Invalid::new("views", self.views, "must be 1 or more"));
        }
        Ok(())
    }
}

/// Everything a run needs to know about the dataset it makes.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The cell config the samples are made in.
    pub cell: CellConfig,
    /// Scene set, scenes, views and seed.
    pub options: DatasetOptions,
    /// Where the scene set came from, for the report.
    pub source: String,
}

impl Plan {
    /// The plan of `options`: `--from` an earlier `dataset.json`, a `--spec` file, or
    /// `--split` / `--scenes-file` with `--scenes`, `--views` and `--seed`.
    pub fn new(options: &GenerateOptions) -> Result<Self, Error> {
        let plan = if let Some(path) = &options.from {
            Self::from_info(path)?
        } else if let Some(path) = &options.spec {
            let spec: DatasetSpecFile = crate::config::load(path)?;
            let set = SceneSet::load(&spec.scene_set)?;
            Self {
                cell: crate::config::load_cell(options.config.as_deref())?,
                options: DatasetOptions { scene_set: set, scenes: spec.scenes, views: spec.views, seed: spec.seed },
                source: format!("{} ({})", spec.scene_set.display(), path.display()),
            }
        } else {
            let path = match (&options.scenes_file, options.split) {
                (Some(path), _) => path.clone(),
                (None, Some(split)) => project_file(&format!("scenes/{}.yaml", split.name())),
                (None, None) => return Err(option("--split", "give --split, --scenes-file, --spec or --from")),
            };
            let scenes = options.scenes.ok_or_else(|| option("--scenes", "give the number of scenes"))?;
            Self {
                cell: crate::config::load_cell(options.config.as_deref())?,
                options: DatasetOptions {
                    scene_set: SceneSet::load(&path)?,
                    scenes,
                    views: options.views,
                    seed: options.seed,
                },
                source: path.display().to_string(),
            }
        };
        plan.check()?;
        Ok(plan)
    }

    /// The options and cell config an earlier run recorded in `path` (a `dataset.json`).
    fn from_info(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path)
            .map_err(|error| Error::Dataset(DatasetError::Io { path: path.into(), error }))?;
        let corrupt = |reason: String| Error::Dataset(DatasetError::Corrupt { path: path.into(), reason });
        let info: DatasetInfo = serde_json::from_str(&text).map_err(|e| corrupt(e.to_string()))?;
        if info.format_version != FORMAT_VERSION {
            return Err(Error::Dataset(DatasetError::Version { path: path.into(), found: info.format_version }));
        }
        let options: DatasetOptions =
            serde_json::from_value(info.options).map_err(|e| corrupt(format!("options: {e}")))?;
        let cell: CellConfig = serde_json::from_value(info.config).map_err(|e| corrupt(format!("config: {e}")))?;
        for (what, check) in [("config", cell.validate()), ("options.scene_set", options.scene_set.validate())] {
            check.map_err(|e| corrupt(format!("{what}: {e}")))?;
        }
        Ok(Self { cell, options, source: path.display().to_string() })
    }

    fn check(&self) -> Result<(), Error> {
        let o = &self.options;
        if o.views == 0 {
            return Err(option("--views", "must be 1 or more"));
        }
        let available = o.scene_set.expand(self.cell.seeds.scenes).len();
        if o.scenes == 0 || o.scenes > available {
            return Err(option("--scenes", format!("{}: {} has {available} scenes", o.scenes, self.source)));
        }
        Ok(())
    }

    /// The scenes of the dataset, in order.
    pub fn scenes(&self) -> Vec<SceneSpec> {
        let mut specs = self.options.scene_set.expand(self.cell.seeds.scenes);
        specs.truncate(self.options.scenes);
        specs
    }

    /// `dataset.json` for a folder holding `samples` sample files.
    pub fn info(&self, samples: usize) -> DatasetInfo {
        DatasetInfo {
            format_version: FORMAT_VERSION,
            options: serde_json::to_value(&self.options).unwrap_or_default(),
            config: serde_json::to_value(&self.cell).unwrap_or_default(),
            scenes: self.options.scenes,
            views: self.options.views,
            samples,
        }
    }

    /// Creates `dir` with its `dataset.json`, or checks that the one there has the same
    /// options and config.
    pub fn check_folder(&self, dir: &Path) -> Result<(), Error> {
        let now = self.info(0);
        match read_info(dir)? {
            Some(earlier) => {
                let mismatch = |what: String| Err(Error::Dataset(DatasetError::Mismatch { dir: dir.into(), what }));
                if earlier.format_version != FORMAT_VERSION {
                    return mismatch(format!("format version {}", earlier.format_version));
                }
                if earlier.options != now.options {
                    return mismatch(format!("options {}", earlier.options));
                }
                if earlier.config != now.config {
                    return mismatch("another cell config".into());
                }
                Ok(())
            }
            None => {
                std::fs::create_dir_all(dir)
                    .map_err(|error| Error::Dataset(DatasetError::Io { path: dir.into(), error }))?;
                self.write_info(dir, count_samples(dir)?)
            }
        }
    }

    /// Writes `dataset.json` into `dir`, counting `samples` samples.
    pub fn write_info(&self, dir: &Path, samples: usize) -> Result<(), Error> {
        let text = serde_json::to_string_pretty(&self.info(samples)).unwrap_or_default();
        crate::atomic_file::write_bytes(&dir.join(DATASET_FILE), text.as_bytes())?;
        Ok(())
    }
}

fn option(option: &'static str, reason: impl Into<String>) -> Error {
    Error::Option { option, reason: reason.into() }
}

/// Sample files in `dir` (of every shard that writes there).
pub fn count_samples(dir: &Path) -> Result<usize, Error> {
    let entries =
        std::fs::read_dir(dir).map_err(|error| Error::Dataset(DatasetError::Io { path: dir.into(), error }))?;
    Ok(entries.flatten().filter(|e| e.path().extension().is_some_and(|x| x == SAMPLE_EXTENSION)).count())
}
