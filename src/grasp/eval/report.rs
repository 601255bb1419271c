//! What `binpick eval` writes: one record per scene (JSON lines), the Table I style rows
//! (seen / similar / novel) averaged over every view of the scenes of that split, where each
//! split's grasps went (evaluated, collided, empty, closed), and the tables as Markdown and JSON.

use serde::{Deserialize, Serialize};

use super::metrics::{SplitRow, TableSum};
use super::{EvalConfig, SceneResult};

/// The splits as rows, in the paper's order; scenes mixing splits get a `mixed` row.
pub const SPLITS: [&str; 3] = ["seen", "similar", "novel"];
/// The row of scenes whose objects come from more than one split.
pub const MIXED: &str = "mixed";

/// One object of an evaluated scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectRecord {
    /// Its scene label.
    pub label: u32,
    /// Its library id.
    pub id: String,
    /// Its split: `seen`, `similar` or `novel`.
    pub split: String,
}

/// One captured view of a scene, predicted and evaluated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViewRecord {
    /// Capture index within the scene.
    pub capture: u64,
    /// Points of the cloud the predictor was given.
    pub points: usize,
    /// Wall time of the prediction, milliseconds.
    pub predict_ms: f64,
    /// The predictor failed on this view: it counts as a view without grasps (AP 0).
    pub predict_error: Option<String>,
    /// The evaluation of the view's grasps.
    pub result: SceneResult,
}

/// One scene of an evaluation run, as a line of `scenes.jsonl`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneRecord {
    /// The scene set it comes from.
    pub set: String,
    /// The scene's name.
    pub scene: String,
    /// The seed it was generated with.
    pub seed: u64,
    /// The split of all its objects, or `mixed`.
    pub split: String,
    /// Its objects.
    pub objects: Vec<ObjectRecord>,
    /// Its evaluated views.
    pub views: Vec<ViewRecord>,
    /// The scene could not be generated, restored or scanned: it is left out of the table.
    pub error: Option<String>,
}

/// The whole report, as `table.json` holds it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    /// The predictor's name.
    pub predictor: String,
    /// The scene set files evaluated.
    pub scene_sets: Vec<String>,
    /// One row per split (seen, similar, novel, mixed).
    pub rows: Vec<SplitRow>,
    /// Scenes left out, as `<set>/<scene>`.
    pub failed_scenes: Vec<String>,
    /// Views whose prediction failed (they count as AP 0).
    pub predict_errors: usize,
    /// Where each split's grasps went, in the order of `rows`.
    #[serde(default)]
    pub grasps: Vec<SplitGrasps>,
    /// The evaluation constants used.
    pub config: EvalConfig,
}

/// Where the grasps of one split's views went, summed over its views: why AP is what it is.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SplitGrasps {
    /// The split, as in its row.
    pub split: String,
    /// Grasps the predictor gave (after the collision filter, when it ran).
    pub given: usize,
    /// Left after NMS.
    pub after_nms: usize,
    /// Evaluated: the protocol's best per object, what Precision@k counts.
    pub evaluated: usize,
    /// Evaluated grasps whose gripper holds a scene point in a finger or the bottom.
    pub collided: usize,
    /// Evaluated grasps with too few points between the fingers (and no collision).
    pub empty: usize,
    /// Evaluated grasps that close at some friction level (score above 0).
    pub closed: usize,
}

/// [`SplitGrasps`] for every row of `rows`, from the same scenes.
pub fn split_grasps(records: &[SceneRecord], rows: &[SplitRow]) -> Vec<SplitGrasps> {
    rows.iter()
        .map(|row| {
            let mut sum = SplitGrasps { split: row.split.clone(), ..SplitGrasps::default() };
            for v in split_scenes(records, &row.split).flat_map(|r| &r.views) {
                let r = &v.result;
                sum.given += r.input;
                sum.after_nms += r.after_nms;
                sum.evaluated += r.outcomes.len();
                sum.collided += r.outcomes.iter().filter(|o| o.collided).count();
                sum.empty += r.outcomes.iter().filter(|o| o.empty && !o.collided).count();
                sum.closed += r.outcomes.iter().filter(|o| o.score > 0.0).count();
            }
            sum
        })
        .collect()
}

/// The scenes of `split` that were evaluated (not left out).
fn split_scenes<'a>(records: &'a [SceneRecord], split: &'a str) -> impl Iterator<Item = &'a SceneRecord> {
    records.iter().filter(move |r| r.error.is_none() && r.split == split)
}

/// The split a scene's objects share, or [`MIXED`] (also for a scene with no objects).
pub fn scene_split(objects: &[ObjectRecord]) -> String {
    match objects.first() {
        Some(first) if objects.iter().all(|o| o.split == first.split) => first.split.clone(),
        _ => MIXED.into(),
    }
}

/// Rows for seen, similar and novel (always, empty ones without figures) and `mixed` when
/// any scene mixes splits: every view of every scene of the split weighs the same.
pub fn split_rows(records: &[SceneRecord], levels: &[f64]) -> Vec<SplitRow> {
    let mut names: Vec<&str> = SPLITS.to_vec();
    if records.iter().any(|r| r.error.is_none() && r.split == MIXED) {
        names.push(MIXED);
    }
    names
        .into_iter()
        .map(|name| {
            let mut sum = TableSum::default();
            let mut scenes = 0;
            for r in split_scenes(records, name) {
                scenes += 1;
                for v in &r.views {
                    sum.add(&v.result.precision);
                }
            }
            SplitRow { split: name.into(), scenes, views: sum.count, summary: sum.summary(levels) }
        })
        .collect()
}

/// The rows as a Markdown table in percent, as the paper's Table I.
pub fn markdown(report: &EvalReport) -> String {
    let mut s = format!(
        "# AP evaluation (graspnetAPI protocol)\n\npredictor `{}`, scene sets: {}\n\n",
        report.predictor,
        report.scene_sets.join(", ")
    );
    s.push_str("| split | scenes | views | AP | AP_0.8 | AP_0.4 |\n|---|---:|---:|---:|---:|---:|\n");
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.2}", 100.0 * v));
    for row in &report.rows {
        let s_ = row.summary.as_ref();
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            row.split,
            row.scenes,
            row.views,
            pct(s_.map(|x| x.ap)),
            pct(s_.and_then(|x| x.ap_08)),
            pct(s_.and_then(|x| x.ap_04)),
        ));
    }
    if report.grasps.iter().any(|g| g.evaluated > 0) {
        s.push_str("\nWhere the grasps went (summed over the views; shares of the evaluated ones):\n\n");
        s.push_str("| split | given | after NMS | evaluated | collided | empty | closed |\n");
        s.push_str("|---|---:|---:|---:|---:|---:|---:|\n");
        for g in report.grasps.iter().filter(|g| g.evaluated > 0) {
            let share = |n: usize| format!("{:.1} %", 100.0 * n as f64 / g.evaluated as f64);
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} |\n",
                g.split,
                g.given,
                g.after_nms,
                g.evaluated,
                share(g.collided),
                share(g.empty),
                share(g.closed)
            ));
        }
    }
    if !report.failed_scenes.is_empty() {
        s.push_str(&format!("\nLeft out (could not be built or scanned): {}\n", report.failed_scenes.join(", ")));
    }
    if report.predict_errors > 0 {
        s.push_str(&format!("\n{} views failed in the predictor and count as AP 0.\n", report.predict_errors));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::eval::GraspOutcome;
    use crate::grasp::eval::metrics::{ApSummary, precision_table};

    fn record(split: &str, scores: &[f64]) -> SceneRecord {
        let levels = EvalConfig::default().friction;
        let precision = precision_table(scores, &levels, 50);
        let summary = ApSummary::from_table(&precision, &levels);
        let result = SceneResult { input: 0, non_finite: 0, after_nms: 0, outcomes: Vec::new(), precision, summary };
        SceneRecord {
            set: "s".into(),
            scene: "x".into(),
            seed: 0,
            split: split.into(),
            objects: Vec::new(),
            views: vec![ViewRecord { capture: 0, points: 0, predict_ms: 0.0, predict_error: None, result }],
            error: None,
        }
    }

    #[test]
    fn rows_average_the_views_of_their_split_only() {
        let levels = EvalConfig::default().friction;
        let records = [record("novel", &[0.2; 50]), record("novel", &[]), record("seen", &[-1.0; 50])];
        let rows = split_rows(&records, &levels);
        assert_eq!(rows.iter().map(|r| r.split.as_str()).collect::<Vec<_>>(), SPLITS);
        let novel = rows[2].summary.as_ref().unwrap();
        assert!((novel.ap - 0.5).abs() < 1e-12, "one perfect, one empty view: {}", novel.ap);
        assert_eq!((rows[2].scenes, rows[0].summary.as_ref().unwrap().ap), (2, 0.0));
        assert!(rows[1].summary.is_none());
        let report = EvalReport {
            predictor: "p".into(),
            scene_sets: vec!["s".into()],
            rows,
            failed_scenes: vec!["bad".into()],
            predict_errors: 0,
            grasps: Vec::new(),
            config: EvalConfig::default(),
        };
        let md = markdown(&report);
        assert!(md.contains("| novel | 2 | 2 | 50.00 | 50.00 | 50.00 |") && md.contains("bad"), "{md}");
        assert!(!md.contains("Where the grasps went"), "no grasps evaluated, no table: {md}");
    }

    #[test]
    fn each_splits_grasps_are_counted_where_they_went() {
        let outcome = |collided: bool, empty: bool, score: f64| GraspOutcome {
            grasp: crate::grasp::Grasp {
                pose: nalgebra::Isometry3::identity(),
                width: 0.05,
                height: 0.02,
                depth: 0.02,
                score: 0.5,
                object: None,
            },
            object: 1,
            collided,
            empty,
            inner_points: 0,
            min_friction: None,
            score,
        };
        let mut seen = record("seen", &[0.2, -1.0, -1.0, -1.0]);
        let r = &mut seen.views[0].result;
        (r.input, r.after_nms) = (40, 9);
        r.outcomes = vec![
            outcome(false, false, 0.4),
            outcome(true, false, -1.0),
            outcome(true, true, -1.0),
            outcome(false, true, -1.0),
        ];
        let mut other = seen.clone();
        other.split = "novel".into();
        other.error = Some("left out".into());
        let records = [seen.clone(), seen, other];
        let rows = split_rows(&records, &EvalConfig::default().friction);
        let grasps = split_grasps(&records, &rows);
        let expected = SplitGrasps {
            split: "seen".into(),
            given: 80,
            after_nms: 18,
            evaluated: 8,
            collided: 4,
            empty: 2,
            closed: 2,
        };
        assert_eq!(grasps[0], expected);
        assert_eq!(
            grasps[2],
            SplitGrasps { split: "novel".into(), ..SplitGrasps::default() },
            "a left-out scene counts nowhere"
        );
        let report = EvalReport {
            predictor: "p".into(),
            scene_sets: vec!["s".into()],
            rows,
            failed_scenes: Vec::new(),
            predict_errors: 0,
            grasps,
            config: EvalConfig::default(),
        };
        let md = markdown(&report);
        assert!(md.contains("| seen | 80 | 18 | 8 | 50.0 % | 25.0 % | 25.0 % |"), "{md}");
        assert!(!md.contains("| novel | 0 | 0 | 0 |"), "a split without evaluated grasps has no row: {md}");
    }

    #[test]
    fn a_scene_split_is_its_objects_split_or_mixed() {
        let o = |split: &str| ObjectRecord { label: 1, id: "a".into(), split: split.into() };
        assert_eq!(scene_split(&[o("novel"), o("novel")]), "novel");
        assert_eq!(scene_split(&[o("novel"), o("seen")]), MIXED);
    }
}
