//! Physics against analytic solutions on short, coarse runs, every shipped case for a few
//! steps, the instability diagnostic, and the position-precision requirement.

use crate::common::*;
use lahar_sim::backend::Backend;
use lahar_sim::case::{self, Case};
use lahar_sim::particles::Kind;
use lahar_sim::probes::readings;
use lahar_sim::simulation::Failure;

#[test]
fn every_shipped_case_builds_and_runs_a_few_steps() {
    let names = shipped_names();
    assert!(names.len() >= 6, "{names:?}");
    for name in names {
        let case = shipped(&name);
        let before = match case.dimension() {
            2 => few_steps::<2>(&case),
            _ => few_steps::<3>(&case),
        };
        assert!(before.0 > 0, "{name}: no fluid");
        assert_eq!(
            before.0, before.1,
            "{name}: fluid particles lost in 3 steps"
        );
    }
}

fn shipped_names() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(repo_root().join("cases"))
        .unwrap()
        .filter_map(|e| {
            e.ok()?
                .path()
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
        })
        .collect();
    names.sort();
    names
}

/// Every plane wall face of every shipped case, at its dp and at 0.87 and 0.71 times it (spans
/// that are no whole number of dp), lies within 0.05 dp of where the case file puts it:
/// half a cell beyond its first wall layer, as measured on the particles. Tank faces are
/// those walled, obstacle and wall boxes have two across each axis that is not periodic.
#[test]
fn every_wall_face_lies_where_the_case_puts_it() {
    use lahar_sim::case::schema::Shape;
    fn placements<const D: usize>(
        case: &Case,
    ) -> (Vec<lahar_sim::case::faces::FacePlacement>, f64) {
        let s = setup::<D>(case);
        (s.faces, s.model.dp)
    }
    for name in shipped_names() {
        let case = shipped(&name);
        let dp = case.file.particles.dp;
        let open_axes = case.dimension() - case.file.domain.periodic.len();
        let expected: usize = case
            .file
            .geometry
            .iter()
            .map(|g| match g {
                Shape::Tank { walls, .. } => walls.len(),
                Shape::ObstacleBox { .. } | Shape::WallBox { .. } => 2 * open_axes,
                _ => 0,
            })
            .sum();
        let line = case
            .source
            .lines()
            .find(|l| l.starts_with("dp = "))
            .expect("a dp line");
        for scale in [1.0, 0.87, 0.71] {
            let coarse = shipped_with(&name, &[(line, &format!("dp = {:e}", dp * scale))]);
            let (faces, dp) = match case.dimension() {
                2 => placements::<2>(&coarse),
                _ => placements::<3>(&coarse),
            };
            assert_eq!(faces.len(), expected, "{name} x{scale}: {faces:?}");
            for f in &faces {
                assert!(
                    f.offset().abs() < 0.05 * dp,
                    "{name} at dp {dp}: {} face {} at {} instead of {} ({:.3} dp off)",
                    f.key,
                    f.face,
                    f.effective,
                    f.requested,
                    f.offset() / dp
                );
            }
        }
    }
}

fn few_steps<const D: usize>(case: &Case) -> (usize, usize) {
    let mut run = quiet::<D>(case);
    let n0 = run.sim.model.particles.count_kind(Kind::FLUID);
    steps(&mut run, 3);
    (n0, run.sim.model.particles.count_kind(Kind::FLUID))
}

/// The 3-D still water leaves its cubic lattice within a second or so and settles into a
/// closer packing, whose kernel moment is higher than the lattice's. The measured
/// normalisation (the default) follows it: summed here afresh over the particles with complete
/// neighbourhoods, the run's kernel gradient differentiates `x` exactly on average, where the
/// lattice's constant would be off by the packing's change.
#[test]
fn the_measured_kernel_gradient_follows_the_packing() {
    use lahar_physics::interaction::force::COMPLETE_NEIGHBOURHOOD;
    use lahar_physics::kernel::wendland_f;
    let case = shipped_with("hydrostatic_3d", &[("dp = 0.025", "dp = 0.05")]);
    let mut run = quiet::<3>(&case);
    let (dp, h) = (run.sim.model.dp, run.sim.model.h());
    let lattice = lahar_physics::kernel::KernelConsts::new(3, h).lattice_moment(3, dp);
    while run.sim.time < 1.5 {
        run.sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let m = &run.sim.model;
    let (c, f) = (m.particles.core, &m.particles.fields);
    let (x, mass, rho, kind) = (
        f.vector::<3>(c.x),
        f.scalar(c.m),
        f.scalar(c.rho),
        f.ints(c.kind),
    );
    let (mut sum, mut count) = (0.0, 0.0);
    for a in (0..f.len()).filter(|&a| kind[a] == Kind::FLUID) {
        let (mut moment, mut first) = (0.0, [0.0; 3]);
        for b in (0..f.len()).filter(|&b| b != a) {
            let r: [f64; 3] = std::array::from_fn(|k| x[a][k] - x[b][k]);
            let r2: f64 = r.iter().map(|v| v * v).sum();
            if r2 < 4.0 * h * h {
                let vf = mass[b] / rho[b] * wendland_f(r2.sqrt() / h, m.kernel.f_norm);
                moment -= vf * r2 / 3.0;
                (0..3).for_each(|k| first[k] += vf * r[k]);
            }
        }
        let g: f64 = first.iter().map(|v| v * v).sum::<f64>().sqrt() * h;
        if g < COMPLETE_NEIGHBOURHOOD as f64 {
            sum += moment;
            count += 1.0;
        }
    }
    let mean = sum / count;
    let packing = 1.0 / m.kernel.gradient_scale;
    assert!(
        count > 500.0,
        "{count} particles with complete neighbourhoods"
    );
    assert!(
        (mean - 1.0).abs() < 0.002,
        "the run's kernel gradient of x: {mean:.5} on average"
    );
    assert!(
        packing - lattice > 0.004,
        "the packing's moment {packing:.4}, the lattice's {lattice:.4}"
    );
}

#[test]
fn still_water_keeps_its_hydrostatic_pressure() {
    // Half the validation: 1 s, before the start's acoustic waves have quite died out.
    // Layer-mean pressures within 3 % of rho g H (the 2 s validation reaches 1.3 %).
    let case = shipped("hydrostatic_2d");
    let mut run = quiet::<2>(&case);
    while run.sim.time < 1.0 {
        run.sim.step().unwrap_or_else(|e| panic!("{e}"));
    }
    let m = &run.sim.model;
    let c = m.particles.core;
    let (x, p, kind) = (
        m.particles.fields.vector::<2>(c.x),
        m.particles.fields.scalar(c.p),
        m.particles.fields.ints(c.kind),
    );
    let (h, dp) = (0.5, m.dp);
    let scale = 1000.0 * 9.81 * h;
    let mut layers = std::collections::BTreeMap::<i64, (f64, f64, f64)>::new();
    for i in (0..x.len()).filter(|&i| kind[i] == Kind::FLUID && x[i][1] < h - 2.0 * m.h()) {
        let e = layers.entry((x[i][1] / dp).floor() as i64).or_default();
        e.0 += p[i];
        e.1 += x[i][1];
        e.2 += 1.0;
        assert!(
            x[i][1] > 0.0 && x[i][0] > 0.0 && x[i][0] < 1.0,
            "particle through a wall at {:?}",
            x[i]
        );
    }
    for (ps, zs, n) in layers.values() {
        let err = (ps / n - 1000.0 * 9.81 * (h - zs / n)).abs() / scale;
        assert!(err < 0.03, "layer at z = {:.3}: error {err:.4}", zs / n);
    }
    assert_eq!(run.sim.removed, 0);
}

/// Water filling a closed box, walled on every face, with the wall-pressure clamp off (as the
/// thermal and several-fluid cavities run): negative pressures are legitimate there, and the
/// fluid stays still, no wall density reaches zero and no particle gets behind a wall. The
/// start's acoustic waves are damped by artificial viscosity, so that the fluid is still within
/// the test's second.
#[test]
fn still_water_in_a_closed_box_with_the_clamp_off() {
    let case = shipped_with(
        "hydrostatic_2d",
        &[
            (
                "walls = [\"x-\", \"x+\", \"y-\"]",
                "walls = [\"x-\", \"x+\", \"y-\", \"y+\"]",
            ),
            ("max = [1.0, 0.5]", "max = [1.0, 1.0]"),
            ("dp = 0.02", "dp = 0.04"),
            (
                "[time]",
                "[boundary]\nclamp_pressure = false\n\n[artificial_viscosity]\nalpha = 0.2\n\n[time]",
            ),
        ],
    );
    let setup = setup::<2>(&case);
    let walls = setup.walls.clone();
    let mut run = lahar_sim::run::Run::quiet(setup, lahar_sim::backend::Cpu::default());
    let scale = (9.81f64 * 1.0).sqrt();
    let mut fastest = 0.0f64;
    while run.sim.time < 1.0 {
        run.sim.step().unwrap_or_else(|e| panic!("{e}"));
        let m = &run.sim.model;
        let (c, f) = (m.particles.core, &m.particles.fields);
        let (v, rho, kind) = (f.vector::<2>(c.v), f.scalar(c.rho), f.ints(c.kind));
        for i in 0..f.len() {
            if kind[i] == Kind::WALL {
                assert!(
                    rho[i] > 0.0,
                    "wall density {} at t = {}",
                    rho[i],
                    run.sim.time
                );
            } else if run.sim.time > 0.5 {
                fastest = fastest.max(v[i][0].hypot(v[i][1]));
            }
        }
    }
    assert_eq!(run.sim.removed, 0);
    let behind = lahar_sim::accounting::behind_walls(&walls, &run.sim.model);
    assert_eq!(behind.count, 0, "{behind:?}");
    assert!(
        fastest < 0.02 * scale,
        "fastest {fastest:.4} m/s over 0.5-1 s"
    );
    eprintln!(
        "closed box, clamp off: fastest {:.4} sqrt(gH) over 0.5-1 s",
        fastest / scale
    );
}

/// A fluid particle in tension on the floor of an open tank (the wall-pressure clamp on) is
/// neither pulled into the floor nor pushed off it: its own pressure acts on its wall pairs
/// as on its fluid pairs, so that the two halves of the sum cancel, and the floor's pressure
/// does not follow it below zero. Without gravity the rest of the water is at zero pressure,
/// so the particle's acceleration is its tension's alone; it is compared with `|p| / (rho0 dp)`,
/// the order of the pull of that tension on one side of the sum. With the clamp off (closed
/// boxes) the floor takes the tension on and does pull (measured: 0.19 of that scale).
#[test]
fn a_fluid_particle_in_tension_is_not_pulled_into_a_wall() {
    use lahar_sim::backend::Backend;
    for clamp in [true, false] {
        let case = shipped_with(
            "hydrostatic_2d",
            &[
                ("dp = 0.02", "dp = 0.05"),
                (
                    "[time]",
                    &format!(
                        "[sound_speed]\nvelocity = 2.2\n\n[forces]\ngravity = [0.0, 0.0]\n\n[boundary]\nclamp_pressure = {clamp}\n\n[time]"
                    ),
                ),
            ],
        );
        let mut run = quiet::<2>(&case);
        let m = &mut run.sim.model;
        let (c, rho0, dp) = (m.particles.core, m.fluids[0].rho0, m.dp);
        let x = m.particles.fields.vector::<2>(c.x).to_vec();
        let kind = m.particles.fields.ints(c.kind).to_vec();
        let floor_row = (0..x.len())
            .filter(|&i| kind[i] == Kind::FLUID)
            .map(|i| x[i][1])
            .fold(f64::INFINITY, f64::min);
        let on_floor = (0..x.len())
            .filter(|&i| kind[i] == Kind::FLUID && x[i][1] < floor_row + 1e-9)
            .min_by(|&a, &b| (x[a][0] - 0.5).abs().total_cmp(&(x[b][0] - 0.5).abs()))
            .unwrap();
        m.particles.fields.scalar_mut(c.rho)[on_floor] = 0.999 * rho0;
        run.sim.backend.update_neighbours(&mut run.sim.model);
        run.sim.backend.evaluate(&mut run.sim.model);
        let f = &run.sim.model.particles.fields;
        let (p, a) = (f.scalar(c.p)[on_floor], f.vector::<2>(c.a)[on_floor]);
        assert!(p < -100.0, "the particle is not in tension: {p} Pa");
        let scale = -p / (rho0 * dp);
        eprintln!(
            "clamp {clamp}: p = {p:.1} Pa, acceleration ({:.3e}, {:.3e}) = ({:.2e}, {:.2e}) |p|/(rho0 dp)",
            a[0],
            a[1],
            a[0] / scale,
            a[1] / scale
        );
        assert!(
            a[0].abs() < 1e-3 * scale,
            "acceleration {a:?} along the floor"
        );
        if clamp {
            assert!(
                a[1].abs() < 1e-3 * scale,
                "clamped: acceleration {a:?} against {scale:.3} m/s^2"
            );
        } else {
            // In a closed box the floor follows the fluid into tension, as the fluid would.
            assert!(a[1] < -0.05 * scale, "unclamped: acceleration {a:?}");
        }
    }
}

#[test]
fn an_unstable_run_stops_with_a_diagnostic() {
    // A time step 30 times the sound limit blows the dam break up within a few steps.
    let case = shipped_with(
        "dam_break_2d",
        &[
            ("dp = 0.01", "dp = 0.04"),
            ("end = 2.0", "end = 2.0\nsound_coefficient = 9.0"),
        ],
    );
    let mut run = quiet::<2>(&case);
    let mut failure = None;
    for _ in 0..2000 {
        if let Err(f) = run.sim.step() {
            failure = Some(f);
            break;
        }
    }
    let Some(Failure::Unstable(i)) = failure else {
        panic!("no instability detected: {failure:?}")
    };
    let text = Failure::Unstable(i.clone()).to_string();
    assert!(
        text.contains(&format!("particle {}", i.id)) && text.contains("largest term"),
        "{text}"
    );
    assert!(i.terms.len() == 6 && i.term.1 > 0.0);
    // State n was restored: the last good state is finite.
    let c = run.sim.model.particles.core;
    assert!(
        run.sim
            .model
            .particles
            .fields
            .scalar(c.x)
            .iter()
            .all(|v| v.is_finite())
    );
}

#[test]
fn nanometre_steps_are_not_lost_a_metre_from_the_origin() {
    let case = shipped_with("poiseuille_2d", &[]);
    let mut setup = case::build::<2>(&case).unwrap();
    let m = &mut setup.model;
    let c = m.particles.core;
    // Move the channel 1 m from the origin, then advance one particle by 1e-9 m.
    let shift = 1.0;
    for x in m.particles.fields.vector_mut::<2>(c.x) {
        x[1] += shift;
    }
    m.space = lahar_sim::space::Space::new(
        [0.0, shift],
        [0.8e-3, shift + 1.0e-3],
        [true, false],
        [0.0, shift - 2e-4],
        [0.8e-3, shift + 1.2e-3],
        m.search_radius(),
    )
    .unwrap();
    let i = (0..m.particles.len())
        .find(|&i| m.particles.fields.ints(c.kind)[i] == Kind::FLUID)
        .unwrap();
    let before = m.particles.fields.vector::<2>(c.x)[i];
    let dt = 1e-3;
    m.particles.fields.vector_mut::<2>(c.v)[i] = [0.0, 1e-9 / dt];
    lahar_sim::passes::integrate::save_state(m);
    for a in m.particles.fields.vector_mut::<2>(c.a) {
        *a = [0.0, 0.0];
    }
    lahar_sim::passes::integrate::corrector(m, dt);
    let after = m.particles.fields.vector::<2>(c.x)[i];
    let moved = after[1] - before[1];
    assert!(
        (moved - 1e-9).abs() < 1e-15,
        "moved {moved:e} instead of 1e-9"
    );
}

#[test]
fn a_fluid_shape_replaces_the_fluid_it_overlaps() {
    // A drop inside a pool: no two fluid particles may share a place.
    let case = shipped_with(
        "hydrostatic_2d",
        &[(
            "[[probe]]",
            "[[geometry]]\nshape = \"sphere\"\ncenter = [0.5, 0.25]\nradius = 0.1\nfluid = \"water\"\n\n[[probe]]",
        )],
    );
    let setup = case::build::<2>(&case).unwrap();
    let c = setup.model.particles.core;
    let f = &setup.model.particles.fields;
    let (x, kind) = (f.vector::<2>(c.x), f.ints(c.kind));
    let fluid: Vec<[f64; 2]> = (0..x.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| x[i])
        .collect();
    let dp = setup.model.dp;
    let mut closest = f64::INFINITY;
    for (i, a) in fluid.iter().enumerate() {
        for b in &fluid[i + 1..] {
            closest = closest.min((a[0] - b[0]).hypot(a[1] - b[1]));
        }
    }
    // Lattices of different shapes may be offset by dp/2 at their interface, never closer.
    assert!(
        closest > 0.49 * dp,
        "two fluid particles {closest:e} m apart"
    );
    // The pool keeps its particles outside the drop.
    assert!(
        fluid.len() > 1200 && fluid.len() < 1300,
        "{} fluid particles",
        fluid.len()
    );
}

#[test]
fn a_gauge_reads_the_water_level() {
    let case = shipped("hydrostatic_2d");
    let run = quiet::<2>(&case);
    let g = &run.gauges[0];
    // Near the floor the kernel is cut by the wall; the level must not read as dry there.
    let level = readings(&run.sim.backend, &run.sim.model, &[], &run.gauges)[0];
    assert!(
        (level - 0.5).abs() < 0.25 * run.sim.model.dp,
        "level {level} for 0.5 m of water"
    );
    // Synthetic: floor-truncated first sample, water to between the 4th and 5th samples.
    let z: Vec<[f64; 2]> = (0..6).map(|i| [0.0, 0.1 * i as f64]).collect();
    let level = g.level(&z, &[0.45, 0.9, 1.0, 0.8, 0.3, 0.0]);
    assert!((level - 0.36).abs() < 1e-12, "{level}");
}

/// A floor sensor in still water reads the pressure at the floor, although it samples 0.5 h
/// inside the fluid (where it read 2.5 % low in 2-D, 8 % in a coarse 3-D tank, before each
/// neighbour's pressure was carried to the sensor): rho g H at set-up; later, averaged over
/// 0.5-1 s (many periods of the start's acoustic waves, damped by artificial viscosity as the
/// hydrostatic cases were before they ran for 10 s), the floor layer's pressure carried to the
/// floor. A probe above the water reads nothing.
#[test]
fn a_floor_sensor_reads_the_floor_pressure_and_a_dry_probe_reads_nothing() {
    fn check<const D: usize>(case: &lahar_sim::case::Case, depth: f64, tolerance: f64) {
        type CpuRun<const D: usize> = lahar_sim::run::Run<D, lahar_sim::backend::Cpu<D>>;
        let mut run = quiet::<D>(case);
        let mut dry = run.probes[0].clone();
        dry.name = "air".into();
        dry.point[D - 1] = depth + 2.0 * run.sim.model.h();
        dry.sensor = dry.point;
        run.probes.push(dry);
        let read = |run: &CpuRun<D>| {
            let values = readings(&run.sim.backend, &run.sim.model, &run.probes, &[]);
            assert!(values[1 + D..].iter().all(|v| v.is_nan()), "{values:?}");
            values[0]
        };
        // The mean over the first fluid layer of p + rho g z.
        let floor_layer = |run: &CpuRun<D>| {
            let m = &run.sim.model;
            let (c, f) = (m.particles.core, &m.particles.fields);
            let (x, p, rho, kind) = (
                f.vector::<D>(c.x),
                f.scalar(c.p),
                f.scalar(c.rho),
                f.ints(c.kind),
            );
            let layer: Vec<f64> = (0..f.len())
                .filter(|&i| kind[i] == Kind::FLUID && x[i][D - 1] < m.dp)
                .map(|i| p[i] + rho[i] * 9.81 * x[i][D - 1])
                .collect();
            layer.iter().sum::<f64>() / layer.len() as f64
        };
        let at_start = (read(&run), 1000.0 * 9.81 * depth);
        let (mut sum, mut want, mut n) = (0.0, 0.0, 0.0);
        while run.sim.time < 1.0 {
            run.sim.step().unwrap_or_else(|e| panic!("{e}"));
            if run.sim.time >= 0.5 {
                sum += read(&run);
                want += floor_layer(&run);
                n += 1.0;
            }
        }
        for (when, (floor, expected)) in [
            ("at set-up", at_start),
            ("over 0.5-1 s", (sum / n, want / n)),
        ] {
            assert!(
                (floor / expected - 1.0).abs() < tolerance,
                "{D}-D {when}: floor reads {floor:.1} Pa, expected {expected:.1} Pa"
            );
        }
    }
    let damped = ("[time]", "[artificial_viscosity]\nalpha = 0.2\n\n[time]");
    check::<2>(&shipped_with("hydrostatic_2d", &[damped]), 0.5, 0.005);
    check::<3>(
        &shipped_with("hydrostatic_3d", &[("dp = 0.025", "dp = 0.05"), damped]),
        0.5,
        0.005,
    );
}

/// A sensor in a corner of still water, sampling 0.5 h from three walls, reads fully wet and
/// reads rho g (H - z) there. Its fluid particles fill 0.61 of its kernel, the walls the rest:
/// measured against the whole kernel, as before, a film short of full read dry (the SPHERIC
/// P1 sensor, 0.7 dp above the floor, stayed dry for 40 ms of its first impact).
#[test]
fn a_sensor_in_a_corner_of_still_water_reads_wet() {
    let case = shipped_with("hydrostatic_3d", &[("dp = 0.025", "dp = 0.05")]);
    let mut run = quiet::<3>(&case);
    let h = run.sim.model.h();
    let mut corner = run.probes[0].clone();
    corner.name = "corner".into();
    corner.sensor = [0.0, 0.5 - 0.5 * h, 0.5 * h];
    corner.point = [0.5 * h, 0.5 - 0.5 * h, 0.5 * h];
    run.probes = vec![corner.clone()];
    let sample = run
        .sim
        .backend
        .sample(&run.sim.model, &[corner.sample_point()])[0];
    assert!(
        sample.fraction > 0.95,
        "fluid fraction {} in a full tank",
        sample.fraction
    );
    let p = readings(&run.sim.backend, &run.sim.model, &run.probes, &[])[0];
    let expected = 1000.0 * 9.81 * (0.5 - 0.5 * h);
    assert!(
        (p / expected - 1.0).abs() < 0.005,
        "corner sensor reads {p:.1} Pa, expected {expected:.1} Pa"
    );
}

#[test]
fn wall_particles_carry_their_piece_face_and_normal_through_the_sorts() {
    use lahar_sim::geometry::face;
    // dam_break_2d: a tank walled at x-, x+ and y- (piece 0), an obstacle on its floor
    // (piece 1), the water column (piece 2).
    let case = shipped("dam_break_2d");
    let mut run = quiet::<2>(&case);
    let dp = run.sim.model.dp;
    let (top, width) = (0.16, 3.22);
    let of = |m: &lahar_sim::model::Model<2>| {
        let (c, f) = (m.particles.core, &m.particles.fields);
        type Row = (u32, u32, u32, u32, [f64; 2], [f64; 2]);
        let mut v: Vec<Row> = (0..m.particles.len())
            .map(|i| {
                let id = f.ints(c.id)[i];
                (
                    id,
                    f.ints(c.kind)[i],
                    f.ints(c.piece)[i],
                    f.ints(c.face)[i],
                    f.vector::<2>(c.x)[i],
                    f.vector::<2>(c.normal)[i],
                )
            })
            .collect();
        v.sort_by_key(|p| p.0);
        v
    };
    let start = of(&run.sim.model);
    let mut count = [[0usize; 5]; 3];
    for &(_, kind, piece, f, x, n) in &start {
        count[piece as usize][f as usize] += 1;
        // The normal into the fluid: into the tank from its faces, out of the obstacle's.
        let expected = match (piece, f) {
            (2, _) => [0.0, 0.0],
            (0, 1) | (1, 2) => [1.0, 0.0],
            (0, 2) | (1, 1) => [-1.0, 0.0],
            (0, 3) | (1, 4) => [0.0, 1.0],
            _ => [0.0, -1.0],
        };
        assert_eq!(n, expected, "piece {piece}, face {f} at {x:?}");
        match (piece, f) {
            (2, _) => assert!(kind == Kind::FLUID && f == face::NONE),
            (0, 1) => assert!(x[0] < 0.0, "x- face at {x:?}"),
            (0, 2) => assert!(x[0] > width, "x+ face at {x:?}"),
            (0, 3) => assert!(x[1] < 0.0 && -x[1] >= (-x[0]).max(x[0] - width), "{x:?}"),
            (1, 4) => assert!(x[1] > top - 0.5 * dp - (x[0] - 0.66).min(0.82 - x[0])),
            (1, 1..=3) => {}
            other => panic!("particle at {x:?}: piece and face {other:?}"),
        }
        if piece < 2 {
            assert_eq!(kind, Kind::WALL);
        }
    }
    // The floor under the tank's inner box: 3 layers of 3.22 / dp.
    let floor = start
        .iter()
        .filter(|p| p.2 == 0 && p.3 == 3 && p.4[0] > 0.0 && p.4[0] < width)
        .count();
    assert_eq!(floor, 3 * (width / dp).round() as usize);
    assert!(
        count[0][1] > 0 && count[0][2] > 0 && count[1][4] > 0,
        "{count:?}"
    );
    steps(&mut run, 120);
    assert!(run.sim.backend.sorts > 1);
    let after = of(&run.sim.model);
    for (a, b) in start.iter().zip(&after) {
        assert_eq!((a.0, a.2, a.3, a.5), (b.0, b.2, b.3, b.5));
    }
}

/// hydrostatic_2d with oil (rho0 800) in the tank, and with water listed first as well, so
/// that the walls are built with water's constants.
fn oil_tanks() -> (Case, Case) {
    let oil = shipped_with(
        "hydrostatic_2d",
        &[
            // The oil's c0 given (water's automatic one), so that it keeps it beside the
            // water rather than share the water's stiffness.
            (
                "name = \"water\"\nrho0 = 1000.0",
                "name = \"oil\"\nrho0 = 800.0\nc0 = 31.3209",
            ),
            ("fluid = \"water\"", "fluid = \"oil\""),
        ],
    );
    let mut src = oil.source.clone();
    src = src.replacen(
        "[[fluid]]",
        "[[fluid]]\nname = \"water\"\nrho0 = 1000.0\nkinematic_viscosity = 1.0e-6\n\n[[fluid]]",
        1,
    );
    let both = Case::parse(&oil.path, src).unwrap();
    (oil, both)
}

/// Several fluids share the largest stiffness `B = rho0 c0^2 / gamma` their automatic sound
/// speeds ask for; a given `c0` is kept.
#[test]
fn several_fluids_share_one_stiffness_unless_a_c0_is_given() {
    let (_, given) = oil_tanks();
    let shared = Case::parse(
        &given.path,
        given.source.replace("\nc0 = 31.3209", "").replacen(
            "rho0 = 800.0",
            "rho0 = 1.2\ngamma = 1.4",
            1,
        ),
    )
    .unwrap();
    let fluids = |case: &Case| case::build::<2>(case).unwrap().model.fluids;
    let (kept, air) = (fluids(&given), fluids(&shared));
    assert_eq!(kept[1].c0, 31.3209);
    assert!((kept[0].c0 - 31.3209).abs() < 1e-4, "{}", kept[0].c0);
    let (b_water, b_air) = (air[0].stiffness(), air[1].stiffness());
    assert!(
        (b_air / b_water - 1.0).abs() < 1e-12,
        "{b_air} vs {b_water}"
    );
    // sqrt(gamma B / rho0): 12.9 times the water's, for air.
    let ratio = air[1].c0 / air[0].c0;
    assert!(
        (ratio - (1.4 * 1000.0 / (7.0 * 1.2f64)).sqrt()).abs() < 1e-9,
        "{ratio}"
    );
}

#[test]
fn walls_show_each_fluid_its_own_density() {
    // The walls of the second case are water's; the oil must see them as in the first.
    let (oil, both) = oil_tanks();
    let mut runs = [quiet::<2>(&oil), quiet::<2>(&both)];
    assert_eq!(runs[1].sim.model.fluids.len(), 2);
    for run in &mut runs {
        steps(run, 200);
    }
    let fluid_state = |run: &lahar_sim::run::Run<2, lahar_sim::backend::Cpu<2>>| {
        let m = &run.sim.model;
        let (c, f) = (m.particles.core, &m.particles.fields);
        let mut v: Vec<(u32, [f64; 2], f64)> = (0..m.particles.len())
            .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
            .map(|i| (f.ints(c.id)[i], f.vector::<2>(c.x)[i], f.scalar(c.rho)[i]))
            .collect();
        v.sort_by_key(|p| p.0);
        v
    };
    let (a, b) = (fluid_state(&runs[0]), fluid_state(&runs[1]));
    assert_eq!(a.len(), b.len());
    let dp = runs[0].sim.model.dp;
    let (mut dx, mut drho) = (0.0f64, 0.0f64);
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.0, q.0);
        dx = dx.max((p.1[0] - q.1[0]).hypot(p.1[1] - q.1[1]) / dp);
        drho = drho.max((p.2 - q.2).abs() / 800.0);
    }
    eprintln!("after 200 steps: max |dx| {dx:.2e} dp, max |drho| {drho:.2e} rho0");
    // The wall's mass in oil, m_w 800/1000, rounds differently from 800 dp^2: nothing else.
    assert!(dx < 1e-9 && drho < 1e-12, "dx {dx:e} dp, drho {drho:e}");
}
