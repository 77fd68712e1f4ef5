//! The rest-density form of thermal expansion (`[heat] expansion = "rest_density"`): a fluid
//! at a uniform temperature must behave exactly as a fluid of its rest density, walls and
//! all; where the temperature varies, its first buoyancy must be Boussinesq's to first order
//! in `alpha dT`.

use crate::common::*;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::Case;
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;

/// `alpha` of the warm column and of the shipped cavity, and the temperature above `T_ref` of
/// the warm column: its rest density is `1000 (1 - 0.05 2) = 900`.
const ALPHA: f64 = 0.05;
const WARMER: f64 = 2.0;

/// The 2-D dam break at dp 0.02 with a conducting water of given `rho0`, `c0` and the lines
/// `extra` in its `[[fluid]]` table.
fn dam_break(rho0: f64, c0: f64, extra: &str) -> String {
    shipped_with(
        "dam_break_2d",
        &[
            ("dp = 0.01", "dp = 0.02"),
            (
                "rho0 = 1000.0\nkinematic_viscosity = 1.0e-6",
                &format!(
                    "rho0 = {rho0}\nc0 = {c0}\nviscosity = 1.0e-3\nspecific_heat = 4180.0\nconductivity = 0.6\n{extra}"
                ),
            ),
        ],
    )
    .source
}

#[test]
fn a_warm_fluid_behaves_as_a_fluid_of_its_rest_density() {
    let path = repo_root().join("cases/dam_break_2d.toml");
    let warm = dam_break(
        1000.0,
        40.0,
        &format!("expansion = {ALPHA}\ntemperature = {}", 300.0 + WARMER),
    ) + "\n[heat]\nexpansion = \"rest_density\"\nreference_temperature = 300.0\n";
    let rest = 1000.0 * (1.0 - ALPHA * WARMER);
    // The same stiffness B = rho0 c0^2 / gamma at the rest density.
    let light = dam_break(
        rest,
        40.0 * (1000.0 / rest).sqrt(),
        &format!("temperature = {}", 300.0 + WARMER),
    );
    let warm = setup::<2>(&Case::parse(&path, warm).unwrap()).model;
    let mut light = setup::<2>(&Case::parse(&path, light).unwrap()).model;
    assert!(warm.several_rest_densities() && !light.several_rest_densities());
    // The hydrostatic start follows the reference rho0 g under expansion: start both alike.
    let c = light.particles.core;
    let start = warm.particles.fields.scalar(c.rho).to_vec();
    light
        .particles
        .fields
        .scalar_mut(c.rho)
        .copy_from_slice(&start);
    let first = fluid_state(&light);
    let mut runs = [
        Simulation::new(warm, Cpu::default()),
        Simulation::new(light, Cpu::default()),
    ];
    for sim in &mut runs {
        for _ in 0..200 {
            sim.step().unwrap();
        }
    }
    assert!((runs[0].time / runs[1].time - 1.0).abs() < 1e-12);
    let (a, b) = (fluid_state(&runs[0].model), fluid_state(&runs[1].model));
    assert_eq!(a.len(), b.len());
    let dp = runs[0].model.dp;
    let (mut dx, mut drho, mut moved) = (0.0f64, 0.0f64, 0.0f64);
    for ((p, q), s) in a.iter().zip(&b).zip(&first) {
        assert_eq!(p.0, q.0);
        dx = dx.max((p.1[0] - q.1[0]).hypot(p.1[1] - q.1[1]) / dp);
        drho = drho.max((p.2 - q.2).abs() / rest);
        moved = moved.max((p.1[0] - s.1[0]).hypot(p.1[1] - s.1[1]) / dp);
    }
    eprintln!(
        "after 200 steps ({:.4} s): max |dx| {dx:.2e} dp, max |drho| {drho:.2e} rho0(T), the column moved up to {moved:.2} dp",
        runs[0].time
    );
    assert!(moved > 0.5, "the column hardly moved: {moved} dp");
    // Walls' masses m_w (900 / 1000) and rest densities 1000 (1 - 0.05 2) round differently
    // from 900 dp^2: nothing else.
    assert!(dx < 1e-9 && drho < 1e-12, "dx {dx:e} dp, drho {drho:e}");
}

/// The shipped rest-density cavity with its fluid's temperature `temperature` (an expression)
/// and the form `form`.
fn cavity(temperature: &str, form: &str) -> Model<2> {
    let case = shipped_with(
        "de_vahl_davis_rest_density",
        &[
            (
                "temperature = 0.5",
                &format!("temperature = \"{temperature}\""),
            ),
            (
                "expansion = \"rest_density\"",
                &format!("expansion = \"{form}\""),
            ),
        ],
    );
    setup::<2>(&case).model
}

/// Each fluid particle's position, temperature and acceleration after one force evaluation.
fn accelerations(model: Model<2>) -> Vec<([f64; 2], f64, [f64; 2])> {
    let mut sim = Simulation::new(model, Cpu::default());
    sim.backend.update_neighbours(&mut sim.model);
    sim.backend.evaluate(&mut sim.model);
    let (c, f) = (sim.model.particles.core, &sim.model.particles.fields);
    (0..f.len())
        .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
        .map(|i| {
            (
                f.vector::<2>(c.x)[i],
                f.scalar(c.t)[i],
                f.vector::<2>(c.a)[i],
            )
        })
        .collect()
}

/// At the first evaluation the pressure is the hydrostatic `rho0 g depth` everywhere, so that
/// what a temperature field adds to a particle's acceleration is the pressure gradient's
/// share of its lighter (or heavier) rest density: `(a_even + g) (rho0 / rho0(T) - 1)`, with
/// `a_even` the acceleration of the same cavity at a uniform `T_ref`. To first order in
/// `alpha dT` and in `a_even / g` that is Boussinesq's `-alpha (T - T_ref) g`. (Within 2h of
/// the floor and the lid the first layers feel about half of it at this first instant: the
/// Adami wall extrapolates its pressure with each neighbour's own density, the hydrostatic
/// of the warm fluid, where the fluid above still carries `rho0 g depth`.)
#[test]
fn a_temperature_field_gives_the_boussinesq_buoyancy_to_first_order() {
    let profile = "0.5 + 0.5 * cos(PI * x) * cos(PI * y)";
    let warm = accelerations(cavity(profile, "rest_density"));
    let even = accelerations(cavity("0.5", "rest_density"));
    let boussinesq = accelerations(cavity(profile, "boussinesq"));
    let g = 0.0142;
    let (mut off_exact, mut off_first, mut off_boussinesq, mut largest) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut first_order: f64 = 0.0;
    for ((w, e), b) in warm.iter().zip(&even).zip(&boussinesq) {
        let expected = ALPHA * (w.1 - 0.5) * g;
        largest = largest.max(expected.abs());
        let rest = 1.0 - ALPHA * (w.1 - 0.5);
        let exact = (e.2[1] + g) * (1.0 / rest - 1.0);
        let buoyant = [w.2[0] - e.2[0], w.2[1] - e.2[1]];
        off_boussinesq = off_boussinesq.max(b.2[0].abs().max((b.2[1] - expected).abs()));
        if w.0.iter().all(|&x| (0.1..=0.9).contains(&x)) {
            off_exact = off_exact.max(buoyant[0].abs().max((buoyant[1] - exact).abs()));
            off_first = off_first.max((buoyant[1] - expected).abs());
            first_order = first_order.max((ALPHA * (w.1 - 0.5)).abs() + (e.2[1] / g).abs());
        }
    }
    eprintln!(
        "largest buoyancy {largest:.3e} m/s^2: the rest-density form off (a_even + g) (rho0 / rho0(T) - 1) by {off_exact:.2e} and off Boussinesq by {off_first:.3e} = {:.2} % of it (alpha dT + |a_even| / g up to {:.2} %) away from the walls; the Boussinesq form off it by {off_boussinesq:.1e}",
        100.0 * off_first / largest,
        100.0 * first_order
    );
    assert!(off_boussinesq < 1e-12 * g);
    // Measured 0.73 %: the masses, rest densities times the lattice volume, vary with the
    // temperature, and the pressure term's `P_a m_b / rho_a^2` leaves the second-order part
    // of that.
    assert!(off_exact < 0.02 * largest);
    assert!(off_first < 1.2 * first_order * largest);
}
