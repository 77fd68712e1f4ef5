//! SPHERIC Test 2 (`spheric_test2`): water heights H1–H4 and pressures P1–P8 against the
//! MARIN experiment over 0–6 s. The simulation is resampled on the experiment's times, the
//! experiment's pressure offsets (mean over t < 0.05 s) are removed, and each gauge's RMS
//! difference is normalised by the experiment's range; the first impact on P1 is compared
//! in time and value.

use super::{Control, Report, Table, ValidationResult, run_to_end};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use std::path::Path;

pub const REFERENCE_FILE: &str = "spheric_test2_marin_exp.csv";

/// Linear interpolation of `(t, y)` samples at time `at`.
pub fn interpolate(t: &[f64], y: &[f64], at: f64) -> f64 {
    match t.partition_point(|&v| v < at) {
        0 => y[0],
        i if i >= t.len() => y[t.len() - 1],
        i => {
            let w = (at - t[i - 1]) / (t[i] - t[i - 1]);
            y[i - 1] + w * (y[i] - y[i - 1])
        }
    }
}

/// RMS difference over the experiment's times in `[0, end]`, normalised by the
/// experiment's range there.
pub fn normalised_rms(t_exp: &[f64], exp: &[f64], t_sim: &[f64], sim: &[f64], end: f64) -> f64 {
    let (mut sum, mut n, mut lo, mut hi) = (0.0, 0.0, f64::INFINITY, f64::NEG_INFINITY);
    for (&t, &e) in t_exp.iter().zip(exp) {
        if t > end {
            break;
        }
        let d = interpolate(t_sim, sim, t) - e;
        sum += d * d;
        n += 1.0;
        lo = lo.min(e);
        hi = hi.max(e);
    }
    (sum / n).sqrt() / (hi - lo)
}

/// Time and value of the largest sample in `[t0, t1]`.
pub fn peak(t: &[f64], y: &[f64], t0: f64, t1: f64) -> (f64, f64) {
    t.iter()
        .zip(y)
        .filter(|(t, _)| **t >= t0 && **t <= t1)
        .fold((f64::NAN, f64::NEG_INFINITY), |best, (&t, &v)| {
            if v > best.1 { (t, v) } else { best }
        })
}

pub fn validate(
    case: &Case,
    reference: &Path,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let exp_path = reference.join(REFERENCE_FILE);
    let exp = Table::read(&exp_path)?;
    let run = run_to_end::<3>(case, dir, Some(0.1), ctl, |r| {
        on_step(r.sim.time, r.settings.end_time)
    })?;
    let end = run.settings.end_time.min(6.0);
    let probes = Table::read(&dir.join("probes.csv"))?;
    let gauges = Table::read(&dir.join("gauges.csv"))?;
    let t_exp = exp.column("t_s").ok_or("reference has no t_s column")?;
    let mut r = Report::new(&case.name());
    r.value("dp", case.file.particles.dp);
    r.value("particles", run.sim.model.particles.len());
    r.value("left_open_side", run.fluid.open_side);
    r.value("left_over_walls", run.fluid.over_wall);
    r.value("leaked_through_walls", run.fluid.through_wall);
    r.value("most_behind_walls", run.fluid.behind_walls.count);
    r.value(
        "deepest_behind_walls_dp",
        format!("{:.3}", run.fluid.behind_walls.depth / run.sim.model.dp),
    );
    let mut panels_h = Vec::new();
    let mut panels_p = Vec::new();
    for k in 1..=4 {
        let name = format!("H{k}");
        let e = exp
            .column(&format!("H{k}_m"))
            .ok_or(format!("reference has no H{k}_m"))?;
        let s = gauges
            .column(&name)
            .ok_or(format!("run has no gauge {name}"))?;
        let ts = gauges.column("t").ok_or("gauges.csv has no t")?;
        r.value(
            &format!("{name}_rms"),
            format!("{:.4}", normalised_rms(t_exp, e, ts, s, end)),
        );
        panels_h.push(panel(&name, "water height (m)", t_exp, e, ts, s, end));
    }
    for k in 1..=8 {
        let name = format!("P{k}");
        let raw = exp
            .column(&format!("P{k}_Pa"))
            .ok_or(format!("reference has no P{k}_Pa"))?;
        let offset = mean_before(t_exp, raw, 0.05);
        let e: Vec<f64> = raw.iter().map(|v| v - offset).collect();
        let read = probes
            .column(&format!("{name}_p"))
            .ok_or(format!("run has no probe {name}"))?;
        let ts = probes.column("t").ok_or("probes.csv has no t")?;
        // A dry sensor reads the air's (gauge) pressure, 0 Pa.
        let s: &[f64] = &read
            .iter()
            .map(|&v| if v.is_nan() { 0.0 } else { v })
            .collect::<Vec<f64>>();
        r.value(
            &format!("{name}_rms"),
            format!("{:.4}", normalised_rms(t_exp, &e, ts, s, end)),
        );
        r.value(
            &format!("{name}_dry"),
            format!(
                "{:.3} (experiment below 1 % of its range: {:.3})",
                fraction(ts, end, |i| read[i].is_nan()),
                fraction(t_exp, end, |i| e[i].abs() < 0.01 * range(&e)),
            ),
        );
        if k == 1 {
            let (te, pe) = peak(t_exp, &e, 0.3, 0.7);
            let (tsim, psim) = peak(ts, s, 0.3, 0.7);
            let smooth = moving_average(ts, s, 0.01);
            let (tsm, psm) = peak(ts, &smooth, 0.3, 0.7);
            r.value("P1_peak_t_exp", format!("{te:.3}"));
            r.value("P1_peak_exp", format!("{pe:.0}"));
            r.value("P1_peak_t", format!("{tsim:.3}"));
            r.value("P1_peak", format!("{psim:.0}"));
            r.value("P1_peak_10ms_t", format!("{tsm:.3}"));
            r.value("P1_peak_10ms", format!("{psm:.0}"));
            // The same window on the experiment, whose sensor has a bandwidth of its own.
            let (tem, pem) = peak(t_exp, &moving_average(t_exp, &e, 0.01), 0.3, 0.7);
            r.value("P1_peak_10ms_t_exp", format!("{tem:.3}"));
            r.value("P1_peak_10ms_exp", format!("{pem:.0}"));
            r.value("P1_peak_10ms_ratio", format!("{:.3}", psm / pem));
        }
        panels_p.push(panel(&name, "pressure (Pa)", t_exp, &e, ts, s, end));
    }
    r.notes.push(format!(
        "RMS of (simulation - experiment) on the experiment's times over 0-{end} s, divided by the experiment's range per gauge; pressure offsets of the experiment removed (mean over t < 0.05 s); P1 peak searched in 0.3-0.7 s, raw and averaged over 10 ms (centred), the experiment's averaged the same way; the bar on P1_peak_10ms_ratio is 1 +- 0.3 at dp 0.01713"
    ));
    let fh = dir.join("spheric_test2_heights.png");
    let fp = dir.join("spheric_test2_pressures.png");
    plot::panels(&fh, &panels_h, 2)?;
    plot::panels(&fp, &panels_p, 2)?;
    r.figures = vec![fh, fp];
    Ok(r)
}

/// Centred moving average over `window` seconds (the instantaneous SPH pressure carries
/// acoustic spikes that a sensor of finite size and bandwidth does not see).
pub fn moving_average(t: &[f64], y: &[f64], window: f64) -> Vec<f64> {
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    t.iter()
        .map(|&tc| {
            while hi < t.len() && t[hi] <= tc + 0.5 * window {
                sum += y[hi];
                hi += 1;
            }
            while t[lo] < tc - 0.5 * window {
                sum -= y[lo];
                lo += 1;
            }
            sum / (hi - lo) as f64
        })
        .collect()
}

/// The fraction of the samples before `end` for which `pick` holds.
fn fraction(t: &[f64], end: f64, pick: impl Fn(usize) -> bool) -> f64 {
    let within = t.iter().take_while(|&&t| t <= end).count();
    (0..within).filter(|&i| pick(i)).count() as f64 / within.max(1) as f64
}

fn range(y: &[f64]) -> f64 {
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    hi - lo
}

fn mean_before(t: &[f64], y: &[f64], until: f64) -> f64 {
    let (s, n) = t
        .iter()
        .zip(y)
        .filter(|(t, _)| **t < until)
        .fold((0.0, 0.0), |(s, n), (_, v)| (s + v, n + 1.0));
    if n > 0.0 { s / n } else { 0.0 }
}

fn panel(
    name: &str,
    unit: &str,
    t_exp: &[f64],
    exp: &[f64],
    t_sim: &[f64],
    sim: &[f64],
    end: f64,
) -> Panel {
    let pick = |t: &[f64], y: &[f64]| {
        t.iter()
            .zip(y)
            .filter(|(t, _)| **t <= end)
            .map(|(&t, &v)| (t, v))
            .collect::<Vec<_>>()
    };
    Panel {
        title: name.to_string(),
        x_label: "t (s)".into(),
        y_label: unit.into(),
        series: vec![
            Series {
                name: "MARIN experiment".into(),
                points: pick(t_exp, exp),
                style: Style::Line,
            },
            Series {
                name: "Lahar".into(),
                points: pick(t_sim, sim),
                style: Style::Line,
            },
        ],
        log_log: false,
    }
}
