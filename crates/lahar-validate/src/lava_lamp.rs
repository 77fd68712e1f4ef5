//! The paper's lava lamp (`lava_lamp_2d`, `lava_lamp` in 3-D): the dense fluid ("lava", the
//! case's densest) heated from below must rise in blobs, cool under the lid and sink,
//! repeatedly. Every `SAMPLE_INTERVAL` the share of the top third's fluid particles that are
//! lava and the lava's centroid height are sampled (kept beside the run's checkpoints by
//! [`run_measuring`], so that a resumed run goes on with them, and written to `lamp.csv`),
//! and every `SNAPSHOT_INTERVAL` the fluid particles go to `snapshot_<t>.csv` in the run's
//! folder (a resumed run writes again those after its checkpoint). The bar: at least
//! `MAXIMA` maxima of that share, each a rise and a fall of at least `PROMINENCE`.

use super::{Control, Report, ValidationResult, ValidationRun, box_span, run_measuring};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::output::atomic;
use lahar_sim::particles::Kind;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// Simulated time between samples of the share and the centroid (s).
pub const SAMPLE_INTERVAL: f64 = 1.0;
/// Simulated time between snapshots of the particles (s).
pub const SNAPSHOT_INTERVAL: f64 = 50.0;
/// The least rise and fall of the share around a maximum that counts it.
pub const PROMINENCE: f64 = 0.05;
/// The maxima the bar asks for.
pub const MAXIMA: usize = 2;
/// Simulated time between checkpoints (s).
const CHECKPOINT_EVERY: f64 = 10.0;

const SERIES_FILE: &str = "lamp.csv";

/// One sample: `(t, share of the top third that is lava, lava centroid height)`.
type Sample = (f64, f64, f64);

/// What the run has measured, and when it samples and snapshots next.
#[derive(Default, Serialize, Deserialize)]
struct Measured {
    samples: Vec<Sample>,
    next_sample: f64,
    next_snapshot: f64,
}

/// The share of the fluid particles above `top` that are of fluid `lava`, and the mean
/// height of `lava`'s particles (the vertical axis is the last).
fn measure<const D: usize>(run: &ValidationRun<D>, lava: u32, top: f64) -> (f64, f64) {
    let m = &run.sim.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, kind, fluid) = (f.vector::<D>(c.x), f.ints(c.kind), f.ints(c.fluid));
    let (mut above, mut lava_above, mut lava_n, mut height) = (0usize, 0usize, 0usize, 0.0);
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let z = x[i][D - 1];
        let is_lava = fluid[i] == lava;
        if z > top {
            above += 1;
            lava_above += usize::from(is_lava);
        }
        if is_lava {
            lava_n += 1;
            height += z;
        }
    }
    (
        lava_above as f64 / above.max(1) as f64,
        height / lava_n.max(1) as f64,
    )
}

/// The maxima of a series with a rise before and a fall after of at least `prominence`.
fn maxima(samples: &[Sample], prominence: f64) -> Vec<(f64, f64)> {
    let mut found = Vec::new();
    let mut low = f64::INFINITY;
    let mut peak: Option<(f64, f64)> = None;
    for &(t, share, _) in samples {
        match peak {
            None => {
                low = low.min(share);
                if share - low >= prominence {
                    peak = Some((t, share));
                }
            }
            Some((_, top)) if share > top => peak = Some((t, share)),
            Some(p) if p.1 - share >= prominence => {
                found.push(p);
                peak = None;
                low = share;
            }
            Some(_) => {}
        }
    }
    found
}

fn write_series(path: &Path, samples: &[Sample]) -> std::io::Result<()> {
    let mut text = String::from("t,top_share,lava_centroid_height\n");
    for (t, s, z) in samples {
        text.push_str(&format!("{t:.4},{s:.6},{z:.6}\n"));
    }
    atomic::write(path, text.as_bytes())
}

/// The snapshots written so far, by time: `(t, lava points, other points)` in the plane of
/// the first and the vertical axis.
type Snapshot = (f64, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn write_snapshot<const D: usize>(
    run: &ValidationRun<D>,
    lava: u32,
    dir: &Path,
) -> std::io::Result<()> {
    let m = &run.sim.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, kind, fluid) = (f.vector::<D>(c.x), f.ints(c.kind), f.ints(c.fluid));
    let mut text = String::from("x,z,lava\n");
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        text.push_str(&format!(
            "{:.5},{:.5},{}\n",
            x[i][0],
            x[i][D - 1],
            u8::from(fluid[i] == lava)
        ));
    }
    let name = format!("snapshot_{:06.1}.csv", run.sim.time);
    atomic::write(&dir.join(name), text.as_bytes())
}

fn read_snapshots(dir: &Path) -> std::io::Result<Vec<Snapshot>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        let Some(t) = path
            .file_name()
            .and_then(|n| n.to_str())
            .and_then(|n| n.strip_prefix("snapshot_")?.strip_suffix(".csv"))
            .and_then(|t| t.parse::<f64>().ok())
        else {
            continue;
        };
        let (mut lava, mut other) = (Vec::new(), Vec::new());
        for line in std::fs::read_to_string(&path)?.lines().skip(1) {
            let v: Vec<f64> = line.split(',').filter_map(|c| c.parse().ok()).collect();
            if v.len() == 3 {
                if v[2] > 0.5 {
                    lava.push((v[0], v[1]));
                } else {
                    other.push((v[0], v[1]));
                }
            }
        }
        out.push((t, lava, other));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out)
}

pub fn validate<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let setup = lahar_sim::case::build::<D>(case)?;
    let fluids = &setup.model.fluids;
    if fluids.len() != 2 {
        return Err(format!("{}: two fluids expected", case.path.display()).into());
    }
    let lava = u32::from(fluids[1].rho0 > fluids[0].rho0);
    let (bottom, lid) = box_span(case, D - 1)
        .ok_or_else(|| format!("{}: no box gives the lamp's height", case.path.display()))?;
    let top = lid - (lid - bottom) / 3.0;
    std::fs::create_dir_all(dir)?;
    let series_path = dir.join(SERIES_FILE);
    let mut failure: Option<std::io::Error> = None;
    let clock = Instant::now();
    let mut simulated = (f64::NAN, 0.0);
    let every = Some(CHECKPOINT_EVERY);
    let (run, measured) =
        run_measuring::<D, Measured>(case, dir, every, ctl, Measured::default(), |r, m| {
            let t = r.sim.time;
            on_step(t, r.settings.end_time);
            if simulated.0.is_nan() {
                simulated.0 = t - r.sim.last.as_ref().map_or(0.0, |i| i.dt);
            }
            simulated.1 = t;
            if t + 1e-9 < m.next_sample || failure.is_some() {
                return;
            }
            r.sim.backend.sync_host(&mut r.sim.model);
            let (share, height) = measure(r, lava, top);
            m.samples.push((t, share, height));
            m.next_sample += SAMPLE_INTERVAL;
            let mut written = write_series(&series_path, &m.samples);
            if t + 1e-9 >= m.next_snapshot {
                written = written.and_then(|_| write_snapshot(r, lava, dir));
                m.next_snapshot += SNAPSHOT_INTERVAL;
            }
            failure = written.err();
        })?;
    if let Some(e) = failure {
        return Err(format!("{}: {e}", dir.display()).into());
    }
    let samples = measured.samples;
    let wall = clock.elapsed().as_secs_f64();
    let peaks = maxima(&samples, PROMINENCE);
    let mut r = Report::new(&case.name());
    r.value("maxima", peaks.len());
    r.value(
        "maxima_at",
        peaks
            .iter()
            .map(|p| format!("{:.0}", p.0))
            .collect::<Vec<_>>()
            .join("/"),
    );
    r.value(
        "top_share_max",
        format!("{:.3}", samples.iter().map(|s| s.1).fold(0.0, f64::max)),
    );
    r.value(
        "mean_dt",
        format!("{:.3e}", run.sim.time / run.sim.step.max(1) as f64),
    );
    if simulated.1 > simulated.0 {
        r.value(
            "time_ratio",
            format!("1:{:.1}", wall / (simulated.1 - simulated.0)),
        );
    }
    r.value("particles", run.sim.model.particles.fields.len());
    r.passed = peaks.len() >= MAXIMA;
    r.notes.push(format!(
        "maxima: of the share of the top third's fluid particles that are lava (sampled every {SAMPLE_INTERVAL} s, {SERIES_FILE}), each with a rise before and a fall after of at least {PROMINENCE}; bar {MAXIMA}; time_ratio: wall over simulated time of this invocation (a resumed run counts only what it ran)"
    ));
    let mut panels = vec![
        Panel {
            title: "lava's share of the top third".into(),
            x_label: "t (s)".into(),
            y_label: "share".into(),
            series: vec![
                Series {
                    name: "SPH".into(),
                    points: samples.iter().map(|s| (s.0, s.1)).collect(),
                    style: Style::Line,
                },
                Series {
                    name: "maxima".into(),
                    points: peaks.clone(),
                    style: Style::Points,
                },
            ],
            log_log: false,
        },
        Panel {
            title: "lava's centroid height".into(),
            x_label: "t (s)".into(),
            y_label: "height (m)".into(),
            series: vec![Series {
                name: "SPH".into(),
                points: samples.iter().map(|s| (s.0, s.2)).collect(),
                style: Style::Line,
            }],
            log_log: false,
        },
    ];
    for (t, lava_points, other) in read_snapshots(dir)? {
        panels.push(Panel {
            title: format!("t = {t:.0} s"),
            x_label: "x (m)".into(),
            y_label: "height (m)".into(),
            series: vec![
                Series {
                    name: "lava".into(),
                    points: lava_points,
                    style: Style::Points,
                },
                Series {
                    name: "other".into(),
                    points: other,
                    style: Style::Points,
                },
            ],
            log_log: false,
        });
    }
    let figure = dir.join(format!("{}.png", case.name()));
    plot::panels(&figure, &panels, 4)?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maxima_need_a_rise_and_a_fall() {
        let series: Vec<Sample> = [0.0, 0.1, 0.3, 0.2, 0.28, 0.1, 0.05, 0.4, 0.38, 0.2, 0.3]
            .iter()
            .enumerate()
            .map(|(i, &s)| (i as f64, s, 0.0))
            .collect();
        assert_eq!(
            maxima(&series, 0.05),
            vec![(2.0, 0.3), (4.0, 0.28), (7.0, 0.4)]
        );
        assert_eq!(maxima(&series, 0.15), vec![(2.0, 0.3), (7.0, 0.4)]);
        assert_eq!(maxima(&series, 0.5), vec![]);
    }
}
