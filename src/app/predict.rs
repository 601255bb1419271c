//! `binpick predict`: a PLY cloud in, grasps out. Reads the cloud, crops it to the cell's
//! bin, runs a predictor, drops grasps that collide (gripper fully open, as it comes down)
//! with the cloud or the cell, applies NMS, keeps the best N and writes them as JSON (or
//! `.npy`) with a picture.

use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use nalgebra::Point3;

use crate::cell::pictures::{GraspPicture, PictureSetup, Verdict};
use crate::geometry::ply::read_cloud;
use crate::grasp::baseline::SamplingStats;
use crate::grasp::collision::CollisionFilter;
use crate::grasp::collision::CollisionRejection;
use crate::grasp::predictor::Observation;
use crate::grasp::workspace::Workspace;
use crate::grasp::{Grasp, NMS_ROTATION_DEG, NMS_TRANSLATION, nms};
use crate::render::granet::write_stage_pngs;
use crate::render::grasps::{PICTURE_SIZE, write_grasp_picture};

/// Which predictor `binpick predict` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PredictChoice {
    /// The antipodal sampler (`grasp::baseline`).
    #[default]
    Baseline,
    /// GraNet from a model folder (`--model`).
    Granet,
}

/// Options of `binpick predict`.
#[derive(Debug, Clone, clap::Args)]
pub struct PredictOptions {
    /// PLY point cloud in the cell's base frame (`binpick scan` writes one).
    pub cloud: PathBuf,
    /// The grasp predictor.
    #[arg(long, value_enum, default_value_t)]
    pub predictor: PredictChoice,
    /// Grasps file: JSON, or graspnetAPI's (N, 17) array when it ends in `.npy`
    /// (default: the cloud's path with `.grasps.json`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Picture of the cloud with the best grasp as the 2F-85 and the other kept ones faint
    /// (default: the output's path with `.png`).
    #[arg(long)]
    pub picture: Option<PathBuf>,
    /// Grasps kept after filtering and NMS, best first.
    #[arg(long, default_value_t = 50)]
    pub top: usize,
    /// Cell config (default: the embedded config/sim.yaml): bin, scanner pose, collision filter.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Length unit of the PLY coordinates.
    #[arg(long, value_enum, default_value_t)]
    pub unit: super::args::UnitArg,
    /// Sensor origin in the cloud's frame: x y z, metres (default: the config's scanner).
    #[arg(long, num_args = 3, allow_negative_numbers = true, value_names = ["X", "Y", "Z"])]
    pub viewpoint: Option<Vec<f64>>,
    /// GraNet model folder (config.json + weights.bpk; default: models/granet-6k-tuned).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Seed of the predictor's sampling.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Keep the whole cloud instead of cropping it to the bin (and 0.1 m above its rim).
    #[arg(long)]
    pub no_crop: bool,
    /// Skip the collision filter.
    #[arg(long)]
    pub no_filter: bool,
}

/// What `binpick predict` did, for the terminal.
#[derive(Debug, Clone)]
pub struct PredictSummary {
    /// The predictor's name.
    pub predictor: String,
    /// Points in the cloud read.
    pub points: usize,
    /// Points left by the crop to the bin.
    pub cropped: usize,
    /// The baseline's sampling counts (`None` for GraNet).
    pub sampling: Option<SamplingStats>,
    /// Grasps predicted.
    pub predicted: usize,
    /// Grasps the collision filter kept (`None` with `--no-filter`).
    pub collision_free: Option<usize>,
    /// The most common rejection reasons with their counts.
    pub rejections: Vec<(String, usize)>,
    /// Grasps left by NMS.
    pub after_nms: usize,
    /// The grasps written, best first (at most `--top`).
    pub kept: Vec<Grasp>,
    /// Wall time of the prediction.
    pub predict_time: Duration,
    /// Wall time of the collision filter.
    pub filter_time: Duration,
    /// Wall time of the whole command.
    pub total_time: Duration,
    /// The files written.
    pub written: Vec<PathBuf>,
}

impl fmt::Display for PredictSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} points, {} after cropping to the bin", self.points, self.cropped)?;
        if let Some(s) = &self.sampling {
            writeln!(
                f,
                "{}: {} voxels, {} antipodal pairs from {} seeds, {} edge grasps from {} seeds",
                self.predictor, s.downsampled, s.pairs, s.seeds, s.edge_grasps, s.edge_seeds
            )?;
        }
        let ms = self.predict_time.as_secs_f64() * 1e3;
        writeln!(f, "{}: {} grasps predicted in {ms:.1} ms", self.predictor, self.predicted)?;
        match self.collision_free {
            Some(free) => {
                writeln!(f, "{free} collision-free in {:.1} ms", self.filter_time.as_secs_f64() * 1e3)?;
                for (why, n) in &self.rejections {
                    writeln!(f, "  {n:>6} rejected: {why}")?;
                }
            }
            None => writeln!(f, "collision filter skipped")?,
        }
        writeln!(f, "{} after NMS, {} kept", self.after_nms, self.kept.len())?;
        if let Some(best) = self.kept.first() {
            let t = best.pose.translation.vector;
            writeln!(
                f,
                "best: score {:.3} at ({:.3}, {:.3}, {:.3}) width {:.1} mm depth {:.1} mm",
                best.score,
                t.x,
                t.y,
                t.z,
                best.width * 1e3,
                best.depth * 1e3
            )?;
        }
        for path in &self.written {
            writeln!(f, "wrote {}", path.display())?;
        }
        write!(f, "total {:.1} ms", self.total_time.as_secs_f64() * 1e3)
    }
}

/// Rejection reasons without their counts, so equal causes group ("the palm hits the bin").
fn reason_key(why: &CollisionRejection) -> String {
    match why {
        CollisionRejection::Cloud { part, .. } => format!("cloud points in the {}", part.name()),
        other => other.to_string(),
    }
}

/// Runs `binpick predict`: read, crop, predict, filter, NMS, write the grasps and the picture.
pub fn run(options: &PredictOptions) -> Result<PredictSummary, super::Error> {
    let started = Instant::now();
    if options.top == 0 {
        return Err(super::Error::ZeroTop);
    }
    let cell = crate::config::load_cell(options.config.as_deref())?;
    let full = read_cloud(&options.cloud, options.unit.into())?;
    let points = full.len();
    let cloud = if options.no_crop {
        full.clone()
    } else {
        // The bin's cavity and 0.1 m above its rim, every point kept.
        let cropped = Workspace { margin: 0.0, above_rim: 0.1, points: usize::MAX }.crop(&full, &cell.bin, 0);
        if cropped.is_empty() && points > 0 {
            return Err(super::Error::EmptyCrop { path: options.cloud.clone(), points });
        }
        cropped
    };
    let viewpoint = match &options.viewpoint {
        Some(v) => Point3::new(v[0], v[1], v[2]),
        None => Point3::from(cell.scanner.isometry().translation.vector),
    };
    let observation = Observation::new(&cloud, viewpoint);
    let predict_error = |error| super::Error::Predict { path: options.cloud.clone(), error };
    let t = Instant::now();
    let mut granet_run = None;
    let (name, grasps, sampling) = match options.predictor {
        PredictChoice::Baseline => {
            let predictor = super::predictors::baseline(options.seed).expect("the default baseline config is valid");
            let (candidates, stats) = predictor.sample(&observation).map_err(predict_error)?;
            ("baseline", candidates.into_iter().map(|c| c.grasp).collect::<Vec<_>>(), Some(stats))
        }
        PredictChoice::Granet => {
            let run = super::predictors::granet(options.model.as_deref(), options.seed)?
                .run(&observation)
                .map_err(predict_error)?;
            granet_run = Some(run);
            ("granet", granet_run.as_ref().map(|r| r.grasps.clone()).unwrap_or_default(), None)
        }
    };
    let predict_time = t.elapsed();
    let predicted = grasps.len();
    let t = Instant::now();
    let (grasps, collision_free, rejections) = if options.no_filter {
        (grasps, None, Vec::new())
    } else {
        // As the pick loop does: the 2F-85 comes down fully open, so the fingers are tested
        // at the stroke; grasps wider than the stroke cannot close on anything.
        let filter = CollisionFilter::from_cell(&cloud, &cell)?;
        let stroke = cell.gripper.stroke;
        let mut counts: std::collections::BTreeMap<String, usize> = Default::default();
        let (narrow, wide): (Vec<Grasp>, Vec<Grasp>) = grasps.into_iter().partition(|g| g.width <= stroke);
        if !wide.is_empty() {
            counts.insert(format!("wider than the {:.0} mm stroke", stroke * 1e3), wide.len());
        }
        let open: Vec<Grasp> = narrow.iter().map(|g| Grasp { width: stroke, ..*g }).collect();
        let mut kept = Vec::new();
        for (grasp, verdict) in narrow.into_iter().zip(filter.check_all(&open)) {
            match verdict {
                Ok(()) => kept.push(grasp),
                Err(why) => *counts.entry(reason_key(&why)).or_default() += 1,
            }
        }
        let mut rejections: Vec<(String, usize)> = counts.into_iter().collect();
        rejections.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        rejections.truncate(5);
        let free = kept.len();
        (kept, Some(free), rejections)
    };
    let filter_time = t.elapsed();
    let mut kept = nms(&grasps, NMS_TRANSLATION, NMS_ROTATION_DEG);
    let after_nms = kept.len();
    kept.truncate(options.top);
    let out = options.out.clone().unwrap_or_else(|| default_out(&options.cloud));
    let picture = options.picture.clone().unwrap_or_else(|| out.with_extension("png"));
    for path in [&out, &picture] {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|error| super::Error::Create { path: dir.into(), source: error })?;
        }
    }
    if out.extension().is_some_and(|e| e == "npy") {
        crate::grasp::write_npy(&out, &kept)?;
    } else {
        crate::grasp::write_json(&out, &kept)?;
    }
    // The picture shows the whole cloud around the bin; the predictor saw the crop.
    let setup = PictureSetup::from_cell(&cell)?;
    let drawn = if options.no_crop { full } else { setup.region(&full) };
    let best = kept.first().copied();
    let file =
        options.cloud.file_name().map_or_else(|| options.cloud.display().to_string(), |f| f.to_string_lossy().into());
    let mut caption = vec![format!("{file} · {name}")];
    caption.push(match &best {
        Some(g) => format!(
            "best of {} grasps kept: score {:.3}, drawn as the 2F-85 (open); the others faint",
            kept.len(),
            g.score
        ),
        None => "no grasp kept".into(),
    });
    let free = collision_free.map_or_else(|| "collision filter skipped".to_string(), |n| format!("{n} collision-free"));
    caption.push(format!(
        "{points} points, {} to the predictor; {predicted} grasps predicted, {free}, {after_nms} after NMS",
        cloud.len()
    ));
    let faint = kept.iter().skip(1).copied().collect();
    let gripper = best.map(|g| setup.gripper_boxes(&g)).unwrap_or_default();
    let grasp_picture = GraspPicture { cloud: drawn, gripper, grasp: best, faint, caption, verdict: Verdict::NotRun };
    write_grasp_picture(&picture, None, &grasp_picture, PICTURE_SIZE)?;
    let mut written = vec![out, picture.clone()];
    if let Some(run) = &granet_run {
        // GraNet's stages beside the grasps picture: objectness and value per node.
        let (objects, values) = (picture.with_extension("objects.png"), picture.with_extension("values.png"));
        write_stage_pngs(run, &objects, &values, [1600, 700])?;
        written.extend([objects, values]);
    }
    Ok(PredictSummary {
        predictor: name.into(),
        points,
        cropped: cloud.len(),
        sampling,
        predicted,
        collision_free,
        rejections,
        after_nms,
        kept,
        predict_time,
        filter_time,
        total_time: started.elapsed(),
        written,
    })
}

/// The default output path for a cloud, as `run` chooses it.
pub fn default_out(cloud: &Path) -> PathBuf {
    cloud.with_extension("grasps.json")
}
