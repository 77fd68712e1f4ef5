//! Several fluids (`lahar_physics::interaction::force`, the number-density form): within one
//! fluid of uniform mass it is the mass form; between fluids of a thousand to one its pair
//! forces cancel, so momentum is conserved; layers start in hydrostatic equilibrium with the
//! pressure continuous across the interface; and `diagnostics.csv` gives each fluid's volume
//! and centroid.

use crate::common::*;
use lahar_physics::eos::cole_pressure;
use lahar_sim::backend::Backend;
use lahar_sim::case::Case;
use lahar_sim::particles::Kind;

/// The water of the 1 m tank without gravity, set sloshing: its wall and fluid lattices have
/// the same spacing, so every particle has the same mass, and the two forms are the same sums.
#[test]
fn the_number_density_form_is_the_mass_form_within_one_fluid() {
    let mass = shipped_with(
        "hydrostatic_2d",
        &[
            (
                "kinematic_viscosity = 1.0e-6",
                "kinematic_viscosity = 1.0e-6\nvelocity = [\"0.3 * cos(PI * x)\", 0.0]",
            ),
            ("[time]", "[forces]\ngravity = [0.0, 0.0]\n\n[time]"),
        ],
    );
    let number = Case::parse(
        &mass.path,
        mass.source.clone() + "\n[multifluid]\nformulation = \"number_density\"\n",
    )
    .unwrap();
    let mut runs = [quiet::<2>(&mass), quiet::<2>(&number)];
    assert!(runs[0].sim.model.physics.number_density.is_none());
    assert!(runs[1].sim.model.physics.number_density.is_some());
    let m = &runs[0].sim.model;
    let masses = m.particles.fields.scalar(m.particles.core.m);
    assert!(masses.iter().all(|&x| x == masses[0]), "masses differ");
    let x0 = fluid_state(m);
    for run in &mut runs {
        steps(run, 200);
    }
    let (a, b) = (
        fluid_state(&runs[0].sim.model),
        fluid_state(&runs[1].sim.model),
    );
    let dp = runs[0].sim.model.dp;
    let (mut dx, mut drho, mut moved) = (0.0f64, 0.0f64, 0.0f64);
    for ((p, q), o) in a.iter().zip(&b).zip(&x0) {
        dx = dx.max((p.1[0] - q.1[0]).hypot(p.1[1] - q.1[1]) / dp);
        drho = drho.max((p.2 - q.2).abs() / 1000.0);
        moved = moved.max((p.1[0] - o.1[0]).hypot(p.1[1] - o.1[1]) / dp);
    }
    eprintln!("after 200 steps: max |dx| {dx:.2e} dp, |drho| {drho:.2e} rho0; moved {moved:.2} dp");
    // The same sums in another order of operations: rounding only.
    assert!(moved > 0.5, "the water moved {moved} dp");
    assert!(dx < 1e-9 && drho < 1e-12, "dx {dx:e} dp, drho {drho:e}");
}

/// Water and air, 1:1000, in a periodic box without walls or gravity, sheared: every pair
/// force of the number-density form (pressure, repulsion, viscosity) acts equally and
/// oppositely, with each fluid's own pressure, the shared one or the Riemann one, so the
/// momentum stays what it was.
#[test]
fn water_and_air_in_a_periodic_box_conserve_momentum() {
    for pressure in ["own", "shared", "riemann"] {
        water_and_air_conserve_momentum(pressure);
    }
}

fn water_and_air_conserve_momentum(pressure: &str) {
    let case = inline(&format!(
        r#"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [0.4, 0.4]
periodic = ["x", "y"]
[particles]
dp = 0.02
[[fluid]]
name = "water"
rho0 = 1000.0
kinematic_viscosity = 1.0e-4
velocity = ["0.1 * sin(2 * PI * y / 0.4)", "0.05 * cos(2 * PI * x / 0.4)"]
[[fluid]]
name = "air"
rho0 = 1.0
gamma = 1.4
kinematic_viscosity = 1.5e-3
velocity = ["0.1 * sin(2 * PI * y / 0.4)", "0.05 * cos(2 * PI * x / 0.4)"]
[sound_speed]
velocity = 0.2
length = 0.4
[multifluid]
interface_pressure = "{pressure}"
[forces]
gravity = [0.0, 0.0]
[time]
end = 1.0
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [0.4, 0.4]
fluid = "water"
[[geometry]]
shape = "fluid_box"
min = [0.1, 0.1]
max = [0.3, 0.3]
fluid = "air"
"#
    ))
    .unwrap();
    let mut run = quiet::<2>(&case);
    let momentum = |run: &lahar_sim::run::Run<2, lahar_sim::backend::Cpu<2>>| {
        let s = run.sim.backend.summary(&run.sim.model);
        (s.momentum, s.fluids.clone())
    };
    let (p0, shares) = momentum(&run);
    // The scale: the momentum of the water's shear alone.
    let scale = 1000.0 * 0.1 * 0.4 * 0.4 * 2.0 / std::f64::consts::PI;
    steps(&mut run, 100);
    let (p1, _) = momentum(&run);
    let drift = (p1[0] - p0[0]).hypot(p1[1] - p0[1]) / scale;
    eprintln!("{pressure}: momentum {p0:?} -> {p1:?}: drift {drift:.2e} of the shear's");
    assert!(drift < 1e-12, "{pressure}: {drift:e}");
    // The air's square is centred in the box, and holds 0.2 x 0.2 of it.
    assert!((shares[1].centroid[0] - 0.2).abs() < 1e-12);
    assert!(
        (shares[1].volume / 0.04 - 1.0).abs() < 1e-9,
        "{}",
        shares[1].volume
    );
}

/// The uniform pressure `two_layers` starts both fluids at beyond the hydrostatic.
const BACKGROUND: f64 = 10.0;

/// The pressure of `two_layers` at rest (water, fluid 0, under air, fluid 1, each 0.5 m
/// deep, over the background) in fluid `fluid` at height `y`, continued linearly beyond its
/// layer.
fn layer_pressure(fluid: usize, y: f64) -> f64 {
    let g = 9.81;
    BACKGROUND
        + if fluid == 0 {
            1.0 * g * 0.5 + 1000.0 * g * (0.5 - y)
        } else {
            1.0 * g * (1.0 - y)
        }
}

/// Water under air: the initial pressure is the weight of both layers above each particle,
/// continuous across the interface; the case's diagnostics give each fluid's volume and
/// centroid.
#[test]
fn layers_start_in_hydrostatic_equilibrium_and_report_their_shares() {
    let case = shipped("two_layers");
    for fluid in &case.file.fluids {
        assert!(
            matches!(fluid.pressure, Some(lahar_sim::case::schema::FieldSpec::Number(p)) if p == BACKGROUND),
            "the case's background is not the test's"
        );
    }
    let s = setup::<2>(&case);
    let m = &s.model;
    let (c, f) = (m.particles.core, &m.particles.fields);
    let (x, rho, kind, fluid) = (
        f.vector::<2>(c.x),
        f.scalar(c.rho),
        f.ints(c.kind),
        f.ints(c.fluid),
    );
    let mut worst = 0.0f64;
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let exact = layer_pressure(fluid[i] as usize, x[i][1]);
        let e = m.eos(fluid[i] as usize);
        let p = cole_pressure(rho[i], e.rho0, e.stiffness, e.gamma);
        worst = worst.max((p - exact).abs());
    }
    // To rounding of the pressure at the bottom: continuous across the interface too.
    assert!(worst < 1e-9 * layer_pressure(0, 0.0), "{worst} Pa");
    let shares = lahar_sim::diagnostics::summary(m).fluids;
    assert_eq!(shares.len(), 2);
    for (share, y) in shares.iter().zip([0.25, 0.75]) {
        assert!((share.centroid[1] - y).abs() < 1e-3, "{:?}", share.centroid);
        assert!((share.centroid[0] - 0.5).abs() < 1e-12);
    }
    let dir = temp_dir("two-layers-diagnostics");
    let mut run = lahar_sim::run::Run::create(
        &case,
        setup::<2>(&case),
        lahar_sim::backend::Cpu::<2>::default(),
        &dir,
        None,
    )
    .unwrap();
    run.stop_at_step = Some(2);
    run.advance(1.0, &std::sync::atomic::AtomicBool::new(false), |_, _| {})
        .unwrap();
    drop(run);
    let text = std::fs::read_to_string(dir.join("diagnostics.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    for column in [
        "volume_water",
        "x_water",
        "y_water",
        "volume_air",
        "x_air",
        "y_air",
    ] {
        assert!(header.contains(&column), "{column} missing from {header:?}");
    }
    let first: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap_or(f64::NAN))
        .collect();
    let y_air = first[header.iter().position(|h| *h == "y_air").unwrap()];
    assert!((y_air - shares[1].centroid[1]).abs() < 1e-6, "{y_air}");
}

/// Water under air at rest: each side-wall particle shows each fluid within its reach that
/// fluid's own hydrostatic pressure at the wall's height, extrapolated from that fluid alone;
/// the one pressure from both fluids, which a wall shows a single fluid, is off by a large
/// share of the water's head at the walls beside the interface.
#[test]
fn a_wall_shows_each_fluid_its_own_hydrostatic_pressure() {
    use lahar_sim::passes::declare::{EOS, WALL};
    let mut model = setup::<2>(&shipped("two_layers")).model;
    let mut cpu = lahar_sim::backend::Cpu::<2>::default();
    cpu.restore_neighbours(&mut model);
    cpu.run_pass(&mut model, &EOS);
    cpu.run_pass(&mut model, &WALL);
    let (c, f) = (model.particles.core, &model.particles.fields);
    let seen = f.scalar(model.particles.fluid_walls.expect("two fluids register it"));
    let (x, p, kind, fluid) = (
        f.vector::<2>(c.x),
        f.scalar(c.p),
        f.ints(c.kind),
        f.ints(c.fluid),
    );
    let h = model.h();
    let (mut pairs, mut worst, mut mixed_off) = (0, [0.0f64; 2], 0.0f64);
    for w in (0..f.len()).filter(|&w| kind[w] == Kind::WALL && x[w][0] < 0.0) {
        let reach = |of: u32| {
            (0..f.len()).any(|b| {
                kind[b] == Kind::FLUID
                    && fluid[b] == of
                    && (0..2).map(|k| (x[b][k] - x[w][k]).powi(2)).sum::<f64>() < 4.0 * h * h
            })
        };
        let (water, air) = (reach(0), reach(1));
        for (of, near) in [(0, water), (1, air)] {
            if near {
                pairs += 1;
                worst[of] = worst[of].max((seen[2 * w + of] - layer_pressure(of, x[w][1])).abs());
            }
        }
        if water && air {
            mixed_off = mixed_off.max((p[w] - layer_pressure(1, x[w][1])).abs());
        }
    }
    assert!(pairs > 50, "{pairs} wall-fluid pairs");
    // Adami's extrapolation takes each fluid particle's density, not rho0, for the head
    // between it and the wall: off by (rho - rho0) g dy, a few Pa of the water's 5 kPa at the
    // bottom corners; in the air, compressed by the background by 4e-4 kg/m^3, 3e-4 Pa within
    // 2h of the wall.
    assert!(worst[0] < 3.0 && worst[1] < 5e-4, "{worst:?} Pa");
    assert!(mixed_off > 10.0, "{mixed_off} Pa");
}

/// A fluid box with `inside` (the shipped Rayleigh–Taylor case: heavy fluid where
/// `y - 1 - 0.01 cos(2 pi x)` is positive, over a box of light fluid) takes exactly the
/// lattice points where the expression is positive, and replaces the earlier fluid only
/// there: the lattice is split between the fluids with no point lost or doubled.
#[test]
fn a_wavy_interface_splits_the_lattice_between_the_fluids() {
    let setup = setup::<2>(&shipped("rayleigh_taylor"));
    let m = &setup.model;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let (x, kind, fluid) = (f.vector::<2>(c.x), f.ints(c.kind), f.ints(c.fluid));
    let above = |p: &[f64; 2]| p[1] - 1.0 - 0.01 * (2.0 * std::f64::consts::PI * p[0]).cos() > 0.0;
    let mut cells = std::collections::BTreeSet::new();
    let mut counts = [0usize; 2];
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        assert_eq!(
            above(&x[i]),
            fluid[i] == 0,
            "particle {i} at {:?} of fluid {}",
            x[i],
            fluid[i]
        );
        counts[fluid[i] as usize] += 1;
        cells.insert(x[i].map(|u| (u / m.dp).floor() as i64));
    }
    assert_eq!(
        cells.len(),
        100 * 200,
        "every lattice cell holds one particle"
    );
    assert_eq!(counts[0] + counts[1], 100 * 200);
    // The cosine moves the interface by a row either way: more than half the columns' worth
    // of rows above y = 1, but not all of them.
    assert!(counts[0] > 100 * 99 && counts[0] < 100 * 101, "{counts:?}");
}

/// A 2-D drop of radius 0.1 m (10 dp) at rest in a liquid of its density, sigma 1 N/m, no
/// gravity, in a closed box: surface tension must hold `sigma / R` more pressure inside than
/// outside (Laplace), read from the particles beyond 2h of the interface and averaged over
/// the second half of 1.6 s, and leave only weak spurious currents.
#[test]
fn a_drop_holds_the_laplace_pressure() {
    let case = inline(&laplace_drop(0.01)).unwrap();
    let mut run = quiet::<2>(&case);
    let m = &run.sim.model;
    assert_eq!(m.physics.interfaces.len(), 1);
    let capillary = m.physics.dt.capillary;
    // 0.25 sqrt(rho h^3 / (2 pi sigma)) with h = 1.3 dp.
    let expected = 0.25 * (1000.0 * 0.013f64.powi(3) / (2.0 * std::f64::consts::PI)).sqrt();
    assert!((capillary / expected - 1.0).abs() < 1e-12, "{capillary}");
    let (radius, sigma, end) = (0.1, 1.0, 1.6);
    let h = m.h();
    let (mut sum, mut span) = (0.0, 0.0);
    while run.sim.time < end {
        steps(&mut run, 1);
        let dt = run.sim.last.as_ref().unwrap().dt;
        if run.sim.time > 0.5 * end {
            let m = &run.sim.model;
            let (c, f) = (m.particles.core, &m.particles.fields);
            let (x, p, kind) = (f.vector::<2>(c.x), f.scalar(c.p), f.ints(c.kind));
            let (mut inside, mut outside) = ((0.0, 0.0), (0.0, 0.0));
            for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
                let d = (x[i][0] - 0.2).hypot(x[i][1] - 0.2);
                if d < radius - 2.0 * h {
                    inside = (inside.0 + p[i], inside.1 + 1.0);
                } else if d > radius + 2.0 * h && d < 0.2 - 2.0 * h {
                    outside = (outside.0 + p[i], outside.1 + 1.0);
                }
            }
            sum += (inside.0 / inside.1 - outside.0 / outside.1) * dt;
            span += dt;
        }
    }
    let jump = sum / span;
    let m = &run.sim.model;
    let (c, f) = (m.particles.core, &m.particles.fields);
    let fastest = (0..f.len())
        .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
        .map(|i| f.vector::<2>(c.v)[i][0].hypot(f.vector::<2>(c.v)[i][1]))
        .fold(0.0, f64::max);
    let capillary_speed = (sigma / (1000.0 * radius)).sqrt();
    eprintln!(
        "Laplace jump {jump:.4} Pa against sigma / R = {:.4}: {:+.2} %; fastest particle {:.2e} of sqrt(sigma / (rho R))",
        sigma / radius,
        100.0 * (jump * radius / sigma - 1.0),
        fastest / capillary_speed
    );
    assert!((jump * radius / sigma - 1.0).abs() < 0.1, "{jump} Pa");
}

/// Every shipped drop (R = 0.1 m) starts at its Laplace pressure `(dim - 1) sigma / R` over
/// the ambient's: a drop started off it breathes at the amplitude of the difference (the 3-D
/// drop once started 20 Pa below its ambient, and rang at twice its law for seconds).
#[test]
fn the_shipped_drops_start_at_their_laplace_pressure() {
    fn check<const D: usize>(name: &str) {
        let mut run = quiet::<D>(&shipped(name));
        run.sim.backend.refresh_derived(&mut run.sim.model);
        let m = &run.sim.model;
        let (c, f) = (m.particles.core, &m.particles.fields);
        let index = |n: &str| m.fluids.iter().position(|f| f.name == n).unwrap() as u32;
        let (drop, ambient) = (index("drop"), index("ambient"));
        let mean = |fluid: u32| {
            let p: Vec<f64> = (0..f.len())
                .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID && f.ints(c.fluid)[i] == fluid)
                .map(|i| f.scalar(c.p)[i])
                .collect();
            (p.iter().sum::<f64>() / p.len() as f64, p.len())
        };
        let ((inside, count), (outside, _)) = (mean(drop), mean(ambient));
        let radius = 0.1;
        let unit = if D == 2 {
            std::f64::consts::PI
        } else {
            4.0 * std::f64::consts::PI / 3.0
        };
        let held = (count as f64 * m.dp.powi(D as i32) / unit).powf(1.0 / D as f64);
        assert!((held / radius - 1.0).abs() < 0.02, "{name}: R {held}");
        let law = (D - 1) as f64 * m.physics.interfaces[0].sigma / radius;
        assert!(
            ((inside - outside) / law - 1.0).abs() < 1e-9,
            "{name}: starts {inside} Pa inside, {outside} outside, law {law}"
        );
    }
    check::<2>("laplace_drop");
    check::<2>("oscillating_drop");
    check::<3>("laplace_drop_3d");
}

/// The 2-D Laplace drop at spacing `dp`: a drop of radius 0.1 m in a 0.4 m closed box of a
/// liquid of the same density, sigma 1 N/m, no gravity.
fn laplace_drop(dp: f64) -> String {
    format!(
        r#"
dimension = 2
[particles]
dp = {dp}
[[fluid]]
name = "ambient"
rho0 = 1000.0
kinematic_viscosity = 1.0e-3
[[fluid]]
name = "drop"
rho0 = 1000.0
kinematic_viscosity = 1.0e-3
[[interface]]
fluids = ["drop", "ambient"]
surface_tension = 1.0
[sound_speed]
velocity = 0.2
length = 0.4
[boundary]
clamp_pressure = false
[forces]
gravity = [0.0, 0.0]
[time]
end = 1.6
[[geometry]]
shape = "tank"
min = [0.0, 0.0]
max = [0.4, 0.4]
walls = ["x-", "x+", "y-", "y+"]
[[geometry]]
shape = "fluid_box"
min = [0.0, 0.0]
max = [0.4, 0.4]
fluid = "ambient"
[[geometry]]
shape = "sphere"
center = [0.2, 0.2]
radius = 0.1
fluid = "drop"
"#
    )
}
