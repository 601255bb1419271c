//! The campaign's tables: per scene run (the paper's Table II: scene, objects, attempts, SR,
//! CR, with the counts behind the rates), per scene set, and overall; as Markdown and CSV,
//! written into a run directory; and the picture of one attempt.

use std::fmt::Write;
use std::path::Path;

use super::pictures::Pictures;
use super::trial_log::TrialLogError;
use super::trials::{AttemptRecord, SceneResult};

/// Counts summed over scene runs, and their rates.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Totals {
    pub runs: usize,
    pub objects: usize,
    pub attempts: u32,
    pub successes: u32,
    pub removed: usize,
    /// Mean over runs of each run's SR and CR (the paper's averages).
    pub mean_sr: f64,
    pub mean_cr: f64,
}

impl Totals {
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

/// Writes `scenes.csv` and `summary.md` into `dir`; returns the summary with the mean rates.
pub fn write_tables(dir: &Path, results: &[SceneResult]) -> Result<String, TrialLogError> {
    let summary = markdown(results);
    for (name, text) in [("scenes.csv", csv(results)), ("summary.md", summary.clone())] {
        let path = dir.join(name);
        crate::atomic_file::write_bytes(&path, text.as_bytes())
            .map_err(|e| TrialLogError::Io { path, error: e.error })?;
    }
    let t = Totals::of(results);
    Ok(format!("{summary}\nmean SR {:.1} %, mean CR {:.1} %", t.mean_sr * 100.0, t.mean_cr * 100.0))
}

/// `dir/<scene>-r<round>-a<attempt>-<outcome>.png`: the cloud the predictor saw with the chosen
/// grasp (or the best one the planner rejected). A failure to draw is logged, not fatal: the
/// run goes on.
pub fn draw_attempt(dir: &Path, record: &AttemptRecord, pictures: &dyn Pictures) {
    let report = record.report;
    let Some(cloud) = &report.cloud else { return };
    let name = format!("{}-r{}-a{}-{}.png", record.run.scene, record.run.round, record.attempt, record.outcome.name());
    let grasps: Vec<_> = report.chosen.or(report.best_candidate).into_iter().collect();
    let drawn = std::fs::create_dir_all(dir)
        .map_err(|e| e.to_string())
        .and_then(|()| pictures.grasps(&dir.join(&name), cloud, &grasps, [1200, 600]).map_err(|e| e.to_string()));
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
