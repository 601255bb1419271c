//! The campaign's tables: per scene run (the paper's Table II: scene, objects, attempts, SR,
//! CR, with the counts behind the rates), per scene set, and overall; as Markdown and CSV,
//! written into a run directory with the campaign report (`report.html` and its charts, drawn
//! through the `Pictures` port from [`CampaignReport`]); and the picture of one attempt.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::attempt::{AttemptEnd, AttemptReport, GripperAccount, StageTimes};
use super::pictures::{GraspPicture, PictureError, PictureSetup, Pictures, Verdict};
use super::trial_log::{ATTEMPTS_FILE, TrialLogError, read_raw_lines};
use super::trials::{AttemptRecord, Outcome, RunKey, SceneResult};

/// Counts summed over scene runs, and their rates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Totals {
    /// Scene runs.
    pub runs: usize,
    /// Objects placed in the bins.
    pub objects: usize,
    /// Pick attempts.
    pub attempts: u32,
    /// Attempts that delivered an object.
    pub successes: u32,
    /// Objects that left the bins.
    pub removed: usize,
    /// Mean over runs of each run's SR (the paper's average), 0 to 1.
    pub mean_sr: f64,
    /// Mean over runs of each run's CR, 0 to 1.
    pub mean_cr: f64,
}

impl Totals {
    /// Sums and means over `results`.
    pub fn of<'a>(results: impl IntoIterator<Item = &'a SceneResult>) -> Self {
        let mut t = Totals::default();
        for r in results {
            t.runs += 1;
            t.objects += r.objects;
            t.attempts += r.attempts;
            t.successes += r.successes;
            t.removed += r.removed;
            t.mean_sr += r.success_rate();
            t.mean_cr += r.completion_rate();
        }
        if t.runs > 0 {
            t.mean_sr /= t.runs as f64;
            t.mean_cr /= t.runs as f64;
        }
        t
    }

    /// Successful attempts over all attempts, and removed objects over all objects.
    pub fn pooled_rates(&self) -> (f64, f64) {
        let sr = if self.attempts == 0 { 0.0 } else { f64::from(self.successes) / f64::from(self.attempts) };
        let cr = if self.objects == 0 { 1.0 } else { self.removed as f64 / self.objects as f64 };
        (sr, cr)
    }
}

fn percent(rate: f64) -> String {
    format!("{:.1} %", rate * 100.0)
}

/// `summary.md`: every scene run, then per set and overall means (and pooled rates).
pub fn markdown(results: &[SceneResult]) -> String {
    let mut out = String::new();
    let predictors: std::collections::BTreeSet<&str> = results.iter().map(|r| r.predictor.as_str()).collect();
    let predictors: Vec<&str> = predictors.into_iter().collect();
    let _ = writeln!(out, "# Pick trials\n\nPredictor: {}. {} scene runs.\n", predictors.join(", "), results.len());
    out.push_str(
        "| set | scene | round | objects | attempts | successes | SR | removed | CR | knocked out | ended by |\n",
    );
    out.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
    for r in results {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {:?} |",
            r.run.set,
            r.run.scene,
            r.run.round,
            r.objects,
            r.attempts,
            r.successes,
            percent(r.success_rate()),
            r.removed,
            percent(r.completion_rate()),
            r.knocked_out,
            r.ended_by
        );
    }
    out.push_str("\n| set | runs | objects | attempts | mean SR | mean CR | pooled SR | pooled CR |\n");
    out.push_str("|---|---:|---:|---:|---:|---:|---:|---:|\n");
    let mut sets: Vec<&str> = results.iter().map(|r| r.run.set.as_str()).collect();
    sets.dedup();
    let all = Totals::of(results);
    let rows = sets.iter().map(|s| (*s, Totals::of(results.iter().filter(|r| r.run.set == *s))));
    for (name, t) in rows.chain([("all", all)]) {
        let (sr, cr) = t.pooled_rates();
        let _ = writeln!(
            out,
            "| {name} | {} | {} | {} | {} | {} | {} | {} |",
            t.runs,
            t.objects,
            t.attempts,
            percent(t.mean_sr),
            percent(t.mean_cr),
            percent(sr),
            percent(cr)
        );
    }
    out
}

/// `scenes.csv`: one row per scene run.
pub fn csv(results: &[SceneResult]) -> String {
    let mut out =
        String::from("set,scene,round,seed,predictor,objects,attempts,successes,sr,removed,cr,knocked_out,ended_by\n");
    for r in results {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{:.4},{},{:.4},{},{:?}",
            r.run.set,
            r.run.scene,
            r.run.round,
            r.run.seed,
            r.predictor,
            r.objects,
            r.attempts,
            r.successes,
            r.success_rate(),
            r.removed,
            r.completion_rate(),
            r.knocked_out,
            r.ended_by
        );
    }
    out
}

/// The folder of the attempt pictures in a run directory.
pub const PICTURES_DIR: &str = "pictures";
/// The folder of their thumbnails in a run directory.
pub const THUMBNAILS_DIR: &str = "thumbnails";
/// The campaign report beside `summary.md`.
pub const REPORT_FILE: &str = "report.html";

/// Writes `scenes.csv`, `summary.md` and the campaign report (`report.html` and the charts as
/// PNGs, linked from `summary.md`) into `dir`, reading the attempts from its `attempts.jsonl`;
/// returns the summary with the mean rates. A report that cannot be drawn is logged, not
/// fatal: the tables are the log's.
pub fn write_tables(dir: &Path, results: &[SceneResult], pictures: &dyn Pictures) -> Result<String, TrialLogError> {
    let report = CampaignReport::read(dir, results)?;
    let charts = pictures.report(dir, &report).unwrap_or_else(|e| {
        tracing::warn!(dir = %dir.display(), error = %e, "could not write the campaign report");
        Vec::new()
    });
    let mut summary = markdown(results);
    if !charts.is_empty() {
        let _ = writeln!(summary, "\n## Charts\n\nEvery attempt with its picture: [{REPORT_FILE}]({REPORT_FILE}).\n");
        for (title, path) in &charts {
            let _ = writeln!(summary, "![{title}]({})\n", path.display());
        }
    }
    for (name, text) in [("scenes.csv", csv(results)), ("summary.md", summary.clone())] {
        let path = dir.join(name);
        crate::atomic_file::write_bytes(&path, text.as_bytes())
            .map_err(|e| TrialLogError::Io { path, error: e.error })?;
    }
    let t = Totals::of(results);
    Ok(format!("{summary}\nmean SR {:.1} %, mean CR {:.1} %", t.mean_sr * 100.0, t.mean_cr * 100.0))
}

/// How an attempt ended, as the report counts them: each attempt is exactly one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndKind {
    /// An object reached the drop zone.
    Carried,
    /// The gripper closed on something, and nothing reached the drop zone.
    Dropped,
    /// The gripper closed on nothing.
    Empty,
    /// No grasp survived to the planner.
    NoGrasp,
    /// No grasp tried has an executable motion.
    NoPlan,
    /// The scanner, the predictor, the arm or the gripper failed.
    Fault,
}

impl EndKind {
    /// Every kind, in the report's order.
    pub const ALL: [EndKind; 6] =
        [EndKind::Carried, EndKind::Dropped, EndKind::Empty, EndKind::NoGrasp, EndKind::NoPlan, EndKind::Fault];

    /// The kind as the report names it.
    pub fn name(self) -> &'static str {
        match self {
            EndKind::Carried => "carried",
            EndKind::Dropped => "dropped",
            EndKind::Empty => "empty",
            EndKind::NoGrasp => "no grasp",
            EndKind::NoPlan => "no plan",
            EndKind::Fault => "fault",
        }
    }

    /// The kind of an attempt that ended at the ports as `end` (`end`'s tag and, for an
    /// executed pick, the gripper's account) with the referee's `outcome`.
    fn of(end: &str, gripper: Option<&str>, outcome: Outcome) -> Self {
        match (outcome, end, gripper) {
            (Outcome::Delivered, ..) => EndKind::Carried,
            (_, "executed", Some("closed_on_nothing")) => EndKind::Empty,
            (_, "executed", _) => EndKind::Dropped,
            (_, "no_grasp", _) => EndKind::NoGrasp,
            (_, "no_plan", _) => EndKind::NoPlan,
            _ => EndKind::Fault,
        }
    }
}

/// One attempt as the report shows it, read back from `attempts.jsonl`.
#[derive(Debug, Clone, PartialEq)]
pub struct AttemptSummary {
    /// The scene run it belongs to.
    pub run: RunKey,
    /// Its number in the scene run, from 0.
    pub attempt: u32,
    /// The predictor's name.
    pub predictor: String,
    /// The referee's outcome.
    pub outcome: Outcome,
    /// How the report counts it.
    pub kind: EndKind,
    /// Why it ended so, when the ports said (no grasp, no plan, a fault).
    pub reason: Option<String>,
    /// The executed grasp's score, else the best candidate's.
    pub score: Option<f64>,
    /// Wall time per stage.
    pub times: StageTimes,
    /// The picture, relative to the run directory, when one was drawn.
    pub picture: Option<PathBuf>,
    /// The thumbnail's PNG, when one was drawn.
    pub thumbnail: Option<Vec<u8>>,
}

/// What the campaign report draws: the scene runs and every attempt of them.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignReport {
    /// The scene runs, as in `scenes.jsonl`.
    pub results: Vec<SceneResult>,
    /// Their attempts, in log order.
    pub attempts: Vec<AttemptSummary>,
}

/// `<scene>-r<round>-a<attempt>-<outcome>.png`: an attempt's picture (and thumbnail) name.
pub fn picture_name(run: &RunKey, attempt: u32, outcome: Outcome) -> String {
    format!("{}-r{}-a{}-{}.png", run.scene, run.round, attempt, outcome.name())
}

impl CampaignReport {
    /// The attempts of `results` from `dir`'s `attempts.jsonl`, with their pictures where drawn.
    pub fn read(dir: &Path, results: &[SceneResult]) -> Result<Self, TrialLogError> {
        let path = dir.join(ATTEMPTS_FILE);
        let mut attempts = Vec::new();
        for (i, line) in read_raw_lines(&path)?.iter().enumerate() {
            let parse = |message: String| TrialLogError::Parse { path: path.clone(), line: i + 1, message };
            let value: serde_json::Value = serde_json::from_str(line).map_err(|e| parse(e.to_string()))?;
            let run: RunKey = serde_json::from_value(value.clone()).map_err(|e| parse(e.to_string()))?;
            if !results.iter().any(|r| r.run == run) {
                continue;
            }
            let field = |name: &str| value.get(name).cloned().unwrap_or_default();
            let outcome: Outcome =
                serde_json::from_value(field("outcome")).map_err(|e| parse(format!("outcome: {e}")))?;
            let times: StageTimes = serde_json::from_value(field("times")).map_err(|e| parse(format!("times: {e}")))?;
            let attempt = field("attempt").as_u64().ok_or_else(|| parse("no attempt number".into()))? as u32;
            let end = field("end");
            let text = |v: &serde_json::Value, name: &str| v.get(name).and_then(|t| t.as_str()).map(str::to_string);
            let tag = text(&end, "end").unwrap_or_default();
            let score =
                ["chosen", "best_candidate"].iter().find_map(|k| field(k).get("score").and_then(|s| s.as_f64()));
            let name = picture_name(&run, attempt, outcome);
            let picture = Path::new(PICTURES_DIR).join(&name);
            let thumbnail = std::fs::read(dir.join(THUMBNAILS_DIR).join(&name)).ok();
            attempts.push(AttemptSummary {
                kind: EndKind::of(&tag, text(&end, "gripper").as_deref(), outcome),
                reason: text(&end, "reason"),
                predictor: text(&value, "predictor").unwrap_or_default(),
                picture: dir.join(&picture).is_file().then_some(picture),
                run,
                attempt,
                outcome,
                score,
                times,
                thumbnail,
            });
        }
        Ok(Self { results: results.to_vec(), attempts })
    }

    /// The predictors in the campaign, in order of first appearance.
    pub fn predictors(&self) -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for r in &self.results {
            if !names.contains(&r.predictor) {
                names.push(r.predictor.clone());
            }
        }
        names
    }

    /// Mean SR and CR over the rounds of every (set, scene, predictor), in campaign order.
    pub fn per_scene(&self) -> Vec<(String, Totals)> {
        let mut keys: Vec<(&str, &str, &str)> = Vec::new();
        for r in &self.results {
            let key = (r.run.set.as_str(), r.run.scene.as_str(), r.predictor.as_str());
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
        let many = self.predictors().len() > 1;
        keys.into_iter()
            .map(|(set, scene, predictor)| {
                let runs = self.results.iter().filter(|r| {
                    (r.run.set.as_str(), r.run.scene.as_str(), r.predictor.as_str()) == (set, scene, predictor)
                });
                let name = if many { format!("{scene} ({predictor})") } else { scene.to_string() };
                (name, Totals::of(runs))
            })
            .collect()
    }

    /// Attempts per [`EndKind`] (in [`EndKind::ALL`]'s order) for every predictor.
    pub fn end_counts(&self) -> Vec<(String, [u32; 6])> {
        self.predictors()
            .into_iter()
            .map(|p| {
                let mut counts = [0; 6];
                for a in self.attempts.iter().filter(|a| a.predictor == p) {
                    counts[EndKind::ALL.iter().position(|k| *k == a.kind).unwrap_or(5)] += 1;
                }
                (p, counts)
            })
            .collect()
    }
}

/// The picture of an attempt: the capture in and around the bin, the gripper where the grasp
/// was executed, the candidates turned down, and a caption of `title` and `what_happened`
/// with the attempt's score, counts and stage times. `None` without a capture (the scanner failed).
pub fn attempt_picture(
    setup: &PictureSetup,
    report: &AttemptReport,
    title: String,
    what_happened: String,
    verdict: Verdict,
) -> Option<GraspPicture> {
    let capture = report.capture.as_ref()?;
    let cloud = setup.region(capture);
    let c = &report.counts;
    let mut caption = vec![title, what_happened];
    let grasp = report.chosen.or(report.best_candidate);
    let mut counts = match grasp {
        Some(g) if report.chosen.is_some() => format!("executed grasp's score {:.3}; ", g.score),
        Some(g) => format!("best candidate's score {:.3}; ", g.score),
        None => String::new(),
    };
    counts += &format!(
        "{} grasps predicted, {} collision-free, {} after NMS, {} turned down by the planner",
        c.predicted, c.collision_free, c.after_nms, c.plan_rejected
    );
    if !report.rejected.is_empty() {
        counts += &format!(" ({} drawn faintly)", report.rejected.len());
    }
    caption.push(counts);
    let t = &report.times;
    let stages =
        [("scan", t.scan), ("predict", t.predict), ("filter", t.filter), ("plan", t.plan), ("execute", t.execute)];
    let mut times: Vec<String> =
        stages.iter().filter(|(_, s)| *s > 0.0).map(|(name, s)| format!("{name} {:.0} ms", s * 1e3)).collect();
    times.push(format!("{} points to the predictor, {} drawn", c.cloud_points, cloud.len()));
    caption.push(times.join(" · "));
    Some(GraspPicture {
        gripper: report.chosen.map(|g| setup.gripper_boxes(&g)).unwrap_or_default(),
        grasp: report.chosen,
        faint: report.rejected.clone(),
        cloud,
        caption,
        verdict,
    })
}

/// How an attempt ended at the ports, in words: the gripper's account, or why nothing ran.
pub fn end_text(end: &AttemptEnd) -> String {
    match end {
        AttemptEnd::Executed { gripper } => format!(
            "the gripper {}",
            match gripper {
                GripperAccount::HeldToDrop => "held an object to the drop zone",
                GripperAccount::ClosedOnNothing => "closed on nothing",
                GripperAccount::LostOnTheWay => "lost its object on the way",
            }
        ),
        AttemptEnd::NoGrasp { reason, .. } => format!("no grasp: {reason}"),
        AttemptEnd::NoPlan { tried, reason } => format!("no plan for any of {tried} grasps; the best: {reason}"),
        AttemptEnd::ScannerFailed { reason } => format!("the scanner failed: {reason}"),
        AttemptEnd::PredictorFailed { reason } => format!("the predictor failed: {reason}"),
        AttemptEnd::ExecutionFailed { reason } => format!("the pick faulted: {reason}"),
    }
}

/// What an attempt did, for its caption: the referee's outcome, and how it ended at the ports.
/// What an attempt achieved and how it ended, in a line: a picture's caption, a recording's summary.
pub fn what_happened(record: &AttemptRecord) -> String {
    let outcome = match record.outcome {
        Outcome::Delivered => format!("DELIVERED {} to the drop zone", record.removed.join(", ")),
        Outcome::KnockedOut => {
            format!("KNOCKED OUT {}: off the bin, not in the drop zone", record.knocked_out.join(", "))
        }
        Outcome::NothingRemoved => "NOTHING REMOVED".to_string(),
    };
    let end = end_text(&record.report.end);
    format!("{outcome} · {end}")
}

/// `pictures/<scene>-r<round>-a<attempt>-<outcome>.png` in the run directory `dir`, and its
/// thumbnail in `thumbnails/`: the attempt's picture. A failure to draw is logged, not fatal:
/// the run goes on.
pub fn draw_attempt(dir: &Path, record: &AttemptRecord, setup: &PictureSetup, pictures: &dyn Pictures) {
    let report = record.report;
    let title = format!(
        "{} · round {} · attempt {} · {}",
        record.run.scene, record.run.round, record.attempt, record.predictor
    );
    let verdict = match (record.outcome, &report.end) {
        (Outcome::Delivered, _) => Verdict::Success,
        (_, AttemptEnd::Executed { .. }) => Verdict::Failure,
        _ => Verdict::NotRun,
    };
    let Some(picture) = attempt_picture(setup, report, title, what_happened(record), verdict) else { return };
    let name = picture_name(record.run, record.attempt, record.outcome);
    let (full, small) = (dir.join(PICTURES_DIR), dir.join(THUMBNAILS_DIR));
    let drawn = [&full, &small]
        .iter()
        .try_for_each(std::fs::create_dir_all)
        .map_err(PictureError::from)
        .and_then(|()| pictures.attempt(&full.join(&name), Some(&small.join(&name)), &picture));
    if let Err(e) = drawn {
        tracing::warn!(picture = %name, error = %e, "could not draw the attempt");
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::trials::{RunKey, TrialEnd};

    fn run(index: usize, set: &str, objects: usize, attempts: u32, successes: u32, removed: usize) -> SceneResult {
        SceneResult {
            run: RunKey { index, set: set.into(), scene: format!("{set}-{index}"), round: 0, seed: 1 },
            predictor: "baseline".into(),
            objects,
            attempts,
            successes,
            removed,
            knocked_out: 0,
            ended_by: TrialEnd::AttemptBudget,
        }
    }

    #[test]
    fn the_report_reads_the_attempts_of_its_runs_and_counts_how_each_ended() {
        use serde_json::json;
        let dir = tempfile::tempdir().unwrap();
        let results = [run(0, "a", 2, 3, 1, 1), run(1, "a", 1, 1, 0, 0)];
        let line = |index: usize, attempt: u32, end: serde_json::Value, outcome: &str| {
            let times = json!({"scan": 0.1, "predict": 0.2, "filter": 0.0, "plan": 0.0, "execute": 0.0});
            json!({"index": index, "set": "a", "scene": format!("a-{index}"), "round": 0, "seed": 1,
                "attempt": attempt, "predictor": "baseline", "end": end, "chosen": null,
                "best_candidate": {"score": 0.5}, "times": times, "outcome": outcome})
            .to_string()
        };
        let lines = [
            line(0, 0, json!({"end": "executed", "gripper": "held_to_drop"}), "delivered"),
            line(0, 1, json!({"end": "executed", "gripper": "closed_on_nothing"}), "nothing_removed"),
            line(0, 2, json!({"end": "no_grasp", "predicted": 0, "reason": "none left"}), "nothing_removed"),
            line(1, 0, json!({"end": "executed", "gripper": "lost_on_the_way"}), "knocked_out"),
            line(7, 0, json!({"end": "no_plan", "tried": 1, "reason": "x"}), "nothing_removed"),
        ];
        std::fs::write(dir.path().join(ATTEMPTS_FILE), lines.join("\n") + "\n").unwrap();
        for folder in [PICTURES_DIR, THUMBNAILS_DIR] {
            std::fs::create_dir_all(dir.path().join(folder)).unwrap();
            std::fs::write(dir.path().join(folder).join("a-0-r0-a0-delivered.png"), b"png").unwrap();
        }
        let report = CampaignReport::read(dir.path(), &results).unwrap();
        let kinds: Vec<EndKind> = report.attempts.iter().map(|a| a.kind).collect();
        assert_eq!(kinds, [EndKind::Carried, EndKind::Empty, EndKind::NoGrasp, EndKind::Dropped], "run 7 is not ours");
        assert_eq!(report.end_counts(), [("baseline".to_string(), [1, 1, 1, 1, 0, 0])]);
        let first = &report.attempts[0];
        assert_eq!(first.picture.as_deref(), Some(Path::new("pictures/a-0-r0-a0-delivered.png")));
        assert_eq!(first.thumbnail.as_deref(), Some(&b"png"[..]));
        assert_eq!((report.attempts[1].picture.as_ref(), report.attempts[1].thumbnail.as_ref()), (None, None));
        assert_eq!((report.attempts[2].reason.as_deref(), report.attempts[2].score), (Some("none left"), Some(0.5)));
        assert_eq!(report.per_scene().len(), 2);
        std::fs::write(dir.path().join(ATTEMPTS_FILE), "{\"index\": 0}\n").unwrap();
        let err = CampaignReport::read(dir.path(), &results).unwrap_err().to_string();
        assert!(err.contains("attempts.jsonl:1"), "{err}");
    }

    #[test]
    fn rates_average_per_run_and_pool_over_counts() {
        let results = [run(0, "a", 4, 4, 4, 4), run(1, "a", 5, 7, 3, 3)];
        let t = Totals::of(&results);
        assert!((t.mean_sr - (1.0 + 3.0 / 7.0) / 2.0).abs() < 1e-12);
        assert!((t.mean_cr - (1.0 + 0.6) / 2.0).abs() < 1e-12);
        let (sr, cr) = t.pooled_rates();
        assert!((sr - 7.0 / 11.0).abs() < 1e-12 && (cr - 7.0 / 9.0).abs() < 1e-12);
        let md = markdown(&results);
        assert!(md.contains("| a | a-1 | 0 | 5 | 7 | 3 | 42.9 % | 3 | 60.0 % |"), "{md}");
        assert!(md.contains("| all | 2 | 9 | 11 |"), "{md}");
        assert_eq!(csv(&results).lines().count(), 3);
    }
}
