//! The Laplace drop (`laplace_drop`, and `laplace_drop_3d`): a drop at rest in another fluid,
//! no gravity, surface tension sigma between them. It must hold the Laplace pressure jump
//! `sigma / R` (2-D) or `2 sigma / R` (3-D) between its inside and the fluid around it, with
//! spurious currents weak against the capillary speed `sqrt(sigma / (rho R))`. Each case runs
//! as shipped (density ratio 1) and with the ambient fluid replaced by air (1:1000).
//!
//! The jump is the time mean over the second half of the run of the difference between the
//! mean pressures of the drop's particles more than 2h inside its interface and the ambient
//! particles more than 2h outside it and more than 2h from every wall; the centre is the
//! drop's centroid and R the radius of the disc or sphere of the drop's volume, at each step.
//! The mean is taken over the whole periods of the drop's breathing within that half
//! ([`whole_period_mean`]); each run writes the jump at every step of it to `jump.csv`.
//! A run checkpoints every tenth of the window, the window's start among them, and keeps
//! what it measured beside the checkpoint ([`run_measuring`]): interrupted, or rerun once
//! ended, it goes on from there.

use super::{
    Control, Report, ValidationResult, ValidationRun, box_span, equivalent_radius, fluid_positions,
    run_measuring,
};
use crate::plot::{self, Panel, Series, Style};
use lahar_sim::case::Case;
use lahar_sim::particles::Kind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The bar on the Laplace jump, relative to `sigma / R` or `2 sigma / R`.
pub const TOLERANCE: f64 = 0.02;
/// The aim for the spurious currents, relative to the capillary speed; reported, no bar.
pub const SPURIOUS_AIM: f64 = 1e-3;

/// The ambient fluid's block as shipped, and the air that replaces it for the 1:1000 run.
const AIR: (&str, &str) = (
    "name = \"ambient\"\nrho0 = 1000.0\n",
    "name = \"ambient\"\nrho0 = 1.0\ngamma = 1.4\n",
);

/// What the drop's particles tell at one instant.
struct Drop<const D: usize> {
    centre: [f64; D],
    radius: f64,
}

impl<const D: usize> Drop<D> {
    /// The drop's centroid and the radius of the disc or sphere of its volume (its particle
    /// count times `dp^D`).
    fn of(run: &ValidationRun<D>, drop: u32) -> Self {
        let members = fluid_positions(&run.sim.model, drop);
        let count = members.len().max(1) as f64;
        let mut centre = [0.0; D];
        for x in &members {
            for (s, xi) in centre.iter_mut().zip(x) {
                *s += xi;
            }
        }
        Drop {
            centre: centre.map(|s| s / count),
            radius: equivalent_radius::<D>(members.len().max(1), run.sim.model.dp),
        }
    }

    fn distance(&self, x: &[f64; D]) -> f64 {
        x.iter()
            .zip(self.centre)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
}

/// Sums over the window, each value weighted by the step's dt, and the run's steps.
#[derive(Default, Serialize, Deserialize)]
struct Window {
    /// The jump at each step of the window, with the step's dt.
    jumps: Vec<(f64, f64, f64)>,
    /// By radial bin dp wide: the sums of `p dt` and `dt` per particle.
    profile: BTreeMap<i64, (f64, f64)>,
    /// The largest fluid speed at any instant of the window, and the sum of the RMS speed
    /// times dt.
    fastest: f64,
    rms: f64,
    /// Over the whole run: the sum of the steps' dt and their count.
    steps: (f64, u64),
}

/// The dt-weighted mean of `(t, value, dt)` samples over the whole periods of their
/// oscillation about their mean, and the number of periods. A drop in air breathes (its
/// acoustic mode, the light air around it a free surface: in 3-D at 10 dp the jump swings
/// between -0.3 and 2.2 of the law with a period of 0.095 s, decaying over seconds), and a
/// window that ends part-way through a swing moves its mean by up to the swing over the
/// number of periods in it. Between upward crossings of the mean, a decaying swing's first,
/// larger half is above it and moves the mean up by about the amplitude times decay rate over
/// angular frequency; between downward crossings by as much down: the two means' average
/// leaves that out. Over all the samples where either direction crosses fewer than twice.
fn whole_period_mean(samples: &[(f64, f64, f64)]) -> (f64, usize) {
    let mean = |s: &[(f64, f64, f64)]| {
        let (vt, t) = s
            .iter()
            .fold((0.0, 0.0), |(vt, t), (_, v, dt)| (vt + v * dt, t + dt));
        vt / t
    };
    let all = mean(samples);
    let over_periods = |up: bool| {
        let crossings: Vec<usize> = (1..samples.len())
            .filter(|&k| (samples[k - 1].1 < all) == up && (samples[k].1 < all) != up)
            .collect();
        match crossings[..] {
            [first, .., last] => Some((mean(&samples[first..last]), crossings.len() - 1)),
            _ => None,
        }
    };
    match (over_periods(true), over_periods(false)) {
        (Some((up, n)), Some((down, m))) => (0.5 * (up + down), n.min(m)),
        _ => (all, 0),
    }
}

/// What one run gave.
struct Outcome {
    label: String,
    jump: f64,
    periods: usize,
    expected: f64,
    radius: f64,
    fastest: f64,
    rms: f64,
    profile: Vec<(f64, f64)>,
    history: Vec<(f64, f64)>,
    dt: f64,
}

fn drop_run<const D: usize>(
    case: &Case,
    label: &str,
    dir: &Path,
    ctl: &Control,
    on_step: &mut impl FnMut(f64, f64),
) -> Result<Outcome, Box<dyn std::error::Error>> {
    let initial = lahar_sim::case::build::<D>(case)?;
    let m0 = &initial.model;
    let index = |name: &str| {
        m0.fluids
            .iter()
            .position(|f| f.name == name)
            .map(|i| i as u32)
            .ok_or_else(|| format!("{}: no fluid named `{name}`", case.path.display()))
    };
    let (drop, ambient) = (index("drop")?, index("ambient")?);
    let sigma = m0
        .physics
        .interfaces
        .first()
        .map(|i| i.sigma)
        .ok_or_else(|| format!("{}: no [[interface]]", case.path.display()))?;
    let walls: Vec<(f64, f64)> = (0..D)
        .map(|axis| box_span(case, axis).ok_or("the case has no tank"))
        .collect::<Result<_, _>>()?;
    let h = m0.h();
    let end = initial.run.end_time;
    let late = 0.5 * end;
    let (run, window) = run_measuring::<D, Window>(
        case,
        dir,
        Some(late / 10.0),
        ctl,
        Window::default(),
        |r, window| {
            let t = r.sim.time;
            on_step(t, end);
            let dt = r.sim.last.as_ref().map_or(0.0, |i| i.dt);
            window.steps = (window.steps.0 + dt, window.steps.1 + 1);
            if t <= late {
                return;
            }
            r.sim.backend.sync_host(&mut r.sim.model);
            let shape = Drop::<D>::of(r, drop);
            let m = &r.sim.model;
            let (c, f) = (m.particles.core, &m.particles.fields);
            let (x, v, p, kind, fluid) = (
                f.vector::<D>(c.x),
                f.vector::<D>(c.v),
                f.scalar(c.p),
                f.ints(c.kind),
                f.ints(c.fluid),
            );
            let (mut inside, mut outside) = ((0.0, 0.0), (0.0, 0.0));
            let (mut fastest, mut squares, mut n) = (0.0f64, 0.0, 0.0);
            for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
                let d = shape.distance(&x[i]);
                let clear = x[i]
                    .iter()
                    .zip(&walls)
                    .all(|(xi, (lo, hi))| xi - lo > 2.0 * h && hi - xi > 2.0 * h);
                if fluid[i] == drop && d < shape.radius - 2.0 * h {
                    inside = (inside.0 + p[i], inside.1 + 1.0);
                } else if fluid[i] == ambient && d > shape.radius + 2.0 * h && clear {
                    outside = (outside.0 + p[i], outside.1 + 1.0);
                }
                if clear {
                    let bin = window.profile.entry((d / m.dp).floor() as i64).or_default();
                    bin.0 += p[i] * dt;
                    bin.1 += dt;
                }
                let speed2: f64 = v[i].iter().map(|u| u * u).sum();
                fastest = fastest.max(speed2.sqrt());
                squares += speed2;
                n += 1.0;
            }
            if inside.1 == 0.0 || outside.1 == 0.0 {
                return;
            }
            let jump = inside.0 / inside.1 - outside.0 / outside.1;
            window.jumps.push((t, jump, dt));
            window.fastest = window.fastest.max(fastest);
            window.rms += (squares / n).sqrt() * dt;
        },
    )?;
    let span: f64 = window.jumps.iter().map(|j| j.2).sum();
    if span == 0.0 {
        return Err(format!(
            "{}: at no step of the window [{late}, {end}] s were there particles both 2h inside the drop and 2h outside it",
            case.path.display()
        )
        .into());
    }
    let shape = Drop::<D>::of(&run, drop);
    let m = &run.sim.model;
    let expected = (D - 1) as f64 * sigma / shape.radius;
    let capillary_speed = (sigma / (m.fluids[drop as usize].rho0 * shape.radius)).sqrt();
    let dp = m.dp;
    let (jump, periods) = whole_period_mean(&window.jumps);
    let mut csv = String::from("t,jump_pa\n");
    for (t, j, _) in &window.jumps {
        csv.push_str(&format!("{t:.6e},{j:.6e}\n"));
    }
    std::fs::write(dir.join("jump.csv"), csv)?;
    eprintln!(
        "{label}: jump {jump:.4} Pa over {periods} periods against {expected:.4} ({:+.2} %), spurious RMS {:.3e} of the capillary speed",
        100.0 * (jump / expected - 1.0),
        window.rms / span / capillary_speed
    );
    Ok(Outcome {
        label: label.to_string(),
        jump,
        periods,
        expected,
        radius: shape.radius,
        fastest: window.fastest / capillary_speed,
        rms: window.rms / span / capillary_speed,
        profile: window
            .profile
            .iter()
            .map(|(bin, (pt, t))| ((*bin as f64 + 0.5) * dp / shape.radius, pt / t / expected))
            .collect(),
        history: window
            .jumps
            .iter()
            .map(|(t, j, _)| (*t, j / expected))
            .collect(),
        dt: window.steps.0 / window.steps.1.max(1) as f64,
    })
}

pub fn validate<const D: usize>(
    case: &Case,
    dir: &Path,
    ctl: &Control,
    mut on_step: impl FnMut(f64, f64),
) -> ValidationResult {
    if !case.source.contains(AIR.0) {
        return Err(format!(
            "{}: the ambient fluid's block is not the shipped one, which the 1:1000 run replaces",
            case.path.display()
        )
        .into());
    }
    let air = Case::parse(&case.path, case.source.replace(AIR.0, AIR.1))?;
    let runs = [
        drop_run::<D>(case, "1:1", &dir.join("ratio1"), ctl, &mut on_step)?,
        drop_run::<D>(&air, "1:1000", &dir.join("ratio1000"), ctl, &mut on_step)?,
    ];
    let mut r = Report::new(&case.name());
    for (tag, run) in ["ratio1", "ratio1000"].iter().zip(&runs) {
        let err = run.jump / run.expected - 1.0;
        r.value(&format!("{tag}_jump_pa"), format!("{:.4}", run.jump));
        r.value(
            &format!("{tag}_expected_pa"),
            format!("{:.4}", run.expected),
        );
        r.value(&format!("{tag}_jump_err"), format!("{err:+.4}"));
        r.value(&format!("{tag}_periods"), run.periods);
        r.value(
            &format!("{tag}_radius_dp"),
            format!("{:.2}", run.radius / case.file.particles.dp),
        );
        r.value(
            &format!("{tag}_spurious_max"),
            format!("{:.3e}", run.fastest),
        );
        r.value(&format!("{tag}_spurious_rms"), format!("{:.3e}", run.rms));
        r.value(&format!("{tag}_mean_dt"), format!("{:.3e}", run.dt));
        r.passed &= err.abs() < TOLERANCE;
    }
    let law = if D == 2 { "sigma / R" } else { "2 sigma / R" };
    r.notes.push(format!(
        "jump: the time mean over the whole periods of the drop's breathing within the second half of the run (the mean between its first and last upward crossings of its mean there and that between the downward ones, averaged; periods: how many whole ones) of the mean pressure of the drop's particles more than 2h inside its interface less that of the ambient fluid's more than 2h outside it and 2h from the walls; jump_err: against {law} with R the radius of the drop's volume, bar {TOLERANCE}"
    ));
    r.notes.push(format!(
        "spurious_max: the fastest fluid particle at any instant of that window, spurious_rms: the time mean of the RMS speed of the fluid, both over the capillary speed sqrt(sigma / (rho_drop R)); aim {SPURIOUS_AIM:e}, no bar"
    ));
    let figure = dir.join(format!("{}.png", case.name()));
    let series = |pick: fn(&Outcome) -> &Vec<(f64, f64)>, style: Style| -> Vec<Series> {
        runs.iter()
            .map(|run| Series {
                name: run.label.clone(),
                points: pick(run).clone(),
                style,
            })
            .collect()
    };
    let panels = [
        Panel {
            title: format!("time-mean pressure over {law}, by distance from the centre"),
            x_label: "r / R".into(),
            y_label: "p / jump".into(),
            series: series(|o| &o.profile, Style::Points),
            log_log: false,
        },
        Panel {
            title: format!("pressure jump over {law}"),
            x_label: "t (s)".into(),
            y_label: "jump / law".into(),
            series: series(|o| &o.history, Style::Line),
            log_log: false,
        },
    ];
    plot::panels(&figure, &panels, 2)?;
    r.figures.push(figure);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::whole_period_mean;
    use std::f64::consts::PI;

    /// A jump of 20 Pa breathing as the 3-D drop in air does (amplitude 25 Pa, period 0.095 s,
    /// decaying at 1 /s), over a window of 5.26 periods.
    #[test]
    fn a_breathing_jump_is_averaged_over_whole_periods() {
        let dt = 1e-5;
        let samples: Vec<(f64, f64, f64)> = (0..50_000)
            .map(|k| {
                let t = 0.5 + k as f64 * dt;
                let swing = 25.0 * (-(t - 0.5)).exp() * (2.0 * PI * (t - 0.5) / 0.095).sin();
                (t, 20.0 + swing, dt)
            })
            .collect();
        let plain = samples.iter().map(|s| s.1 * s.2).sum::<f64>() / 0.5;
        let (mean, periods) = whole_period_mean(&samples);
        assert_eq!(periods, 4);
        assert!((plain - 20.0).abs() > 0.02 * 20.0, "plain mean {plain}");
        assert!(
            (mean - 20.0).abs() < 0.002 * 20.0,
            "over whole periods {mean}"
        );
    }
}
