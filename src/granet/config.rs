//! `GraNetConfig`: the network's sizes — the paper's (`paper()`) and the CPU-sized default
//! shipped in `config/granet.yaml` (`cpu()`), loaded with `config::load` and validated — and
//! the options of its learning signal (`training`, `approach`) and of decoding (`decode`), the
//! paper's by default.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::approach::AllowedViews;
use super::crop::CylinderCrop;
use super::loss::{ScoreTargets, ViewTargets};
use super::network::GraspPointSelection;
use super::value_classes::ValueClassesFrom;
use crate::config::{ConfigError, ConfigFile, Invalid, in_range, parse, project_file};

/// The CPU-sized default, embedded so that it is at hand without the checkout.
pub const DEFAULT_GRANET_YAML: &str = include_str!("../../config/granet.yaml");

/// Every size of the network (docs/granet.md, 'Sizes', names them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraNetConfig {
    /// Input points sampled from the workspace crop.
    pub points: usize,
    /// Neighbours of every kNN graph (scene, GFE nodes, object nodes, grasp points).
    pub k: usize,
    /// SIGN hops p = 1..=hops.
    pub hops: usize,
    /// Nodes FPS keeps after the graph feature embedding.
    pub gfe_nodes: usize,
    /// Object nodes FPS picks for value prediction.
    pub object_nodes: usize,
    /// Grasp points: the top nodes by predicted value.
    pub grasp_nodes: usize,
    /// Approach views on the Fibonacci sphere.
    pub views: usize,
    /// In-plane angles i * pi / angles.
    pub angles: usize,
    /// Degree-of-value classes.
    pub value_classes: usize,
    /// How GPS picks the grasp points: `value` (GraNet) or `fps` (the paper's ablation).
    #[serde(default)]
    pub grasp_points: GraspPointSelection,
    /// Dropout probability of the hop MLPs and the GPG MLP (0..1).
    pub dropout: f64,
    /// The cylinder crop around each grasp point.
    pub crop: CropConfig,
    /// Hidden and output widths of the modules.
    pub widths: WidthConfig,
    /// Training targets (docs/granet.md, 'Learning signal'). Left out of a file: the paper's;
    /// written only when not the paper's, so a paper config serialises as it did before.
    #[serde(default, skip_serializing_if = "TrainingConfig::is_paper")]
    pub training: TrainingConfig,
    /// Which approach views the network may choose, in training and inference alike. Left
    /// out: all of them (the paper); written only when restricted.
    #[serde(default, skip_serializing_if = "ApproachConfig::is_unrestricted")]
    pub approach: ApproachConfig,
    /// How the heads' outputs become grasps (inference only: the weights do not depend on it).
    /// Left out: the paper's; written only when not the paper's.
    #[serde(default, skip_serializing_if = "DecodeConfig::is_paper")]
    pub decode: DecodeConfig,
}

/// What the heads are trained against; every field defaults to the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainingConfig {
    /// The view head's targets and how its MSE is averaged.
    pub view_targets: ViewTargets,
    /// Where the DoV classes come from: the dataset's (the paper's per-scene even bins) or
    /// recomputed from the stored values at training time.
    pub value_classes_from: ValueClassesFrom,
    /// Where the operation head's score is trained: the paper's positive best-angle slots or
    /// the labelled view's whole angle x depth grid. Written only when not the paper's, so the
    /// `train.json` of a run begun before the option still matches and resumes.
    #[serde(skip_serializing_if = "ScoreTargets::is_paper")]
    pub score_targets: ScoreTargets,
}

impl TrainingConfig {
    /// Whether every option is the paper's.
    pub fn is_paper(&self) -> bool {
        *self == Self::default()
    }
}

/// The approach views the network may choose (the cloud's frame, +z up).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ApproachConfig {
    /// Only views whose approach (the gripper's motion, grasp x) is within this angle of
    /// straight down (-z), degrees; `None`: every view (the paper).
    pub max_tilt_deg: Option<f64>,
}

impl ApproachConfig {
    /// Whether every view is allowed (no `max_tilt_deg`).
    pub fn is_unrestricted(&self) -> bool {
        self.max_tilt_deg.is_none()
    }
}

/// How grasps are decoded from the operation head (docs/granet.md, 'Decoding').
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DecodeConfig {
    /// Grasps per grasp point: 1 is the paper's (the angle of the largest angle logit); more
    /// adds, after it, the other in-plane angles with the highest scores, each at its
    /// best-scoring depth. At most `angles`.
    pub grasps_per_point: usize,
    /// The opening is the predicted contact width times this (then clipped to 0.1 m): 1.2 is
    /// graspnet-baseline's. The labels' widths are bare contact widths, so the margin is what
    /// keeps a finger clear of the object when the width head errs. In [1, 2].
    pub width_margin: f64,
    /// The depths (of `crop.depths`, metres) a grasp may take: each point's grasps take the
    /// best-scoring one of these. `None` (the paper's): every depth.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depths: Option<Vec<f64>>,
    /// What a grasp's score (its rank in NMS, evaluation and the pick loop) is.
    pub score: GraspScore,
    /// Each decoded grasp turned about its approach to the narrowest cut of the cloud and
    /// optionally centred on it (`grasp::refine`). `None` (the paper's): grasps as decoded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refine: Option<crate::grasp::refine::Refinement>,
}

/// The score decoding gives a grasp.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GraspScore {
    /// The operation head's score alone (the paper's).
    #[default]
    Operation,
    /// The operation score times the grasp point's predicted view score (for the view it was
    /// cropped along, negative read as 0) and its expected degree of value / (classes - 1): each
    /// level's prediction (point, view, grasp) counted once.
    Levels,
}

impl Default for DecodeConfig {
    fn default() -> Self {
        Self {
            grasps_per_point: 1,
            width_margin: PAPER_WIDTH_MARGIN,
            depths: None,
            score: GraspScore::Operation,
            refine: None,
        }
    }
}

/// graspnet-baseline's width margin: the predicted width is multiplied by it.
pub const PAPER_WIDTH_MARGIN: f64 = 1.2;

impl DecodeConfig {
    /// The indices into `crop_depths` that decoding may choose, in order (every one unless
    /// `depths` names some; names not among them are left out, as validation refuses them).
    pub fn depth_indices(&self, crop_depths: &[f64]) -> Vec<usize> {
        match &self.depths {
            None => (0..crop_depths.len()).collect(),
            Some(allowed) => (0..crop_depths.len()).filter(|&d| allowed.contains(&crop_depths[d])).collect(),
        }
    }

    /// Whether decoding is the paper's (one grasp per point at its width x 1.2, any depth,
    /// scored by the operation head).
    pub fn is_paper(&self) -> bool {
        *self == Self::default()
    }
}

/// The cylinder crop around each grasp point (metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CropConfig {
    /// Points kept per crop (padded by repeats when fewer fall inside).
    pub samples: usize,
    /// The cylinder's radius around the approach axis.
    pub radius: f64,
    /// How far behind the grasp point the cylinder starts.
    pub behind: f64,
    /// Where each crop ends ahead of the grasp point: one crop per gripper depth.
    pub depths: Vec<f64>,
}

/// Hidden and output widths of the modules (inputs and label-sized outputs follow from the
/// other fields: 3 coordinates in, 2 objectness classes, `value_classes`, `views`, 3 x `angles`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WidthConfig {
    /// Per-hop MLP phi_p: 3 -> hop_hidden -> hop.
    pub hop_hidden: usize,
    /// Width of H_p, H_local, h_global and H_pos.
    pub hop: usize,
    /// Position encoding sigma: 3 -> `position[0]` -> `position[1]` -> hop.
    pub position: [usize; 2],
    /// Node features after the GFE EdgeConv, kept by every residual EdgeConv after it.
    pub features: usize,
    /// OPS hidden layers: features -> .. -> 2.
    pub objectness: Vec<usize>,
    /// VPS hidden layers: features -> .. -> value_classes.
    pub value: Vec<usize>,
    /// GPG MLP hidden layers: features -> .. -> features.
    pub gpg: Vec<usize>,
    /// Approach head: features -> approach -> views -> views.
    pub approach: usize,
    /// Crop MLP: 3 -> .. (the last is the crop feature width).
    pub crop: Vec<usize>,
    /// Operation head hidden layers: crop feature -> .. -> 3 x angles.
    pub operation: Vec<usize>,
}

impl GraNetConfig {
    /// The paper's sizes (docs/granet.md).
    pub fn paper() -> Self {
        Self {
            points: 12000,
            k: 32,
            hops: 4,
            gfe_nodes: 7000,
            object_nodes: 2048,
            grasp_nodes: 512,
            views: 300,
            angles: 12,
            value_classes: 10,
            grasp_points: GraspPointSelection::Value,
            dropout: 0.2,
            crop: CropConfig { samples: 64, radius: 0.05, behind: 0.02, depths: vec![0.01, 0.02, 0.03, 0.04] },
            widths: WidthConfig {
                hop_hidden: 32,
                hop: 64,
                position: [32, 64],
                features: 256,
                objectness: vec![128, 64, 16],
                value: vec![64, 32],
                gpg: vec![512, 1024, 512],
                approach: 256,
                crop: vec![64, 128, 256],
                operation: vec![128, 128],
            },
            training: TrainingConfig::default(),
            approach: ApproachConfig::default(),
            decode: DecodeConfig::default(),
        }
    }

    /// A network small enough to train in seconds (tests, the overfit check): label-sized
    /// outputs as the paper, everything else a fraction of the CPU default.
    pub fn tiny() -> Self {
        Self {
            points: 768,
            k: 8,
            gfe_nodes: 384,
            object_nodes: 192,
            grasp_nodes: 48,
            crop: CropConfig { samples: 16, ..Self::paper().crop },
            widths: WidthConfig {
                hop_hidden: 8,
                hop: 16,
                position: [8, 16],
                features: 32,
                objectness: vec![16],
                value: vec![16],
                gpg: vec![64],
                approach: 32,
                crop: vec![16, 32],
                operation: vec![32],
            },
            ..Self::paper()
        }
    }

    /// The CPU-sized default, `config/granet.yaml` as embedded at build time.
    pub fn cpu() -> Result<Self, ConfigError> {
        parse(DEFAULT_GRANET_YAML, Path::new("<embedded config/granet.yaml>"), &project_file("config"))
    }

    /// The crop in the form `granet::crop` takes.
    pub fn cylinder_crop(&self) -> CylinderCrop {
        CylinderCrop {
            radius: self.crop.radius as f32,
            behind: self.crop.behind as f32,
            depths: self.crop.depths.iter().map(|&d| d as f32).collect(),
            samples: self.crop.samples,
        }
    }
}

fn count(field: &str, value: usize, lo: usize, hi: usize) -> Result<(), Invalid> {
    if (lo..=hi).contains(&value) { Ok(()) } else { Err(Invalid::new(field, value, format!("must be {lo}..={hi}"))) }
}

fn widths(field: &str, values: &[usize]) -> Result<(), Invalid> {
    if values.iter().all(|w| (1..=65536).contains(w)) {
        Ok(())
    } else {
        Err(Invalid::new(field, values, "every width must be 1..=65536"))
    }
}

impl ConfigFile for GraNetConfig {
    fn validate(&self) -> Result<(), Invalid> {
        count("points", self.points, 16, 1_000_000)?;
        count("gfe_nodes", self.gfe_nodes, 1, self.points)?;
        count("object_nodes", self.object_nodes, 1, self.gfe_nodes)?;
        count("grasp_nodes", self.grasp_nodes, 1, self.object_nodes)?;
        // Every graph down to the grasp points' needs k neighbours.
        count("k", self.k, 1, self.grasp_nodes.min(256))?;
        count("hops", self.hops, 1, 16)?;
        count("views", self.views, 1, 10_000)?;
        count("angles", self.angles, 1, 360)?;
        // DoV labels are stored as u8.
        count("value_classes", self.value_classes, 2, 256)?;
        if !(self.dropout.is_finite() && (0.0..1.0).contains(&self.dropout)) {
            return Err(Invalid::new("dropout", self.dropout, "must be in [0, 1)"));
        }
        let c = &self.crop;
        count("crop.samples", c.samples, 1, 4096)?;
        in_range("crop.radius", c.radius, 1e-4, 0.5)?;
        in_range("crop.behind", c.behind, 0.0, 0.5)?;
        if c.depths.is_empty()
            || c.depths.iter().any(|d| !(d.is_finite() && *d > 0.0 && *d <= 0.5))
            || c.depths.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(Invalid::new("crop.depths", &c.depths, "must be non-empty, increasing, in (0, 0.5]"));
        }
        let w = &self.widths;
        widths("widths.hop_hidden", &[w.hop_hidden])?;
        widths("widths.hop", &[w.hop])?;
        widths("widths.position", &w.position)?;
        widths("widths.features", &[w.features])?;
        widths("widths.objectness", &w.objectness)?;
        widths("widths.value", &w.value)?;
        widths("widths.gpg", &w.gpg)?;
        widths("widths.approach", &[w.approach])?;
        if w.crop.is_empty() {
            return Err(Invalid::new("widths.crop", &w.crop, "needs at least one layer"));
        }
        widths("widths.crop", &w.crop)?;
        widths("widths.operation", &w.operation)?;
        count("decode.grasps_per_point", self.decode.grasps_per_point, 1, self.angles)?;
        let margin = self.decode.width_margin;
        if !(1.0..=2.0).contains(&margin) {
            return Err(Invalid::new("decode.width_margin", margin, "must be in [1, 2]"));
        }
        if let Some(how) = self.decode.refine {
            if !(0.0..=90.0).contains(&how.range_deg) {
                return Err(Invalid::new("decode.refine.range_deg", how.range_deg, "must be in [0, 90]"));
            }
            if how.tip_clearance.is_some_and(|c| !(0.0..=0.05).contains(&c)) {
                return Err(Invalid::new("decode.refine.tip_clearance", how.tip_clearance, "must be in [0, 0.05] m"));
            }
        }
        if let Some(allowed) = &self.decode.depths {
            if allowed.is_empty() || allowed.iter().any(|d| !c.depths.contains(d)) {
                return Err(Invalid::new(
                    "decode.depths",
                    allowed,
                    format!("must be some of crop.depths {:?}", c.depths),
                ));
            }
        }
        if let Some(tilt) = self.approach.max_tilt_deg {
            if !(tilt.is_finite() && tilt > 0.0 && tilt <= 180.0) {
                return Err(Invalid::new("approach.max_tilt_deg", tilt, "must be in (0, 180] degrees, or null"));
            }
            if AllowedViews::within_tilt(self.views, tilt).count() == 0 {
                return Err(Invalid::new(
                    "approach.max_tilt_deg",
                    tilt,
                    format!("allows none of the {} views", self.views),
                ));
            }
        }
        Ok(())
    }
}
