//! Heat conduction (`lahar_physics::interaction::heat`) against what it must do: keep the
//! energy of a fluid walled in by adiabatic walls to rounding, hold the slab's steady line
//! with each plate carrying `k dT / L`, give the fluid a heat-flux wall's flux, and follow
//! the series solution of the slab's transient.

use crate::common::*;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;
use std::f64::consts::PI;

/// Still water in a closed 2-D box: every wall adiabatic by default, no gravity, so that only
/// heat moves.
const BOX: &str = r#"
dimension = 2
[particles]
dp = 0.02
h_factor = 1.5
[[fluid]]
name = "water"
rho0 = 1000.0
kinematic_viscosity = 1.0e-3
specific_heat = 4180.0
conductivity = 6000.0
temperature = 300.0
[sound_speed]
velocity = 0.01
[forces]
gravity = [0.0, 0.0]
[time]
end = 10.0
[[geometry]]
shape = "tank"
min = [0.0, 0.0]
max = [0.4, 0.3]
walls = ["x-", "x+", "y-", "y+"]
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [0.4, 0.3]
fluid = "water"
"#;

fn fluid_temperatures<const D: usize>(model: &Model<D>) -> Vec<f64> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (t, kind) = (f.scalar(c.t), f.ints(c.kind));
    (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| t[i])
        .collect()
}

fn spread(t: &[f64]) -> f64 {
    let mean = t.iter().sum::<f64>() / t.len() as f64;
    (t.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / t.len() as f64).sqrt()
}

/// Sets every fluid particle's temperature from its position.
fn set_temperature<const D: usize>(model: &mut Model<D>, t: impl Fn(&[f64; D]) -> f64) {
    let c = model.particles.core;
    let x = model.particles.fields.vector::<D>(c.x).to_vec();
    let kind = model.particles.fields.ints(c.kind).to_vec();
    let temperature = model.particles.fields.scalar_mut(c.t);
    for i in 0..x.len() {
        if kind[i] == Kind::FLUID {
            temperature[i] = t(&x[i]);
        }
    }
}

#[test]
fn adiabatic_walls_keep_the_fluids_thermal_energy_to_rounding() {
    let mut model = setup::<2>(&inline(BOX).unwrap()).model;
    set_temperature(&mut model, |x| {
        300.0 + 10.0 * (2.0 * PI * x[0] / 0.4).sin() * (PI * x[1] / 0.3).cos() + 5.0 * x[1]
    });
    let before = spread(&fluid_temperatures(&model));
    let mut sim = Simulation::new(model, Cpu::default());
    let energy0 = sim.backend.summary(&sim.model).thermal_energy;
    for _ in 0..200 {
        sim.step().unwrap();
    }
    let energy = sim.backend.summary(&sim.model).thermal_energy;
    let drift = (energy / energy0 - 1.0).abs();
    let after = spread(&fluid_temperatures(&sim.model));
    let (limit, _) = sim.last.as_ref().unwrap().limits.limiting();
    eprintln!(
        "t {:.3} s ({} steps, limit {limit}): thermal energy drift {drift:.2e}, spread {before:.4} -> {after:.4} K",
        sim.time, sim.step
    );
    assert!(drift < 1e-12, "sum m cp T drifted by {drift:e}");
    assert!(after < 0.9 * before, "conduction evened nothing out");
    assert_eq!(limit, "thermal");
}

/// The slab at 25 particles across, narrowed to the least period.
fn slab(edits: &[(&str, &str)]) -> Model<2> {
    let mut all = vec![
        ("dp = 0.02", "dp = 0.04"),
        ("max = [1.1, 0.24]", "max = [1.1, 0.44]"),
    ];
    all.extend_from_slice(edits);
    let mut case = shipped_with("conduction_slab", &all);
    case.source = case
        .source
        .replace("max = [1.0, 0.24]", "max = [1.0, 0.44]");
    let case = lahar_sim::case::Case::parse(&case.path, case.source).unwrap();
    setup::<2>(&case).model
}

#[test]
fn the_slabs_steady_line_stays_put_and_each_plate_carries_k_dt_over_l() {
    let mut model = slab(&[]);
    set_temperature(&mut model, |x| 1.0 - x[0]);
    let mut sim = Simulation::new(model, Cpu::default());
    sim.step().unwrap();
    let m = &sim.model;
    let heat = m.particles.heat.unwrap();
    let c = m.particles.core;
    let (rate, kind) = (
        m.particles.fields.scalar(heat.rate),
        m.particles.fields.ints(c.kind),
    );
    // The transient's rates are of order kappa dT / L^2 = 0.01 K/s.
    let worst = (0..rate.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| rate[i].abs())
        .fold(0.0, f64::max);
    let flows = sim.backend.wall_heat(m);
    let span = m.space.max[1] - m.space.min[1];
    let reference = 0.01 * span;
    eprintln!(
        "largest |dT/dt| {worst:.2e} K/s; heat through {:?}: {flows:?} W/m against ±{reference:e}",
        m.heat_walls.iter().map(|w| &w.name).collect::<Vec<_>>()
    );
    assert!(worst < 1e-8, "the steady line moved: {worst:e} K/s");
    let through = |name: &str| flows[m.heat_walls.iter().position(|w| w.name == name).unwrap()];
    assert_eq!(flows.len(), 2);
    assert!(
        (through("geometry0_x-") / reference - 1.0).abs() < 1e-9,
        "{flows:?}"
    );
    assert!(
        (through("geometry0_x+") / reference + 1.0).abs() < 1e-9,
        "{flows:?}"
    );
    // The case's `[heat.nusselt]` reference is that conduction: Nu = +1 and -1.
    for (q, w) in flows.iter().zip(&m.heat_walls) {
        let nu = q / w.reference.expect("a tank face with a Nusselt reference");
        assert!((nu.abs() - 1.0).abs() < 1e-9, "{}: Nu {nu}", w.name);
    }
}

/// The power a heat-flux floor of `q` gives still water in the box, after 100 steps, and the
/// energy the water gained, against `q` times the floor's width and the time; `sides` are
/// the box's side walls (adiabatic) or none (periodic along the floor).
fn heat_flux_floor(sides: bool) -> (f64, f64) {
    let q = 500.0;
    let walls = if sides {
        r#"walls = ["x-", "x+", "y-", "y+"]"#
    } else {
        "walls = [\"y-\", \"y+\"]"
    };
    let mut source = BOX.replace(
        r#"walls = ["x-", "x+", "y-", "y+"]"#,
        &format!(
            "{walls}\n[geometry.thermal]\n\"y-\" = {{ condition = \"heat_flux\", flux = {q} }}"
        ),
    );
    if !sides {
        source = source.replace(
            "[particles]",
            "[domain]\nmin = [0.0, -0.1]\nmax = [0.4, 0.4]\nperiodic = [\"x\"]\n[particles]",
        );
    }
    let model = setup::<2>(&inline(&source).unwrap()).model;
    let mut sim = Simulation::new(model, Cpu::default());
    let energy0 = sim.backend.summary(&sim.model).thermal_energy;
    for _ in 0..100 {
        sim.step().unwrap();
    }
    let gained = sim.backend.summary(&sim.model).thermal_energy - energy0;
    let flows = sim.backend.wall_heat(&sim.model);
    let expected = q * 0.4;
    eprintln!(
        "sides {sides}: {} W/m into the fluid against q width {expected}; energy gained {gained:.6e} J/m against {:.6e}",
        flows[0],
        expected * sim.time
    );
    (flows[0] / expected, gained / (expected * sim.time))
}

/// A heat-flux floor gives the fluid its flux: exactly where it is periodic along it, and
/// with adiabatic side walls too (their corners take the floor's condition).
#[test]
fn a_heat_flux_wall_gives_the_fluid_its_flux() {
    for sides in [false, true] {
        let (power, energy) = heat_flux_floor(sides);
        assert!((power - 1.0).abs() < 1e-3, "sides {sides}: power {power}");
        assert!(
            (energy - 1.0).abs() < 1e-3,
            "sides {sides}: energy {energy}"
        );
    }
}

#[test]
fn the_slab_follows_the_series_solution() {
    use slab_series::series;
    let mut sim = Simulation::new(slab(&[]), Cpu::default());
    for tau in [0.01, 0.05] {
        sim.stop_at = tau * 100.0;
        while sim.time < sim.stop_at * (1.0 - 1e-12) {
            sim.step().unwrap();
        }
        let c = sim.model.particles.core;
        let f = &sim.model.particles.fields;
        let (x, t, kind) = (f.vector::<2>(c.x), f.scalar(c.t), f.ints(c.kind));
        let fluid: Vec<usize> = (0..f.len()).filter(|&i| kind[i] == Kind::FLUID).collect();
        let l2 = (fluid
            .iter()
            .map(|&i| (t[i] - series(x[i][0], tau)).powi(2))
            .sum::<f64>()
            / fluid.len() as f64)
            .sqrt();
        eprintln!("kappa t / L^2 = {tau}: L2 {l2:.3e} of the jump (25 across)");
        assert!(l2 < 0.02, "tau {tau}: L2 {l2}");
    }
}

/// The series solution of the shipped slab (plates 1 and 0, fluid at 0.5, L = 1): the line
/// `1 - x` and the even modes `-2 / (n pi) sin(n pi x) exp(-n^2 pi^2 tau)`.
mod slab_series {
    use std::f64::consts::PI;
    pub fn series(x: f64, tau: f64) -> f64 {
        1.0 - x
            + (1..=200)
                .map(|m| {
                    let npi = 2.0 * m as f64 * PI;
                    -2.0 / npi * (npi * x).sin() * (-npi * npi * tau).exp()
                })
                .sum::<f64>()
    }
}

/// The slab's hot plate as `plate`, run `steps` steps: the model, and the time at the start
/// of the last step.
fn slab_with_hot_plate(plate: &str, steps: usize) -> (Model<2>, f64) {
    let model = slab(&[(
        r#""x-" = { condition = "isothermal", temperature = 1.0 }"#,
        &format!(r#""x-" = {plate}"#),
    )]);
    let mut sim = Simulation::new(model, Cpu::default());
    for _ in 0..steps {
        sim.step().unwrap();
    }
    let last_start = sim.time - sim.last.as_ref().unwrap().dt;
    (sim.model, last_start)
}

#[test]
fn a_plate_following_a_table_holds_its_value_at_each_step_and_a_flat_table_is_the_constant() {
    let (constant, _) =
        slab_with_hot_plate(r#"{ condition = "isothermal", temperature = 1.0 }"#, 30);
    let (flat, _) = slab_with_hot_plate(
        r#"{ condition = "isothermal", temperature = { time = [0.0, 5.0], value = [1.0, 1.0] } }"#,
        30,
    );
    assert_eq!(
        fluid_temperatures(&constant),
        fluid_temperatures(&flat),
        "a table that holds 1 K must be the plate at 1 K, bit for bit"
    );
    // A ramp from 0.5 to 1.5 K over 2 s: the plate's particles hold the table's value at the
    // last step's start, and the fluid beside the plate warms as the plate does.
    let ramp =
        r#"{ condition = "isothermal", temperature = { time = [0.0, 2.0], value = [0.5, 1.5] } }"#;
    let hot_side = |m: &Model<2>| {
        let c = m.particles.core;
        let f = &m.particles.fields;
        let (x, t, kind) = (f.vector::<2>(c.x), f.scalar(c.t), f.ints(c.kind));
        (0..f.len())
            .filter(|&i| kind[i] == Kind::FLUID && x[i][0] < 0.1)
            .map(|i| t[i])
            .sum::<f64>()
    };
    let mut warmth = Vec::new();
    for steps in [10, 40] {
        let (m, start) = slab_with_hot_plate(ramp, steps);
        let expected = 0.5 + start / 2.0;
        let heat = m.particles.heat.unwrap();
        let f = &m.particles.fields;
        let (t, schedule) = (f.scalar(m.particles.core.t), f.ints(heat.schedule));
        let plate: Vec<f64> = (0..f.len())
            .filter(|&i| schedule[i] == 1)
            .map(|i| t[i])
            .collect();
        assert!(plate.len() > 10, "{} plate particles", plate.len());
        for tw in plate {
            assert!(
                (tw - expected).abs() < 1e-12,
                "plate at {tw}, table {expected}"
            );
        }
        warmth.push((expected, hot_side(&m)));
    }
    assert!(
        warmth[1].0 > warmth[0].0 && warmth[1].1 > warmth[0].1,
        "{warmth:?}"
    );
}
