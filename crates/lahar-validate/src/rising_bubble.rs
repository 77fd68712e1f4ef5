//! The rising bubble: a gas bubble rising through a liquid at density ratio 1:1000, its mean
//! rise velocity read between 1.5 d of rise and 1 d below the lid (d the volume-equivalent
//! diameter). In 2-D (`rising_bubble_2d`, Hysing et al. 2009, case 2) there is no analytic
//! answer, and the validation is one of resolution: that velocity must agree within 5 % between
//! 16 and 32 particles per diameter. In 3-D (`rising_bubble`, an air bubble in water) it is
//! held against the spherical-cap law `U = 0.711 sqrt(g d)` (Davies & Taylor 1950; for Eotvos
//! numbers above 40 and Reynolds numbers above 150) times the wall factor `1.13 exp(-d/D)` of
//! a tube of diameter D (Clift, Grace & Weber 1978, for 0.125 <= d/D <= 0.6), within 15 %.
//!
//! The bubble's centroid height comes from `diagnostics.csv` (the `<axis>_<gas>` column of the
//! vertical axis), so a run resumed from its checkpoint loses nothing; the rise velocity over
//! time is its central difference. What the bubble became, the count of its fragments and the
//! largest one's share of the gas, is read from the last state.

use super::{
    Control, Report, Table, ValidationResult, box_span, equivalent_radius, fluid_positions,
    run_to_end, with_replaced,
};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use std::collections::HashMap;
use std::path::Path;

/// The bar on the difference of the rise velocities at the two resolutions (2-D).
pub const TOLERANCE: f64 = 0.05;
/// The bar on the rise velocity against the spherical-cap law with its wall factor (3-D).
pub const LAW_TOLERANCE: f64 = 0.15;
/// The 2-D resolutions, as multiples of the shipped case's spacing (16 and 32 particles
/// across d).
const REFINEMENTS: [f64; 2] = [1.0, 0.5];
/// Checkpoints every so many seconds, so that the finer run survives interruption.
const CHECKPOINT_EVERY: f64 = 0.5;
/// Gas particles closer than this many dp belong to the same fragment.
const LINK: f64 = 1.5;

/// What one resolution gave.
struct Rise {
    particles_per_diameter: f64,
    /// `(t, centroid height)` and `(t, rise velocity)`.
    height: Vec<(f64, f64)>,
    velocity: Vec<(f64, f64)>,
    /// The mean rise velocity over the window, when the bubble crossed it.
    window: Option<f64>,
    /// The largest rise velocity before the window, and when.
    peak: (f64, f64),
    fragments: usize,
    largest_share: f64,
    /// The gas particles at the end, in the plane of the first and the vertical axis.
    last: Vec<(f64, f64)>,
    diameter: f64,
    /// The magnitude of gravity.
    gravity: f64,
    /// Over the whole run, from `diagnostics.csv`.
    mean_dt: f64,
    /// Simulated over wall-clock time of the steps this command ran; none where the run was
    /// already complete.
    time_ratio: Option<f64>,
}

/// The time `series` first reaches `level`, by linear interpolation.
fn first_reaching(series: &[(f64, f64)], level: f64) -> Option<f64> {
    series.windows(2).find_map(|w| {
        let ((t0, y0), (t1, y1)) = (w[0], w[1]);
        (y0 < level && y1 >= level).then(|| t0 + (t1 - t0) * (level - y0) / (y1 - y0))
    })
}

/// The fragments of a set of points linked within `link`: their count and the largest's share
/// of the points (union-find over a grid of cells `link` wide).
fn fragments<const D: usize>(points: &[[f64; D]], link: f64) -> (usize, f64) {
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let cell = |p: &[f64; D]| p.map(|x| (x / link).floor() as i64);
    let mut grid: HashMap<[i64; D], Vec<usize>> = HashMap::new();
    for (i, p) in points.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(i);
    }
    let offsets: Vec<[i64; D]> = (0..3usize.pow(D as u32))
        .map(|k| std::array::from_fn(|a| (k / 3usize.pow(a as u32) % 3) as i64 - 1))
        .collect();
    let mut parent: Vec<usize> = (0..points.len()).collect();
    for (i, p) in points.iter().enumerate() {
        let home = cell(p);
        for offset in &offsets {
            let near: [i64; D] = std::array::from_fn(|a| home[a] + offset[a]);
            for &j in grid.get(&near).into_iter().flatten() {
                let distance = p
                    .iter()
                    .zip(&points[j])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt();
                if j > i && distance < link {
                    let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                    parent[a] = b;
                }
            }
        }
    }
    let mut sizes: HashMap<usize, usize> = HashMap::new();
    for i in 0..points.len() {
        *sizes.entry(root(&mut parent, i)).or_default() += 1;
    }
    let largest = sizes.values().copied().max().unwrap_or(0);
    (sizes.len(), largest as f64 / points.len().max(1) as f64)
}

fn rise_run<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Rise, Box<dyn std::error::Error>> {
    let initial = lahar_sim::case::build::<D>(case)?;
    let m0 = &initial.model;
    let gas_index = (0..m0.fluids.len())
        .min_by(|&a, &b| m0.fluids[a].rho0.total_cmp(&m0.fluids[b].rho0))
        .ok_or_else(|| format!("{}: no fluid", case.path.display()))?;
    let gas = m0.fluids[gas_index].name.clone();
    let count = fluid_positions(m0, gas_index as u32).len();
    let dp = m0.dp;
    let diameter = 2.0 * equivalent_radius::<D>(count, dp);
    let up = D - 1;
    let lid = box_span(case, up).ok_or("the case has no tank")?.1;
    let end = initial.run.end_time;
    let (mut wall, mut simulated) = (0.0, 0.0);
    let mut clock = std::time::Instant::now();
    let mut run = run_to_end::<D>(case, dir, Some(CHECKPOINT_EVERY), ctl, |r| {
        on_step(r.sim.time, end);
        simulated += r.sim.last.as_ref().map_or(0.0, |i| i.dt);
        wall += clock.elapsed().as_secs_f64();
        clock = std::time::Instant::now();
    })?;
    let axis = ["x", "y", "z"][up];
    let diagnostics = Table::read_skipping(&dir.join("diagnostics.csv"), &["limit"])?;
    let height = diagnostics
        .points("t", &format!("{axis}_{gas}"))
        .ok_or_else(|| format!("{}: diagnostics.csv has no {axis}_{gas}", dir.display()))?;
    let velocity: Vec<(f64, f64)> = height
        .windows(3)
        .map(|w| (w[1].0, (w[2].1 - w[0].1) / (w[2].0 - w[0].0)))
        .collect();
    // Over the whole run, resumed parts included: the last row's time over its step count.
    let mean_dt = diagnostics
        .points("t", "step")
        .and_then(|rows| rows.last().copied())
        .map_or(f64::NAN, |(t, steps)| t / steps.max(1.0));
    let y0 = height.first().map_or(0.0, |p| p.1);
    let (start, stop) = (y0 + 1.5 * diameter, lid - diameter);
    let window = first_reaching(&height, start)
        .zip(first_reaching(&height, stop))
        .map(|(ta, tb)| (stop - start) / (tb - ta));
    let before = first_reaching(&height, start).unwrap_or(f64::INFINITY);
    let peak = velocity
        .iter()
        .filter(|(t, _)| *t < before)
        .fold(
            (0.0, 0.0),
            |best, &(t, v)| if v > best.0 { (v, t) } else { best },
        );
    run.sim.backend.sync_host(&mut run.sim.model);
    let m = &run.sim.model;
    let gas_at = fluid_positions(m, gas_index as u32);
    let (pieces, largest_share) = fragments(&gas_at, LINK * dp);
    Ok(Rise {
        particles_per_diameter: diameter / dp,
        height,
        velocity,
        window,
        peak,
        fragments: pieces,
        largest_share,
        last: gas_at.iter().map(|p| (p[0], p[up])).collect(),
        diameter,
        gravity: m.physics.gravity.iter().map(|g| g * g).sum::<f64>().sqrt(),
        mean_dt,
        time_ratio: (simulated > 0.0).then(|| simulated / wall.max(f64::MIN_POSITIVE)),
    })
}

pub fn validate<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    let dp = case.file.particles.dp;
    let refinements: &[f64] = if D == 2 { &REFINEMENTS } else { &[1.0] };
    let mut rises = Vec::new();
    for factor in refinements {
        let resolved = with_replaced(case, "dp", dp * factor)?;
        let sub = dir.join(format!("dp{:.5}", dp * factor));
        rises.push(rise_run::<D>(&resolved, &sub, ctl, &mut on_step)?);
    }
    let mut r = Report::new(&case.name());
    for rise in &rises {
        let tag = format!("ppd{:.0}", rise.particles_per_diameter);
        r.value(
            &format!("{tag}_rise_velocity"),
            rise.window.map_or("nan".into(), |u| format!("{u:.4}")),
        );
        r.value(
            &format!("{tag}_peak_velocity"),
            format!("{:.4}", rise.peak.0),
        );
        r.value(&format!("{tag}_peak_time_s"), format!("{:.3}", rise.peak.1));
        r.value(&format!("{tag}_fragments"), rise.fragments);
        r.value(
            &format!("{tag}_largest_share"),
            format!("{:.3}", rise.largest_share),
        );
        r.value(&format!("{tag}_mean_dt"), format!("{:.3e}", rise.mean_dt));
        r.value(
            &format!("{tag}_time_ratio"),
            rise.time_ratio
                .map_or("none".into(), |ratio| format!("1:{:.0}", 1.0 / ratio)),
        );
    }
    if D == 2 {
        match (rises[0].window, rises[1].window) {
            (Some(coarse), Some(fine)) => {
                let difference = fine / coarse - 1.0;
                r.value("rise_velocity_difference", format!("{difference:+.4}"));
                r.passed = difference.abs() < TOLERANCE;
            }
            _ => {
                r.value("rise_velocity_difference", "nan");
                r.passed = false;
            }
        }
    } else {
        let rise = &rises[0];
        let tube = box_span(case, 0)
            .map(|(lo, hi)| hi - lo)
            .ok_or("the case has no tank")?;
        let law =
            0.711 * (rise.gravity * rise.diameter).sqrt() * 1.13 * (-rise.diameter / tube).exp();
        r.value("diameter_over_tube", format!("{:.3}", rise.diameter / tube));
        r.value("law_rise_velocity", format!("{law:.4}"));
        match rise.window {
            Some(u) => {
                let err = u / law - 1.0;
                r.value("rise_velocity_err", format!("{err:+.4}"));
                r.passed = err.abs() < LAW_TOLERANCE;
            }
            None => {
                r.value("rise_velocity_err", "nan");
                r.passed = false;
            }
        }
        r.notes.push(format!(
            "law_rise_velocity: 0.711 sqrt(g d) 1.13 exp(-d/D), D the tank's width along x (a square duct stands for the tube); rise_velocity_err against it, bar {LAW_TOLERANCE}"
        ));
    }
    r.notes.push(format!(
        "rise_velocity: the centroid's rise from 1.5 d above its start to 1 d below the lid over the time it took (d the diameter of the gas's initial area); rise_velocity_difference: the finer against the coarser, bar {TOLERANCE}; peak_velocity: the largest rise velocity (the centroid's central difference between rows of diagnostics.csv) before that window (Hysing et al. 2009 report about 0.25 m/s at t = 0.73 s for this case, with free-slip side walls 2 m tall); fragments: the gas particles at the end linked within {LINK} dp, largest_share the largest fragment's share of them"
    ));
    let figure = dir.join(format!("{}.png", case.name()));
    let label = |rise: &Rise| format!("{:.0} per d", rise.particles_per_diameter);
    let series = |pick: fn(&Rise) -> &Vec<(f64, f64)>, style: Style| -> Vec<Series> {
        rises
            .iter()
            .map(|rise| Series {
                name: label(rise),
                points: pick(rise).clone(),
                style,
            })
            .collect()
    };
    let mut panels = vec![
        Panel {
            title: "centroid height of the gas".into(),
            x_label: "t (s)".into(),
            y_label: "y (m)".into(),
            series: series(|r| &r.height, Style::Line),
            log_log: false,
        },
        Panel {
            title: "rise velocity of the gas's centroid".into(),
            x_label: "t (s)".into(),
            y_label: "v (m/s)".into(),
            series: series(|r| &r.velocity, Style::Line),
            log_log: false,
        },
    ];
    for rise in &rises {
        panels.push(Panel {
            title: format!("gas particles at the end, {}", label(rise)),
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: vec![Series {
                name: label(rise),
                points: rise.last.clone(),
                style: Style::Points,
            }],
            log_log: false,
        });
    }
    plot::panels(&figure, &panels, 2)?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::{first_reaching, fragments};

    #[test]
    fn a_cube_and_a_point_apart_are_two_fragments_in_3d() {
        let mut points: Vec<[f64; 3]> = (0..27)
            .map(|k| [(k % 3) as f64, (k / 3 % 3) as f64, (k / 9) as f64])
            .collect();
        points.push([2.0, 2.0, 4.0]);
        assert_eq!(fragments(&points, 1.5).0, 2);
        points.push([2.0, 2.0, 3.0]);
        assert_eq!(fragments(&points, 1.5), (1, 1.0));
    }

    #[test]
    fn two_separate_clusters_are_two_fragments() {
        let mut points: Vec<[f64; 2]> = (0..10)
            .flat_map(|i| (0..10).map(move |j| [i as f64, j as f64]))
            .collect();
        points.extend((0..5).map(|i| [20.0 + i as f64, 0.0]));
        let (count, share) = fragments(&points, 1.5);
        assert_eq!(count, 2);
        assert!((share - 100.0 / 105.0).abs() < 1e-12);
    }

    #[test]
    fn a_level_is_reached_between_the_samples_that_straddle_it() {
        let series = [(0.0, 0.0), (1.0, 1.0), (2.0, 3.0), (3.0, 2.0)];
        assert_eq!(first_reaching(&series, 2.0), Some(1.5));
        assert_eq!(first_reaching(&series, 4.0), None);
    }
}
