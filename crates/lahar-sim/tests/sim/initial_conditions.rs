//! Initial temperature, velocity and pressure from expressions of the coordinates (`case/initial.rs`):
//! every fluid particle takes the expression's value at its own position, walls take none of
//! it, and what is sized from the temperature (the Boussinesq reference, the fluid's nominal
//! temperature) reads the span the expression gives.

use crate::common::*;
use lahar_sim::particles::Kind;
use std::f64::consts::PI;

const CELL: &str = r#"
dimension = 2
[particles]
dp = 0.05
h_factor = 1.5
[[fluid]]
name = "air"
rho0 = 1.0
kinematic_viscosity = 7.1e-4
thermal_diffusivity = 1.0e-3
specific_heat = 1.0
expansion = 1.0e-4
temperature = "1 - y + 0.01 * cos(PI * x) * sin(PI * y)"
velocity = ["-0.001 * sin(PI * x) * cos(PI * y)", "0.001 * cos(PI * x) * sin(PI * y)"]
[sound_speed]
velocity = 0.005
[forces]
gravity = [0.0, -9.81]
[time]
end = 1.0
[[geometry]]
shape = "tank"
min = [0.0, 0.0]
max = [1.0, 1.0]
walls = ["x-", "x+", "y-", "y+"]
[geometry.thermal]
"y-" = { condition = "isothermal", temperature = 1.0 }
"y+" = { condition = "isothermal", temperature = 0.0 }
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [1.0, 1.0]
fluid = "air"
"#;

#[test]
fn each_fluid_particle_starts_at_its_expressions_value() {
    let setup = setup::<2>(&inline(CELL).unwrap());
    let m = &setup.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, t, v, kind) = (
        f.vector::<2>(c.x),
        f.scalar(c.t),
        f.vector::<2>(c.v),
        f.ints(c.kind),
    );
    let mut fluid = 0;
    let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for i in 0..f.len() {
        let [px, py] = x[i];
        if kind[i] == Kind::FLUID {
            fluid += 1;
            let expected = 1.0 - py + 0.01 * (PI * px).cos() * (PI * py).sin();
            assert!((t[i] - expected).abs() < 1e-14, "T {} at {:?}", t[i], x[i]);
            let u = -0.001 * (PI * px).sin() * (PI * py).cos();
            let w = 0.001 * (PI * px).cos() * (PI * py).sin();
            assert!((v[i][0] - u).abs() < 1e-16 && (v[i][1] - w).abs() < 1e-16);
            lo = lo.min(t[i]);
            hi = hi.max(t[i]);
            sum += t[i];
        } else {
            assert_eq!(v[i], [0.0, 0.0], "a wall particle moves at {:?}", x[i]);
        }
    }
    assert_eq!(fluid, 400);
    let mean = sum / fluid as f64;
    assert!((m.fluids[0].temperature - mean).abs() < 1e-12);
    // The reference sits midway between the walls' 0 and 1 and the fluid's span inside them.
    let reference = setup
        .defaults
        .iter()
        .find(|(k, _)| k == "heat.reference_temperature")
        .map(|(_, v)| v.parse::<f64>().unwrap())
        .unwrap();
    assert!(lo > 0.0 && hi < 1.0);
    assert!((reference - 0.5).abs() < 1e-12, "reference {reference}");
}

#[test]
fn a_constant_initial_velocity_sets_the_automatic_sound_speed() {
    let case = inline(
        &CELL
            .replace("[sound_speed]\nvelocity = 0.005\n", "")
            .replace("gravity = [0.0, -9.81]", "gravity = [0.0, 0.0]")
            .replace("expansion = 1.0e-4\n", "")
            .replace(
                r#"velocity = ["-0.001 * sin(PI * x) * cos(PI * y)", "0.001 * cos(PI * x) * sin(PI * y)"]"#,
                "velocity = [0.3, \"0.4\"]",
            ),
    )
    .unwrap();
    let m = setup::<2>(&case).model;
    // U = |(0.3, 0.4)| = 0.5 m/s, and c0 = 10 U where that term dominates.
    assert!(
        (m.fluids[0].c0 - 5.0).abs() < 1e-12,
        "c0 {}",
        m.fluids[0].c0
    );
}

/// A fluid's `pressure` adds to its hydrostatic pressure, and its particles start at the
/// density the equation of state gives the sum; the walls keep their rest density.
#[test]
fn an_initial_pressure_sets_the_density_above_the_hydrostatic() {
    let tank = |pressure: &str| {
        format!(
            r#"
dimension = 2
[particles]
dp = 0.05
[[fluid]]
name = "water"
rho0 = 1000.0
c0 = 10.0
kinematic_viscosity = 1.0e-6
{pressure}
[forces]
gravity = [0.0, -9.81]
[time]
end = 1.0
[[geometry]]
shape = "tank"
min = [0.0, 0.0]
max = [1.0, 1.0]
walls = ["x-", "x+", "y-", "y+"]
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [1.0, 0.5]
fluid = "water"
"#
        )
    };
    let plain = setup::<2>(&inline(&tank("")).unwrap());
    let pressed = setup::<2>(&inline(&tank("pressure = \"100 + 50 * x\"")).unwrap());
    let (m0, m1) = (&plain.model, &pressed.model);
    let c = m1.particles.core;
    let (f0, f1) = (&m0.particles.fields, &m1.particles.fields);
    let (x, kind) = (f1.vector::<2>(c.x), f1.ints(c.kind));
    let b = 1000.0 * 10.0 * 10.0 / 7.0;
    let mut fluid = 0;
    for i in 0..f1.len() {
        let (rho0, rho1) = (f0.scalar(c.rho)[i], f1.scalar(c.rho)[i]);
        if kind[i] != Kind::FLUID {
            assert_eq!(rho1, 1000.0, "a wall particle at {:?}", x[i]);
            continue;
        }
        fluid += 1;
        let hydrostatic = b * ((rho0 / 1000.0).powi(7) - 1.0);
        let expected = 1000.0 * ((hydrostatic + 100.0 + 50.0 * x[i][0]) / b + 1.0).powf(1.0 / 7.0);
        assert!(
            (rho1 / expected - 1.0).abs() < 1e-12,
            "{rho1} against {expected} at {:?}",
            x[i]
        );
        assert!(rho1 > rho0);
    }
    assert_eq!(fluid, 200);
}
