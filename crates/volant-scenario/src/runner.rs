//! Running a scenario and writing its results: the time series (CSV or Parquet), a JSON
//! summary and, on request, SVG plots. The summary is written last, so a directory with a
//! `summary.json` holds a complete run.

use crate::scenario::{Scenario, ScenarioError};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use volant_sim::recorder::{ChannelStats, write_json};
use volant_sim::{Recorder, RunConfig, StopReason};

/// Time-series file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// Comma-separated values.
    #[default]
    Csv,
    /// Apache Parquet with Snappy compression (cargo feature `parquet`).
    Parquet,
}

/// Where and what to write.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Time-series format.
    pub format: Format,
    /// Whether to write SVG plots.
    pub plots: bool,
}

/// The JSON summary of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Where the scenario came from.
    pub source: String,
    /// Model type.
    pub model: String,
    /// Integration method.
    pub integrator: String,
    /// Base step, s.
    pub dt_s: f64,
    /// Requested duration, s.
    pub duration_s: f64,
    /// Final simulated time, s.
    pub final_time_s: f64,
    /// Why the run stopped (`end-time` or `event:<name>`).
    pub stop: String,
    /// Base steps taken.
    pub steps: u64,
    /// Derivative evaluations.
    pub derivative_evaluations: u64,
    /// Rows recorded.
    pub rows: usize,
    /// Statistics per output channel.
    pub channels: BTreeMap<String, ChannelStats>,
    /// Largest absolute difference from the model's analytic solution over the recorded
    /// samples, per state (empty for models without one).
    pub analytic_max_abs_error: BTreeMap<String, f64>,
    /// Files written, relative to the output directory.
    pub files: Vec<String>,
    /// Wall-clock time of the simulation (not the writing), s.
    pub wall_time_s: f64,
    /// The path-following results of a closed-loop scenario (issue 5's keys, at the top
    /// level of `summary.json`).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub closed_loop: Option<ClosedLoopSummary>,
    /// The results of a traffic scenario (aircraft count, aircraft-steps per second,
    /// refusals, final states; at the top level of `summary.json`).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub traffic: Option<crate::models::traffic::TrafficSummary>,
}

/// What a closed-loop run adds to the summary.
#[derive(Debug, Clone, Serialize)]
pub struct ClosedLoopSummary {
    /// The metrics of the run (`max_abs_cross_track_m`, `settle_time_1m_s`, `passed`, ...).
    #[serde(flatten)]
    pub path: volant_sixdof::path_control::closed_loop::Summary,
    /// Design points of the controller (airspeeds x altitudes).
    pub design_points: usize,
    /// Wall-clock time of the controller design, s.
    pub design_wall_time_s: f64,
}

/// Runs `scenario` and writes its results under `opts.out_dir`. `progress` receives the
/// completed fraction.
pub fn run_scenario(
    scenario: &Scenario,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Summary, ScenarioError> {
    if opts.format == Format::Parquet && !cfg!(feature = "parquet") {
        return Err(ScenarioError::NoParquet);
    }
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| ScenarioError::OutputDir {
        dir: opts.out_dir.display().to_string(),
        source,
    })?;
    if let crate::scenario::Model::ClosedLoop(cl) = &scenario.model {
        return run_closed_loop(scenario, cl, opts, progress);
    }
    let sys = match (&scenario.model, scenario.model.system()) {
        (crate::scenario::Model::Traffic(t), _) => {
            return run_traffic(scenario, t, opts, progress);
        }
        (_, Some(sys)) => sys,
        (m, None) => {
            return Err(ScenarioError::Invalid {
                file: scenario.source.clone(),
                field: "model.type".into(),
                value: m.type_name().into(),
                expected: "a model the simulation loop can step".into(),
            });
        }
    };
    let cfg = RunConfig {
        t0_s: 0.0,
        duration_s: scenario.duration_s,
        dt_s: scenario.dt_s,
        record_every: scenario.record_every,
        method: scenario.method,
    };
    let outputs = sys.outputs();
    let mut rec = Recorder::new(&outputs);
    rec.reserve(
        (scenario.duration_s / scenario.dt_s / scenario.record_every as f64).ceil() as usize + 2,
    );
    let start = std::time::Instant::now();
    let outcome = volant_sim::run(
        sys,
        &scenario.model.initial_state(),
        &scenario.model.inputs(),
        &mut [],
        &[],
        &cfg,
        &mut rec,
        progress,
    )
    .map_err(|source| ScenarioError::Run {
        file: scenario.source.clone(),
        source,
    })?;
    let wall_time_s = start.elapsed().as_secs_f64();

    let mut files = Vec::new();
    let series = match opts.format {
        Format::Csv => "timeseries.csv",
        Format::Parquet => "timeseries.parquet",
    };
    write_series(&rec, &opts.out_dir.join(series), opts.format)?;
    files.push(series.to_string());
    if opts.plots {
        let keys: Vec<String> = if scenario.plots.is_empty() {
            outputs.iter().map(|c| c.label()).collect()
        } else {
            scenario.plots.clone()
        };
        let dir = opts.out_dir.join("plots");
        std::fs::create_dir_all(&dir).map_err(|source| ScenarioError::OutputDir {
            dir: dir.display().to_string(),
            source,
        })?;
        for p in volant_sim::plot::plot_channels(&rec, &keys, &dir, &scenario.name)? {
            files.push(relative(&p, &opts.out_dir));
        }
    }

    let mut channels = BTreeMap::new();
    for (i, c) in outputs.iter().enumerate() {
        if let Some(s) = rec.stats(i) {
            channels.insert(c.label(), s);
        }
    }
    let mut analytic_max_abs_error = BTreeMap::new();
    if scenario.model.analytic(0.0).is_some() {
        for (i, c) in sys.states().iter().enumerate() {
            let err = rec
                .times()
                .iter()
                .enumerate()
                .map(|(r, &t)| {
                    let exact = scenario.model.analytic(t).map_or(f64::NAN, |a| a[i]);
                    (rec.row(r)[i] - exact).abs()
                })
                .fold(0.0, f64::max);
            analytic_max_abs_error.insert(c.label(), err);
        }
    }
    files.push("summary.json".into());
    let summary = Summary {
        scenario: scenario.name.clone(),
        source: scenario.source.clone(),
        model: scenario.model.type_name().into(),
        integrator: scenario.method.name().into(),
        dt_s: scenario.dt_s,
        duration_s: scenario.duration_s,
        final_time_s: outcome.t_final_s,
        stop: match &outcome.stop {
            StopReason::EndTime => "end-time".into(),
            StopReason::Event(name) => format!("event:{name}"),
        },
        steps: outcome.steps,
        derivative_evaluations: outcome.stats.evaluations,
        rows: rec.len(),
        channels,
        analytic_max_abs_error,
        files,
        wall_time_s,
        closed_loop: None,
        traffic: None,
    };
    write_json(&opts.out_dir.join("summary.json"), &summary)?;
    Ok(summary)
}

/// Designs the controller, flies the mission and writes the 50 Hz series, the plots
/// (cross-track, altitude error, roll, airspeed, throttle, and the three surface commands
/// together) and the summary.
fn run_closed_loop(
    scenario: &Scenario,
    cl: &crate::models::closed_loop::ClosedLoop,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Summary, ScenarioError> {
    use crate::models::closed_loop::COMMANDS;
    let start = std::time::Instant::now();
    let (ctrl, designs) = cl.design()?;
    let design_wall_time_s = start.elapsed().as_secs_f64();
    let trim = cl.initial_trim(&designs)?;
    progress(0.05);
    let start = std::time::Instant::now();
    let result = cl.fly(&ctrl, &trim)?;
    let wall_time_s = start.elapsed().as_secs_f64();
    progress(1.0);
    let rec = &result.recorder;

    let mut files = Vec::new();
    let series = match opts.format {
        Format::Csv => "timeseries.csv",
        Format::Parquet => "timeseries.parquet",
    };
    write_series(rec, &opts.out_dir.join(series), opts.format)?;
    files.push(series.to_string());
    if opts.plots {
        let dir = opts.out_dir.join("plots");
        std::fs::create_dir_all(&dir).map_err(|source| ScenarioError::OutputDir {
            dir: dir.display().to_string(),
            source,
        })?;
        for p in volant_sim::plot::plot_channels(rec, &scenario.plots, &dir, &scenario.name)? {
            files.push(relative(&p, &opts.out_dir));
        }
        let columns: Vec<Vec<f64>> = COMMANDS
            .iter()
            .map(|c| {
                rec.index_of(c)
                    .map(|i| rec.column(i).collect())
                    .unwrap_or_default()
            })
            .collect();
        let series: Vec<volant_sim::plot::Series<'_>> = COMMANDS
            .iter()
            .zip(&columns)
            .map(|(label, y)| volant_sim::plot::Series {
                label,
                t: rec.times(),
                y,
            })
            .collect();
        let path = dir.join("commands_deg.svg");
        volant_sim::plot::plot_overlay(
            &path,
            &format!("{}: surface commands", scenario.name),
            "deg",
            &series,
        )?;
        files.push(relative(&path, &opts.out_dir));
    }
    let mut channels = BTreeMap::new();
    for (i, c) in rec.channels().iter().enumerate() {
        if let Some(s) = rec.stats(i) {
            channels.insert(c.label(), s);
        }
    }
    files.push("summary.json".into());
    let final_time_s = rec.times().last().copied().unwrap_or(0.0);
    let steps = (final_time_s / scenario.dt_s).round() as u64;
    let summary = Summary {
        scenario: scenario.name.clone(),
        source: scenario.source.clone(),
        model: scenario.model.type_name().into(),
        integrator: scenario.method.name().into(),
        dt_s: scenario.dt_s,
        duration_s: scenario.duration_s,
        final_time_s,
        stop: if result.summary.diverged {
            "diverged".into()
        } else {
            "end-time".into()
        },
        steps,
        derivative_evaluations: steps * 4,
        rows: rec.len(),
        channels,
        analytic_max_abs_error: BTreeMap::new(),
        files,
        wall_time_s,
        closed_loop: Some(ClosedLoopSummary {
            path: result.summary.clone(),
            design_points: designs.len(),
            design_wall_time_s,
        }),
        traffic: None,
    };
    write_json(&opts.out_dir.join("summary.json"), &summary)?;
    Ok(summary)
}

/// Flies a traffic scenario and writes `tracks.csv`, the per-aircraft plots and the
/// summary.
fn run_traffic(
    scenario: &Scenario,
    t: &crate::models::traffic::Traffic,
    opts: &RunOptions,
    progress: &mut dyn FnMut(f64),
) -> Result<Summary, ScenarioError> {
    use crate::models::traffic::{write_plots, write_tracks};
    let run = t.fly(progress);
    let tracks = match opts.format {
        Format::Csv => {
            write_tracks(&run, &opts.out_dir.join("tracks.csv"))?;
            "tracks.csv"
        }
        #[cfg(feature = "parquet")]
        Format::Parquet => {
            crate::models::traffic::write_tracks_parquet(
                &run,
                &opts.out_dir.join("tracks.parquet"),
            )?;
            "tracks.parquet"
        }
        #[cfg(not(feature = "parquet"))]
        Format::Parquet => return Err(ScenarioError::NoParquet),
    };
    let mut files = vec![tracks.to_string()];
    if opts.plots {
        let dir = opts.out_dir.join("plots");
        std::fs::create_dir_all(&dir).map_err(|source| ScenarioError::OutputDir {
            dir: dir.display().to_string(),
            source,
        })?;
        for p in write_plots(&run, &dir, &scenario.name)? {
            files.push(relative(&p, &opts.out_dir));
        }
    }
    files.push("summary.json".into());
    let summary = Summary {
        scenario: scenario.name.clone(),
        source: scenario.source.clone(),
        model: scenario.model.type_name().into(),
        // Seed 003 section 2.13: RK2 for V, gamma, psi; Euler for position and weight; the
        // exact zero-order-hold roll solution.
        integrator: "tgf".into(),
        dt_s: t.step_s,
        duration_s: t.duration_s,
        final_time_s: run.final_time_s,
        stop: "end-time".into(),
        steps: run.steps,
        derivative_evaluations: 2 * run.summary.aircraft_steps,
        rows: run.rows.len(),
        channels: BTreeMap::new(),
        analytic_max_abs_error: BTreeMap::new(),
        files,
        wall_time_s: run.wall_time_s,
        closed_loop: None,
        traffic: Some(run.summary),
    };
    write_json(&opts.out_dir.join("summary.json"), &summary)?;
    Ok(summary)
}

fn write_series(rec: &Recorder, path: &Path, format: Format) -> Result<(), ScenarioError> {
    match format {
        Format::Csv => rec.write_csv(path)?,
        #[cfg(feature = "parquet")]
        Format::Parquet => rec.write_parquet(path)?,
        #[cfg(not(feature = "parquet"))]
        Format::Parquet => return Err(ScenarioError::NoParquet),
    }
    Ok(())
}

fn relative(p: &Path, base: &Path) -> String {
    p.strip_prefix(base).unwrap_or(p).display().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::examples;

    fn run_example(name: &str, dir: &Path) -> Summary {
        let e = examples::find(name).unwrap();
        let s = Scenario::from_toml(e.text, e.path).unwrap();
        let opts = RunOptions {
            out_dir: dir.to_path_buf(),
            format: Format::Csv,
            plots: true,
        };
        run_scenario(&s, &opts, &mut |_| {}).unwrap()
    }

    /// Seed 001 digest section 4: the car with RK4 at 0.2 s gives x(200) = 3600.01816 m and
    /// v(200) = 19.9990920 m/s, within 1e-6 of the analytic solution.
    #[test]
    fn car_example_matches_digest() {
        let dir = tempfile::tempdir().unwrap();
        let s = run_example("textbook/car", dir.path());
        assert!((s.channels["position_m"].last - 3600.018_16).abs() < 1e-5);
        assert!((s.channels["velocity_m_s"].last - 19.999_092_0).abs() < 1e-7);
        assert!(s.analytic_max_abs_error["position_m"] < 1e-6);
        assert!(
            dir.path().join("timeseries.csv").exists()
                && dir.path().join("plots/position_m.svg").exists()
        );
    }

    /// Seed 001 digest sections 4 and 5.3.2: RK4 at 0.01 s gives x(1) = 0.6164391,
    /// x(5) = 0.6379432, x(10) = 0.4663824, x(20) = 0.4990401 m; the peak is 0.919353 m
    /// at 0.7036 s (the 0.01 s samples catch it to within 1e-4).
    #[test]
    fn mass_spring_damper_example_matches_digest() {
        let dir = tempfile::tempdir().unwrap();
        let s = run_example("textbook/mass-spring-damper", dir.path());
        assert!((s.channels["position_m"].max - 0.919_353).abs() < 1e-4);
        assert!(
            s.analytic_max_abs_error["position_m"] < 2e-7,
            "{}",
            s.analytic_max_abs_error["position_m"]
        );
        let csv = std::fs::read_to_string(dir.path().join("timeseries.csv")).unwrap();
        let at = |t: &str| -> f64 {
            let row = csv
                .lines()
                .find(|l| l.split(',').next() == Some(t))
                .unwrap();
            row.split(',').nth(1).unwrap().parse().unwrap()
        };
        for (t, x) in [
            ("1", 0.616_439_1),
            ("5", 0.637_943_2),
            ("10", 0.466_382_4),
            ("20", 0.499_040_1),
        ] {
            assert!((at(t) - x).abs() < 1.5e-7, "x({t}) = {}", at(t));
        }
    }

    /// Seed 001 digest section 5.3.3: theta = 0.005 t^2, so 18 rad at 60 s; RK4 is exact
    /// for a quadratic.
    #[test]
    fn satellite_example_matches_digest() {
        let dir = tempfile::tempdir().unwrap();
        let s = run_example("textbook/satellite-axis", dir.path());
        assert!((s.channels["angle_rad"].last - 18.0).abs() < 1e-10);
        assert!(s.analytic_max_abs_error["angle_rad"] < 1e-10);
        let json: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(dir.path().join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(json["model"], "satellite-axis");
        assert_eq!(json["rows"], 601);
    }

    #[test]
    fn unwritable_output_directory_is_reported() {
        let e = examples::find("textbook/car").unwrap();
        let s = Scenario::from_toml(e.text, e.path).unwrap();
        let opts = RunOptions {
            out_dir: "/proc/volant-cannot-write".into(),
            format: Format::Csv,
            plots: false,
        };
        let err = run_scenario(&s, &opts, &mut |_| {})
            .unwrap_err()
            .to_string();
        assert!(
            err.starts_with("cannot create output directory /proc/volant-cannot-write"),
            "{err}"
        );
    }
}
