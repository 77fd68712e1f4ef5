//! CPU/GPU parity of heat conduction on lavapipe: the slab's isothermal plates, a heat-flux
//! plate, the thermal dt limit, the thermal energy and the heat through each plate, after
//! the same steps on both backends.
#![cfg(feature = "wgpu")]

use lahar_gpu::parity;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::fields::RealId;
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;

use crate::common::{lavapipe, shipped, shipped_at};

/// The shipped slab at 25 particles across, its period the least the search allows, with
/// `plate` as its `x+` face's condition.
fn slab(plate: &str) -> Case {
    let base = shipped("conduction_slab");
    let source = base
        .source
        .replace("dp = 0.02", "dp = 0.04")
        .replace("0.24]", "0.44]")
        .replace(
            r#""x+" = { condition = "isothermal", temperature = 0.0 }"#,
            &format!(r#""x+" = {plate}"#),
        );
    Case::parse(&base.path, source).unwrap()
}

/// The fluid particles' `(id, value of field)`, by id.
fn by_id(model: &Model<2>, field: RealId) -> Vec<(u32, f64)> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (id, t, kind) = (f.ints(c.id), f.scalar(field), f.ints(c.kind));
    let mut out: Vec<(u32, f64)> = (0..f.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| (id[i], t[i]))
        .collect();
    out.sort_by_key(|p| p.0);
    out
}

fn parity(case: &Case) {
    let model = case::build::<2>(case).unwrap().model;
    let mut cpu = Simulation::new(model.clone(), Cpu::default());
    let mut gpu = Simulation::new(model, lavapipe());
    for _ in 0..60 {
        cpu.step().unwrap();
        gpu.step().unwrap();
    }
    gpu.backend.sync_host(&mut gpu.model);
    let t = cpu.model.particles.core.t;
    let worst = by_id(&cpu.model, t)
        .iter()
        .zip(by_id(&gpu.model, t))
        .map(|(c, g)| {
            assert_eq!(c.0, g.0);
            (c.1 - g.1).abs()
        })
        .fold(0.0f64, f64::max);
    let (name_cpu, dt_cpu) = cpu.last.as_ref().unwrap().limits.limiting();
    let (name_gpu, dt_gpu) = gpu.last.as_ref().unwrap().limits.limiting();
    let e_cpu = cpu.backend.summary(&cpu.model).thermal_energy;
    let e_gpu = gpu.backend.summary(&gpu.model).thermal_energy;
    let q_cpu = cpu.backend.wall_heat(&cpu.model);
    let q_gpu = gpu.backend.wall_heat(&gpu.model);
    eprintln!(
        "after 60 steps: max |dT| {worst:.2e} (dT 1), dt {:.6e} ({name_cpu}) vs {:.6e} ({name_gpu}), thermal energy {e_cpu:.9e} vs {e_gpu:.9e}, heat {q_cpu:?} vs {q_gpu:?}",
        dt_cpu.dt, dt_gpu.dt
    );
    // f32 carries a temperature difference of ~1 to 6e-8; 120 evaluations of sums over ~28
    // neighbours stay well within 1e-5.
    assert!(worst < 1e-5, "max |dT| {worst:e}");
    assert_eq!((name_cpu, name_gpu), ("thermal", "thermal"));
    assert!((dt_gpu.dt / dt_cpu.dt - 1.0).abs() < 1e-6);
    assert!((e_gpu / e_cpu - 1.0).abs() < 1e-6);
    for (c, g) in q_cpu.iter().zip(&q_gpu) {
        assert!((g - c).abs() < 1e-4 * c.abs().max(1e-3), "{c} vs {g}");
    }
}

#[test]
fn cpu_and_lavapipe_conduct_the_same_heat_through_isothermal_plates() {
    parity(&slab(r#"{ condition = "isothermal", temperature = 0.0 }"#));
}

#[test]
fn cpu_and_lavapipe_conduct_the_same_heat_from_a_heat_flux_plate() {
    parity(&slab(r#"{ condition = "heat_flux", flux = 0.02 }"#));
}

/// The isothermal slab in kelvin: the same differences of temperature over a level of 273 K,
/// held to the unit range's bars. The force pass reads each temperature from its f64 value
/// less an origin (`kernels::force::temperature_origin`): differenced from f32 copies, each
/// rounded to within 1.5e-5 K at 273 K, they were 1.7e-5 K off the CPU's after 60 steps and
/// the heat through a plate 1.2e-4 of it (measured on lavapipe); now 1.6e-7 and 3e-6.
#[test]
fn cpu_and_lavapipe_conduct_the_same_heat_in_kelvin() {
    let base = slab(r#"{ condition = "isothermal", temperature = 273.15 }"#);
    let source = base
        .source
        .replacen("temperature = 0.5\n", "temperature = 273.65\n", 1)
        .replacen("temperature = 1.0 }", "temperature = 274.15 }", 1);
    parity(&Case::parse(&base.path, source).unwrap());
}

#[test]
fn cpu_and_lavapipe_follow_the_same_plate_temperature_table() {
    parity(&slab(
        r#"{ condition = "isothermal", temperature = { time = [0.0, 1.0], value = [0.0, 0.5] } }"#,
    ));
}

/// The rest-density form of thermal expansion: the shipped cavity with a temperature field
/// that varies the rest density by 5 % and drives the flow from the first step, so that the
/// rest densities reach the equation of state, the walls (`wall_seen_by`), the density
/// diffusion and the instability check on both backends.
#[test]
fn cpu_and_lavapipe_agree_under_the_rest_density_form() {
    let base = shipped("de_vahl_davis_rest_density");
    let source = base.source.replacen(
        "\ntemperature = 0.5\n",
        "\ntemperature = \"0.5 + 0.5 * cos(PI * x) * cos(PI * y)\"\n",
        1,
    );
    let case = Case::parse(&base.path, source).unwrap();
    let d = parity::compare::<2>(&case, Box::new(lavapipe()), 100).unwrap();
    eprintln!("{d}");
    // The flow after 0.9 s is what is left of gravity against the hydrostatic pressure
    // gradient, 3e-3 of sqrt(g H), so f32 rounding of those terms weighs about 1 / (alpha dT)
    // times more in it than in the dam breaks the energy bar was measured on (lavapipe: 8.2e-5
    // of the kinetic energy, 1.1e-4 of the peak speed). A kinetic energy differs by at most
    // twice its velocities' relative difference: it is held to that.
    let failures: Vec<String> = d
        .failures()
        .into_iter()
        .filter(|f| !f.starts_with("kinetic energy"))
        .collect();
    assert!(failures.is_empty(), "{d}: {failures:?}");
    assert!(d.energy < 2.0 * parity::VELOCITY_BAR, "{d}");
}

/// The lava lamp's sealed box, its fluids cooled at once by 2 mK (the lava's rest density up
/// 1.2e-3, the oil's 2e-4): the device holds the box's volume scaled by the rest volume's
/// change as the host does (`lahar_physics::sealed::held_volume`), and that rule moves the
/// densities by far more than the backends differ. (With the device's rest densities taken
/// in f32 from T - T_ref in kelvin, the backends differed by 2.5e-5 here, with either rule.)
#[test]
fn cpu_and_lavapipe_hold_the_same_level_in_a_cooled_sealed_box() {
    let mut model = case::build::<2>(&shipped_at("lava_lamp_2d", 0.07))
        .unwrap()
        .model;
    let c = model.particles.core;
    let kind = model.particles.fields.ints(c.kind).to_vec();
    for (t, k) in model.particles.fields.scalar_mut(c.t).iter_mut().zip(&kind) {
        if *k == Kind::FLUID {
            *t -= 0.002;
        }
    }
    fn densities<B: Backend<2>>(model: Model<2>, backend: B) -> Vec<(u32, f64)> {
        let mut sim = Simulation::new(model, backend);
        for _ in 0..20 {
            sim.step().unwrap();
        }
        sim.backend.sync_host(&mut sim.model);
        by_id(&sim.model, sim.model.particles.core.rho)
    }
    let mut fixed = model.clone();
    fixed.physics.sealed.as_mut().unwrap().rest = None;
    let held = densities(model.clone(), Cpu::default());
    let device = densities(model, lavapipe());
    let fixed = densities(fixed, Cpu::default());
    let worst = |a: &[(u32, f64)], b: &[(u32, f64)]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| {
                assert_eq!(x.0, y.0);
                (x.1 / y.1 - 1.0).abs()
            })
            .fold(0.0f64, f64::max)
    };
    let (parity, rule) = (worst(&held, &device), worst(&held, &fixed));
    eprintln!(
        "after 20 steps: max |drho| / rho {parity:.2e} between the backends, {rule:.2e} between holding the volume scaled by the rest volume and holding it"
    );
    assert!(parity < parity::DENSITY_BAR, "{parity:e}");
    assert!(rule > 100.0 * parity::DENSITY_BAR, "{rule:e}");
}
