//! Non-Newtonian rheology in the solver: the velocity gradient and shear rate of the
//! viscosity pass and the temperature laws of the materials table.

use crate::common::*;
use lahar_physics::interaction::gradient::shear_rate_of;
use lahar_physics::matrix::M3;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::materials::Parameter;
use lahar_sim::particles::Kind;
use lahar_sim::passes::viscosity::velocity_gradient_of;

/// Prescribes `v = A x` on every particle of a still-water tank and compares the corrected
/// gradient of the particles whose kernel support lies inside the fluid with `A`.
fn linear_field_gradient<const D: usize>(name: &str, a: [[f64; D]; D]) {
    let mut model = setup::<D>(&shipped(name)).model;
    let mut cpu = Cpu::default();
    cpu.update_neighbours(&mut model);
    let c = model.particles.core;
    let h = model.h();
    let x = model.particles.fields.vector::<D>(c.x).to_vec();
    let kind = model.particles.fields.ints(c.kind).to_vec();
    let v = model.particles.fields.vector_mut::<D>(c.v);
    for (vi, xi) in v.iter_mut().zip(&x) {
        *vi = std::array::from_fn(|i| (0..D).map(|j| a[i][j] * xi[j]).sum());
    }
    // Both tanks hold 0.5 m of water, from the tank's inner faces: half a cell beyond the
    // outermost fluid particles.
    let dp = model.dp;
    let fluid = || (0..x.len()).filter(|&i| kind[i] == Kind::FLUID);
    let lo: [f64; D] =
        std::array::from_fn(|k| fluid().map(|i| x[i][k]).fold(f64::INFINITY, f64::min) - 0.5 * dp);
    let hi: [f64; D] = std::array::from_fn(|k| {
        fluid().map(|i| x[i][k]).fold(f64::NEG_INFINITY, f64::max) + 0.5 * dp
    });
    let inside = |p: &[f64; D]| {
        (0..D - 1).all(|k| p[k] > lo[k] + 2.0 * h && p[k] < hi[k] - 2.0 * h)
            && p[D - 1] > lo[D - 1] + 2.0 * h
            && p[D - 1] < 0.5 - 2.0 * h
    };
    let mut checked = 0;
    for i in (0..x.len()).filter(|&i| kind[i] == Kind::FLUID && inside(&x[i])) {
        let g = velocity_gradient_of(&model, &cpu.neighbours, i).to::<D>();
        for r in 0..D {
            for s in 0..D {
                assert!(
                    (g[r][s] - a[r][s]).abs() < 1e-9,
                    "{name}: particle at {:?}: grad v[{r}][{s}] = {} instead of {}",
                    x[i],
                    g[r][s],
                    a[r][s]
                );
            }
        }
        checked += 1;
    }
    assert!(checked > 50, "{name}: only {checked} bulk particles");
}

#[test]
fn the_velocity_gradient_of_a_linear_field_is_exact_in_the_bulk() {
    linear_field_gradient::<2>("hydrostatic_2d", [[0.3, -1.2], [0.7, 0.05]]);
    linear_field_gradient::<3>(
        "hydrostatic_3d",
        [[0.3, -1.2, 0.4], [0.7, 0.05, -0.9], [0.2, 1.1, -0.35]],
    );
}

#[test]
fn the_shear_rate_of_simple_shear_and_of_a_rotation() {
    // v_x = 2 z: shear rate 2. A rigid rotation deforms nothing.
    assert!((shear_rate_of(&M3::of(&[[0.0, 2.0], [0.0, 0.0]]), 2) - 2.0).abs() < 1e-15);
    assert_eq!(shear_rate_of(&M3::of(&[[0.0, -1.5], [1.5, 0.0]]), 2), 0.0);
    // Uniaxial extension diag(1, -1/2, -1/2): D:D / 2 = (4 + 1 + 1) / 2 = 3.
    let e = shear_rate_of(
        &M3::of(&[[1.0, 0.0, 0.0], [0.0, -0.5, 0.0], [0.0, 0.0, -0.5]]),
        3,
    );
    assert!((e - 3f64.sqrt()).abs() < 1e-15);
}

#[test]
fn the_viscosity_pass_gives_each_particle_its_bingham_viscosity() {
    // Simple shear v_x = G (z - 1/2) through the gap: away from the plates every particle has
    // shear rate |G| and viscosity K + tau0 / |G| (bi-viscosity, below the cap).
    let case = shipped("poiseuille_bingham_2d");
    let mut model = setup::<2>(&case).model;
    let mut cpu = Cpu::default();
    cpu.update_neighbours(&mut model);
    let c = model.particles.core;
    let g = 0.04;
    let x = model.particles.fields.vector::<2>(c.x).to_vec();
    for (v, p) in model
        .particles
        .fields
        .vector_mut::<2>(c.v)
        .iter_mut()
        .zip(&x)
    {
        *v = [g * (p[1] - 0.5), 0.0];
    }
    cpu.evaluate(&mut model);
    let f = &model.particles.fields;
    let gd = f.scalar(
        model
            .particles
            .shear_rate
            .expect("a Bingham fluid registers shear_rate"),
    );
    let (mu, kind) = (f.scalar(c.mu), f.ints(c.kind));
    let h = model.h();
    let expected = 0.1 + 0.01 / g;
    let mut checked = 0;
    for i in (0..x.len()).filter(|&i| kind[i] == Kind::FLUID) {
        if x[i][1] > 2.0 * h && x[i][1] < 1.0 - 2.0 * h {
            assert!(
                (gd[i] - g).abs() < 1e-12,
                "shear rate {} at {:?}",
                gd[i],
                x[i]
            );
            assert!(
                (mu[i] - expected).abs() < 1e-9,
                "viscosity {} at {:?}",
                mu[i],
                x[i]
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked}");
}

#[test]
fn temperature_laws_of_the_materials_table() {
    let table = Parameter::Table {
        temperature: vec![300.0, 400.0, 500.0],
        value: vec![10.0, 4.0, 1.0],
    };
    assert_eq!(table.at(250.0), 10.0);
    assert_eq!(table.at(350.0), 7.0);
    assert_eq!(table.at(400.0), 4.0);
    assert_eq!(table.at(450.0), 2.5);
    assert_eq!(table.at(900.0), 1.0);
    // Kinematic to dynamic viscosity scales every law by rho0.
    let vft = Parameter::Vft {
        a: -4.55,
        b: 4703.0,
        c: 591.0,
    };
    let t = 1400.0;
    assert!((vft.scaled(2350.0).at(t) / vft.at(t) - 2350.0).abs() < 1e-9);
    let exp = Parameter::Exponential {
        value: 1.0e-3,
        b: -0.1,
        reference: 0.0,
    };
    assert!((exp.scaled(2.0).at(100.0) - 2.0e-3 * 10f64.exp()).abs() < 1e-12);
    assert_eq!(table.scaled(2.0).at(450.0), 5.0);
}

#[test]
fn a_temperature_dependent_newtonian_viscosity_follows_each_particle_temperature() {
    let case = shipped_with(
        "hydrostatic_2d",
        &[(
            "kinematic_viscosity = 1.0e-6",
            "kinematic_viscosity = { law = \"exponential\", value = 1.0e-6, b = 0.02, reference_temperature = 293.15 }\ntemperature = 343.15",
        )],
    );
    let mut model = setup::<2>(&case).model;
    let mut cpu = Cpu::default();
    cpu.update_neighbours(&mut model);
    cpu.evaluate(&mut model);
    let c = model.particles.core;
    let f = &model.particles.fields;
    let expected = 1.0e-3 * (-0.02f64 * 50.0).exp();
    for i in (0..f.len()).filter(|&i| f.ints(c.kind)[i] == Kind::FLUID) {
        assert_eq!(f.scalar(c.t)[i], 343.15);
        assert!((f.scalar(c.mu)[i] / expected - 1.0).abs() < 1e-12);
    }
    assert!(
        model.particles.shear_rate.is_none(),
        "a Newtonian fluid needs no shear rate"
    );
}
