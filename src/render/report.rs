//! The campaign report: `report.html` beside `summary.md`, one self-contained file (inline
//! SVG charts and CSS, thumbnails embedded, no scripts) with SR and CR per scene, how the
//! attempts ended per predictor, the stage times, the scene runs and every attempt's
//! thumbnail linking to its picture; and the same charts as PNGs under `charts/`.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use crate::cell::trial_report::{AttemptSummary, CampaignReport, EndKind, REPORT_FILE, Totals};
use crate::cell::trials::TrialEnd;
use crate::plot::charts::{Chart, RateBars, Spreads, StackedCounts};
use crate::plot::palette;
use crate::plot::surface::escape_xml as escape;

/// Why the campaign report could not be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// A chart could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A file of the report could not be written.
    #[error(transparent)]
    Write(#[from] crate::atomic_file::WriteError),
    /// The report's chart folder could not be created.
    #[error("{path}: {error}")]
    Create {
        /// The folder.
        path: PathBuf,
        /// The operating system's error.
        error: std::io::Error,
    },
}

/// The folder of the chart PNGs in a run directory.
pub const CHARTS_DIR: &str = "charts";

/// The colour of each way an attempt ends, in [`EndKind::ALL`]'s order.
fn end_colour(kind: EndKind) -> [u8; 3] {
    match kind {
        EndKind::Carried => [44, 160, 44],
        EndKind::Dropped => [255, 127, 14],
        EndKind::Empty => [188, 189, 34],
        EndKind::NoGrasp => [148, 103, 189],
        EndKind::NoPlan => [140, 86, 75],
        EndKind::Fault => [214, 39, 40],
    }
}

const STAGES: [&str; 5] = ["scan", "predict", "filter", "plan", "execute"];

/// The report's charts with their file names: rates per scene, ends per predictor, stage times.
pub fn charts(report: &CampaignReport) -> Vec<(&'static str, Chart)> {
    let scenes = report.per_scene();
    let rates = RateBars {
        title: "Mean SR and CR per scene".into(),
        groups: scenes.iter().map(|(name, _)| name.clone()).collect(),
        series: vec![("SR: successful attempts".into(), palette(0)), ("CR: objects removed".into(), palette(1))],
        values: scenes.iter().map(|(_, t)| vec![t.mean_sr, t.mean_cr]).collect(),
    };
    let ends = report.end_counts();
    let outcomes = StackedCounts {
        title: "How the attempts ended, per predictor (share of attempts)".into(),
        rows: ends.iter().map(|(p, _)| p.clone()).collect(),
        categories: EndKind::ALL.iter().map(|k| (k.name().to_string(), end_colour(*k))).collect(),
        counts: ends.iter().map(|(_, c)| c.to_vec()).collect(),
    };
    let predictors = report.predictors();
    let mut rows = Vec::new();
    let mut values = Vec::new();
    for (s, stage) in STAGES.iter().enumerate() {
        for p in &predictors {
            let of = |a: &AttemptSummary| {
                let t = a.times;
                [t.scan, t.predict, t.filter, t.plan, t.execute][s]
            };
            rows.push(if predictors.len() > 1 { format!("{stage} ({p})") } else { stage.to_string() });
            values.push(report.attempts.iter().filter(|a| &a.predictor == p).map(of).collect());
        }
    }
    let times =
        Spreads { title: "Wall time per stage and attempt (log scale)".into(), rows, values, colour: palette(0) };
    vec![("sr-cr", Chart::Rates(rates)), ("outcomes", Chart::Stacked(outcomes)), ("stage-times", Chart::Spreads(times))]
}

/// Standard base64 (RFC 4648, padded), for embedding the thumbnails.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], chunk.get(1).copied().unwrap_or(0), chunk.get(2).copied().unwrap_or(0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn percent(rate: f64) -> String {
    format!("{:.1} %", rate * 100.0)
}

fn hex([r, g, b]: [u8; 3]) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;color:#1e1e1e;max-width:1240px;margin:24px auto;padding:0 16px;line-height:1.4}\
h1{margin:0 0 4px}h2{margin:28px 0 8px;border-bottom:1px solid #ddd;padding-bottom:4px}h3{font-size:1rem;margin:18px 0 6px}\
.lead{color:#444;margin:4px 0}.chart{overflow-x:auto;margin:8px 0}.note{color:#666;font-size:.9rem}\
table{border-collapse:collapse;font-size:.9rem}th,td{padding:3px 10px;border-bottom:1px solid #e4e4e4;text-align:right}\
th:nth-child(-n+3),td:nth-child(-n+3),td:last-child,th:last-child{text-align:left}.key{display:inline-block;width:12px;height:12px;margin:0 4px 0 10px;vertical-align:-1px}\
.gallery{display:flex;flex-wrap:wrap;gap:10px}figure{margin:0;width:260px;background:#f6f6f4;border-top:6px solid #888}\
figure img{width:260px;display:block}figcaption{font-size:12px;padding:4px 6px}.none{height:110px;display:flex;align-items:center;justify-content:center;color:#888;font-size:13px}";

/// The report as HTML, with `charts` inline.
pub fn html(report: &CampaignReport, charts: &[(&str, Chart)]) -> String {
    let all = Totals::of(&report.results);
    let (pooled_sr, pooled_cr) = all.pooled_rates();
    let predictors = report.predictors().join(", ");
    let scenes = report.per_scene().len();
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
         <title>Pick trials: {p}</title><style>{STYLE}</style></head><body>\n\
         <h1>Pick trials</h1>\n<p class=\"lead\">Predictor: {p} · {runs} scene runs of {scenes} scenes · {objects} objects · {attempts} attempts</p>\n\
         <p class=\"lead\"><b>Mean SR {sr}, mean CR {cr}</b> (pooled over all attempts and objects: {psr} / {pcr}). \
         SR: successful attempts / attempts; CR: objects removed to the drop zone / objects at the start.</p>\n",
        p = escape(&predictors),
        runs = all.runs,
        objects = all.objects,
        attempts = all.attempts,
        sr = percent(all.mean_sr),
        cr = percent(all.mean_cr),
        psr = percent(pooled_sr),
        pcr = percent(pooled_cr),
    );
    let headings = ["Success and completion per scene", "How the attempts ended", "Stage times"];
    for ((_, chart), heading) in charts.iter().zip(headings) {
        let _ = write!(out, "<h2>{heading}</h2>\n<div class=\"chart\">{}</div>\n", chart.to_svg());
        if heading == "How the attempts ended" {
            out += "<p class=\"note\">carried: an object reached the drop zone; dropped: the gripper closed on \
                    something and nothing reached the drop zone; empty: it closed on nothing; no grasp: no \
                    collision-free grasp; no plan: no executable motion; fault: the scanner, predictor, arm or \
                    gripper failed.</p>\n";
        }
    }
    out += "<h2>Scene runs</h2>\n<table><tr><th>set</th><th>scene</th><th>predictor</th><th>round</th><th>objects</th>\
            <th>attempts</th><th>successes</th><th>SR</th><th>removed</th><th>CR</th><th>knocked out</th><th>ended by</th></tr>\n";
    for r in &report.results {
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&r.run.set),
            escape(&r.run.scene),
            escape(&r.predictor),
            r.run.round,
            r.objects,
            r.attempts,
            r.successes,
            percent(r.success_rate()),
            r.removed,
            percent(r.completion_rate()),
            r.knocked_out,
            words(r.ended_by)
        );
    }
    out += "</table>\n<h2>Attempts</h2>\n<p class=\"note\">Every attempt, its top edge coloured by how it ended:";
    for kind in EndKind::ALL {
        let _ =
            write!(out, "<span class=\"key\" style=\"background:{}\"></span>{}", hex(end_colour(kind)), kind.name());
    }
    out += ". A thumbnail opens the attempt's picture.</p>\n";
    if report.attempts.iter().all(|a| a.thumbnail.is_none()) {
        out += "<p class=\"note\">No attempt pictures in this run directory: run with <code>--pictures</code> to draw them.</p>\n";
    }
    for r in &report.results {
        let _ = writeln!(
            out,
            "<h3>{} · round {} · {} — {} attempts, SR {}, CR {}; ended: {}</h3><div class=\"gallery\">",
            escape(&r.run.scene),
            r.run.round,
            escape(&r.predictor),
            r.attempts,
            percent(r.success_rate()),
            percent(r.completion_rate()),
            words(r.ended_by)
        );
        for a in report.attempts.iter().filter(|a| a.run == r.run) {
            out += &figure(a);
        }
        out += "</div>\n";
    }
    out += "</body></html>\n";
    out
}

/// Why a scene run ended, in words: `AttemptBudget` as "attempt budget".
fn words(end: TrialEnd) -> String {
    let mut text = String::new();
    for c in format!("{end:?}").chars() {
        if c.is_uppercase() && !text.is_empty() {
            text.push(' ');
        }
        text.push(c.to_ascii_lowercase());
    }
    text
}

/// One attempt's thumbnail (or a placeholder) with what happened.
fn figure(a: &AttemptSummary) -> String {
    let what = format!("attempt {} · {}", a.attempt, a.kind.name());
    let score = a.score.map_or_else(String::new, |s| format!(" · score {s:.3}"));
    let image = match (&a.thumbnail, &a.picture) {
        (Some(png), Some(picture)) => format!(
            "<a href=\"{}\"><img src=\"data:image/png;base64,{}\" alt=\"{}\"></a>",
            escape(&picture.to_string_lossy()),
            base64(png),
            escape(&what)
        ),
        _ => "<div class=\"none\">no picture</div>".into(),
    };
    let reason = a.reason.as_deref().map_or_else(String::new, |r| {
        let short: String = r.chars().take(90).collect();
        let more = if r.chars().count() > 90 { "…" } else { "" };
        format!("<br><span title=\"{}\">{}{more}</span>", escape(r), escape(&short))
    });
    format!(
        "<figure style=\"border-top-color:{}\">{image}<figcaption><b>{}</b>{}{reason}</figcaption></figure>\n",
        hex(end_colour(a.kind)),
        escape(&what),
        score
    )
}

/// Writes `report.html` and `charts/*.png` into `dir`; returns the charts (title, relative path).
pub fn write_report(dir: &Path, report: &CampaignReport) -> Result<Vec<(String, PathBuf)>, ReportError> {
    let charts = charts(report);
    let folder = dir.join(CHARTS_DIR);
    std::fs::create_dir_all(&folder).map_err(|error| ReportError::Create { path: folder.clone(), error })?;
    let mut written = Vec::new();
    for (name, chart) in &charts {
        let relative = Path::new(CHARTS_DIR).join(format!("{name}.png"));
        chart.write_png(&dir.join(&relative))?;
        let title = match chart {
            Chart::Rates(c) => &c.title,
            Chart::Stacked(c) => &c.title,
            Chart::Spreads(c) => &c.title,
        };
        written.push((title.clone(), relative));
    }
    crate::atomic_file::write_bytes(&dir.join(REPORT_FILE), html(report, &charts).as_bytes())?;
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::attempt::StageTimes;
    use crate::cell::trials::{Outcome, RunKey, SceneResult};

    fn report() -> CampaignReport {
        let run = RunKey { index: 0, set: "s".into(), scene: "bin <a>".into(), round: 0, seed: 1 };
        let result = SceneResult {
            run: run.clone(),
            predictor: "baseline".into(),
            objects: 2,
            attempts: 2,
            successes: 1,
            removed: 1,
            knocked_out: 0,
            ended_by: TrialEnd::AttemptBudget,
        };
        let attempt = |attempt: u32, kind: EndKind, picture: bool| AttemptSummary {
            run: run.clone(),
            attempt,
            predictor: "baseline".into(),
            outcome: if kind == EndKind::Carried { Outcome::Delivered } else { Outcome::NothingRemoved },
            kind,
            reason: (kind == EndKind::NoGrasp).then(|| "all 3 grasps collide".into()),
            score: Some(0.5),
            times: StageTimes { scan: 0.1, predict: 0.3, filter: 0.002, plan: 0.01, execute: 2.0 },
            picture: picture.then(|| PathBuf::from("pictures/p.png")),
            thumbnail: picture.then(|| b"png".to_vec()),
        };
        CampaignReport {
            results: vec![result],
            attempts: vec![attempt(0, EndKind::Carried, true), attempt(1, EndKind::NoGrasp, false)],
        }
    }

    #[test]
    fn the_report_is_one_file_with_its_charts_tables_and_every_attempt() {
        let report = report();
        let page = html(&report, &charts(&report));
        assert_eq!(page.matches("<svg").count(), 3, "three charts inline");
        assert!(
            !page.contains("<script") && !page.contains("src=\"http") && !page.contains("href=\"http"),
            "nothing fetched"
        );
        assert!(
            page.contains("<a href=\"pictures/p.png\"><img src=\"data:image/png;base64,cG5n\""),
            "thumbnail and link"
        );
        assert_eq!(page.matches("no picture").count(), 1);
        assert!(page.contains("bin &lt;a&gt;") && !page.contains("bin <a>"), "names are escaped");
        assert!(page.contains("all 3 grasps collide") && page.contains("ended: attempt budget"));
        let dir = tempfile::tempdir().unwrap();
        let written = write_report(dir.path(), &report).unwrap();
        assert_eq!(written.len(), 3);
        for (_, path) in &written {
            assert!(std::fs::read(dir.path().join(path)).unwrap().starts_with(b"\x89PNG"), "{path:?}");
        }
        assert!(dir.path().join(REPORT_FILE).is_file());
    }

    #[test]
    fn scene_ends_read_as_words() {
        assert_eq!(words(TrialEnd::AttemptBudget), "attempt budget");
        assert_eq!(words(TrialEnd::BinEmpty), "bin empty");
    }

    #[test]
    fn base64_matches_the_rfc_examples() {
        for (plain, coded) in [("", ""), ("f", "Zg=="), ("fo", "Zm8="), ("foo", "Zm9v"), ("foobar", "Zm9vYmFy")] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }
}
