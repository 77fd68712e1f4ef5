//! Conservation and determinism: momentum balance in an isolated periodic box,
//! bit-identical results at any thread count, mirror symmetry of a symmetric case.

use crate::common::*;
use lahar_sim::diagnostics::summary;
use lahar_sim::particles::Kind;
use lahar_sim::run::Run;
use std::sync::atomic::AtomicBool;

/// A fully periodic 2-D box of fluid with no walls and no external force.
const PERIODIC_BOX: &str = r#"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.2, 0.2]
periodic = ["x", "y"]
[particles]
dp = 0.01
[[fluid]]
name = "water"
rho0 = 1000.0
kinematic_viscosity = 1.0e-3
[sound_speed]
velocity = 0.5
[artificial_viscosity]
alpha = 0.05
[forces]
gravity = [0.0, 0.0]
[time]
end = 1.0
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [0.2, 0.2]
fluid = "water"
"#;

/// Deterministic pseudo-random numbers in [-1, 1).
fn noise(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
}

/// The momentum drift over 50 steps of the periodic box with random velocities and
/// densities, over the sum of `m |v|`, with the kernel-gradient correction on or off.
fn momentum_drift(correct: bool) -> f64 {
    let source = PERIODIC_BOX.replace(
        "dp = 0.01",
        &format!("dp = 0.01\nkernel_correction = {correct}"),
    );
    let case = inline(&source).unwrap();
    let mut run = quiet::<2>(&case);
    let c = run.sim.model.particles.core;
    let mut seed = 7;
    {
        let f = &mut run.sim.model.particles.fields;
        for v in f.vector_mut::<2>(c.v) {
            *v = [0.3 * noise(&mut seed), 0.3 * noise(&mut seed)];
        }
        for r in f.scalar_mut(c.rho) {
            *r = 1000.0 * (1.0 + 0.005 * noise(&mut seed));
        }
    }
    let before = summary(&run.sim.model);
    let scale: f64 = {
        let f = &run.sim.model.particles.fields;
        f.vector::<2>(c.v)
            .iter()
            .zip(f.scalar(c.m))
            .map(|(v, m)| m * v[0].hypot(v[1]))
            .sum()
    };
    steps(&mut run, 50);
    let after = summary(&run.sim.model);
    assert_eq!(after.fluid_particles, before.fluid_particles);
    // The flow did something: the test would not notice a solver that never moves.
    assert!((after.kinetic_energy - before.kinetic_energy).abs() > 1e-6 * before.kinetic_energy);
    (0..2)
        .map(|k| (after.momentum[k] - before.momentum[k]).abs() / scale)
        .fold(0.0, f64::max)
}

/// Uncorrected, every pair force is equal and opposite: momentum is kept to round-off. The
/// correction, applied to each particle's own sums, is not conservative: in this box, shaken
/// at Mach 0.6 into disorder, it drifts by 1.3e-3 of the momentum scale in 50 steps
/// (measured); the bar is 5e-3.
#[test]
fn momentum_is_conserved_in_an_isolated_periodic_box() {
    let exact = momentum_drift(false);
    assert!(exact < 1e-12, "uncorrected: momentum drifted by {exact:e}");
    let corrected = momentum_drift(true);
    eprintln!("momentum drift over 50 steps: {exact:.2e} uncorrected, {corrected:.2e} corrected");
    assert!(
        corrected < 5e-3,
        "corrected: momentum drifted by {corrected:e}"
    );
}

fn run_with_threads(threads: usize) -> lahar_sim::particles::Particles {
    let case = shipped_with("dam_break_2d", &[("dp = 0.01", "dp = 0.025")]);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut run = quiet::<2>(&case);
        steps(&mut run, 40);
        run.sim.model.particles.clone()
    })
}

#[test]
fn results_are_bit_identical_at_one_and_two_threads() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    assert_bit_identical(&one, &two);
}

#[test]
fn a_symmetric_tank_stays_mirror_symmetric() {
    // Still water in a symmetric tank: every particle has a mirror image about x = 0.5.
    let case = shipped_with("hydrostatic_2d", &[("dp = 0.02", "dp = 0.05")]);
    let mut run = quiet::<2>(&case);
    steps(&mut run, 200);
    let f = &run.sim.model.particles.fields;
    let c = run.sim.model.particles.core;
    let (x, v, kind) = (f.vector::<2>(c.x), f.vector::<2>(c.v), f.ints(c.kind));
    let fluid: Vec<usize> = (0..f.len()).filter(|&i| kind[i] == Kind::FLUID).collect();
    let mut worst: f64 = 0.0;
    let mut moved: f64 = 0.0;
    for &i in &fluid {
        let mirror = [1.0 - x[i][0], x[i][1]];
        let j = fluid
            .iter()
            .copied()
            .min_by(|&a, &b| {
                let d = |k: usize| (x[k][0] - mirror[0]).hypot(x[k][1] - mirror[1]);
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        worst = worst.max((x[j][0] - mirror[0]).hypot(x[j][1] - mirror[1]));
        worst = worst.max((v[j][0] + v[i][0]).abs() + (v[j][1] - v[i][1]).abs());
        moved = moved.max(v[i][0].hypot(v[i][1]));
    }
    assert!(moved > 0.0, "nothing moved");
    assert!(worst < 1e-9, "mirror symmetry broken by {worst:e}");
}

/// A closed 0.2 m box full of water, no gravity, shaken at 0.3 m/s (a tenth of its sound
/// speed) into disorder; `sealed` or not.
fn shaken_box(sealed: bool) -> Run<2, lahar_sim::backend::Cpu<2>> {
    shake(quiet::<2>(&box_of_water(sealed, "")))
}

/// The case of [`shaken_box`], with `water` after the water's keys (more of its keys, and
/// tables).
fn box_of_water(sealed: bool, water: &str) -> lahar_sim::case::Case {
    let source = format!(
        r#"
dimension = 2
[particles]
dp = 0.01
[[fluid]]
name = "water"
rho0 = 1000.0
kinematic_viscosity = 1.0e-3
{water}
[sound_speed]
velocity = 0.3
[boundary]
clamp_pressure = false
sealed = {sealed}
[forces]
gravity = [0.0, 0.0]
[time]
end = 1.0
[[geometry]]
shape = "tank"
min = [0.0, 0.0]
max = [0.2, 0.2]
walls = ["x-", "x+", "y-", "y+"]
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [0.2, 0.2]
fluid = "water"
"#
    );
    inline(&source).unwrap()
}

/// Gives every fluid particle of `run` a random velocity of up to 0.3 m/s in each component.
fn shake(mut run: Run<2, lahar_sim::backend::Cpu<2>>) -> Run<2, lahar_sim::backend::Cpu<2>> {
    let c = run.sim.model.particles.core;
    let mut seed = 11;
    let kind = run.sim.model.particles.fields.ints(c.kind).to_vec();
    for (v, k) in run
        .sim
        .model
        .particles
        .fields
        .vector_mut::<2>(c.v)
        .iter_mut()
        .zip(kind)
    {
        if k == Kind::FLUID {
            *v = [0.3 * noise(&mut seed), 0.3 * noise(&mut seed)];
        }
    }
    run
}

/// The fluid particles' `(id, rho, c)`, by id.
fn densities_by_id(run: &Run<2, lahar_sim::backend::Cpu<2>>) -> Vec<(u32, f64, f64)> {
    let m = &run.sim.model;
    let (c, f) = (m.particles.core, &m.particles.fields);
    let (id, kind, rho, cs) = (f.ints(c.id), f.ints(c.kind), f.scalar(c.rho), f.scalar(c.c));
    let mut out: Vec<(u32, f64, f64)> = (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| (id[i], rho[i], cs[i]))
        .collect();
    out.sort_by_key(|e| e.0);
    out
}

/// As the particles rearrange, continuity moves the box's fluid volume `sum m / rho` (it
/// follows the kernel sum, which depends on the arrangement: `lahar_physics::sealed`);
/// sealed, the volume stays at its start, and a step's shift is one and the same pressure
/// for every particle.
#[test]
fn a_sealed_box_holds_its_fluid_volume_with_one_pressure_shift() {
    let drift = |sealed: bool| {
        let mut run = shaken_box(sealed);
        let v0 = summary(&run.sim.model).volume;
        steps(&mut run, 300);
        summary(&run.sim.model).volume / v0 - 1.0
    };
    let (open, sealed) = (drift(false), drift(true));
    eprintln!("fluid volume drift over 300 steps: {open:.3e} unsealed, {sealed:.3e} sealed");
    assert!(
        open.abs() > 1e-4,
        "the unsealed box did not drift: {open:e}"
    );
    // Each step puts the volume back to second order in its own drift.
    assert!(sealed.abs() < 1e-8, "the sealed box drifted: {sealed:e}");
    // One step from the same state. The unsealed step's volume and compliance give the shift
    // `(V - V_0) / sum m / (rho c)^2` the sealed step must have applied, each particle's
    // density by `dp / c^2` with its own c (the one the step's last evaluation gave).
    let v0 = summary(&shaken_box(false).sim.model).volume;
    let one_step = |sealed: bool| {
        let mut run = shaken_box(sealed);
        steps(&mut run, 1);
        let volume = summary(&run.sim.model).volume;
        (densities_by_id(&run), volume)
    };
    let ((a, v_open), (b, v_sealed)) = (one_step(false), one_step(true));
    let m = 1000.0 * 0.01 * 0.01;
    let compliance: f64 = a.iter().map(|x| m / (x.1 * x.2).powi(2)).sum();
    let expected = (v_open - v0) / compliance;
    let shift: Vec<f64> = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (y.1 - x.1) * x.2 * x.2)
        .collect();
    let mean = shift.iter().sum::<f64>() / shift.len() as f64;
    let spread = shift.iter().map(|d| (d - mean).abs()).fold(0.0, f64::max);
    eprintln!(
        "the first step: drift {:.3e} unsealed, {:.3e} sealed; shift {mean:.6e} Pa (expected {expected:.6e}), spread {spread:.2e} Pa",
        v_open / v0 - 1.0,
        v_sealed / v0 - 1.0
    );
    assert!(
        (v_sealed - v0).abs() < 1e-3 * (v_open - v0).abs(),
        "the step's drift is not taken out"
    );
    assert!(
        (mean / expected - 1.0).abs() < 1e-6,
        "shift {mean:e} Pa, expected {expected:e}"
    );
    assert!(
        spread < 1e-6 * mean.abs(),
        "the shift is not uniform: {spread:e} of {mean:e} Pa"
    );
}

/// A sealed 0.2 m box of water at rest, no gravity, adiabatic, that expands with
/// temperature (the rest-density form, alpha 2e-4 /K) from 300 K, cooled at once by 5 K to a
/// uniform 295 K: its rest density rises by 1e-3. Holding its volume, the box's pressure
/// level falls by `rho c^2` 1e-3 (9 Pa at c0 3 m/s); holding its volume scaled by the rest
/// volume (`lahar_physics::sealed::held_volume`), it stays where it started.
#[test]
fn a_cooled_sealed_box_keeps_its_pressure_level() {
    let case = box_of_water(
        true,
        "temperature = 300.0\nspecific_heat = 4180.0\nconductivity = 0.6\nexpansion = 2.0e-4\n\
         [heat]\nexpansion = \"rest_density\"\nreference_temperature = 300.0",
    );
    let level = |follow: bool| {
        let mut run = quiet::<2>(&case);
        let m = &mut run.sim.model;
        assert!(m.physics.sealed.is_some_and(|s| s.rest.is_some()));
        if !follow {
            m.physics.sealed.as_mut().unwrap().rest = None;
        }
        let c = m.particles.core;
        let kind = m.particles.fields.ints(c.kind).to_vec();
        for (t, k) in m.particles.fields.scalar_mut(c.t).iter_mut().zip(&kind) {
            if *k == Kind::FLUID {
                *t = 295.0;
            }
        }
        steps(&mut run, 20);
        let f = &run.sim.model.particles.fields;
        let p: Vec<f64> = (0..f.len())
            .filter(|&i| kind[i] == Kind::FLUID)
            .map(|i| f.scalar(c.p)[i])
            .collect();
        p.iter().sum::<f64>() / p.len() as f64
    };
    let drop = 1000.0 * 3.0f64.powi(2) * 1e-3;
    let (held, fixed) = (level(true), level(false));
    eprintln!(
        "mean pressure after cooling: {held:.4} Pa holding the rest volume's share, {fixed:.4} Pa holding the volume (drop {drop} Pa)"
    );
    assert!(held.abs() < 0.02 * drop, "the level moved by {held} Pa");
    assert!(
        (fixed + drop).abs() < 0.05 * drop,
        "holding the volume, the level fell by {} Pa",
        -fixed
    );
}

/// Fluid that leaves a sealed box stops the run: the volume it holds would no longer be its
/// fluid's, and the shift would lower the level by the lost volume's worth each step. The
/// failure lists the particle in `removed.csv`, as its message says.
#[test]
fn fluid_leaving_a_sealed_box_stops_the_run() {
    let case = box_of_water(true, "");
    let dir = temp_dir("sealed-leak");
    let run = Run::create(&case, setup::<2>(&case), Default::default(), &dir, None).unwrap();
    let mut run = shake(run);
    let c = run.sim.model.particles.core;
    let f = &mut run.sim.model.particles.fields;
    let kind = f.ints(c.kind).to_vec();
    let first = kind.iter().position(|&k| k == Kind::FLUID).unwrap();
    let id = f.ints(c.id)[first];
    f.vector_mut::<2>(c.x)[first] = [5.0, 5.0];
    let failure = match run.advance(1.0, &AtomicBool::new(false), |_, _| {}) {
        Err(lahar_sim::run::RunError::Failed(failure)) => failure,
        other => panic!("not a failure: {:?}", other.map_err(|e| e.to_string())),
    };
    assert_eq!(
        failure,
        lahar_sim::simulation::Failure::LeftSealedBox { removed: 1 }
    );
    assert!(failure.to_string().contains("boundary.sealed"), "{failure}");
    let removed = std::fs::read_to_string(dir.join("removed.csv")).unwrap();
    let rows: Vec<&str> = removed.lines().skip(1).collect();
    assert_eq!(rows.len(), 1, "{removed}");
    assert_eq!(
        rows[0].split(',').nth(1),
        Some(id.to_string().as_str()),
        "{removed}"
    );
    assert!(dir.join("failure.vtu").is_file());
}
