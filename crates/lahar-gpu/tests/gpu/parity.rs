//! CPU/GPU parity on Mesa's lavapipe (a software Vulkan device): the GPU kernels in f32
//! against the CPU passes in f64 on the particles of shipped cases.
#![cfg(feature = "wgpu")]

use cubecl::prelude::*;
use cubecl::wgpu::{WgpuDevice, WgpuRuntime};
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::passes::declare::{
    CORRECTION, EOS, FORCE, Pass, SHIFTING, SURFACE, VISCOSITY, WALL,
};

use crate::common::{lavapipe, shipped};

/// Densities 3 % either side of rho0, varying from particle to particle.
fn perturbed<const D: usize>(case: &Case) -> Model<D> {
    let mut model = case::build::<D>(case).unwrap().model;
    let c = model.particles.core;
    for (i, rho) in model
        .particles
        .fields
        .scalar_mut(c.rho)
        .iter_mut()
        .enumerate()
    {
        *rho *= 1.0 + 0.03 * ((i as f64 * 0.37).sin());
    }
    model
}

#[test]
fn eos_kernel_matches_the_cpu_pass() {
    let model = perturbed::<2>(&shipped("dam_break_2d"));
    let (cpu, gpu) = after_pass(&model, &EOS);
    let c = model.particles.core;
    let n = model.particles.len();
    let (p_gpu, cs_gpu) = (
        gpu.particles.fields.scalar(c.p),
        gpu.particles.fields.scalar(c.c),
    );
    let f = &cpu.particles.fields;
    let stiffness = model.fluids[0].stiffness();
    let kind = f.ints(c.kind);
    for i in 0..n {
        // f32 carries (rho/rho0)^7 to about 1e-7 relative; P = B (x^7 - 1) keeps that error
        // in units of B, and c(rho) is of order c0.
        if kind[i] == Kind::FLUID {
            let dp = (p_gpu[i] - f.scalar(c.p)[i]).abs();
            assert!(
                dp < 2e-6 * stiffness,
                "particle {i}: p {} vs {}",
                p_gpu[i],
                f.scalar(c.p)[i]
            );
        }
        let dc = (cs_gpu[i] - f.scalar(c.c)[i]).abs();
        assert!(
            dc < 1e-6 * model.fluids[0].c0,
            "particle {i}: c {} vs {}",
            cs_gpu[i],
            f.scalar(c.c)[i]
        );
    }
}

#[test]
fn lavapipe_is_listed_as_a_software_adapter() {
    let devices = lahar_gpu::device::wgpu_devices();
    assert!(
        devices
            .iter()
            .any(|d| d.software && d.name.contains("llvmpipe")),
        "{devices:?}"
    );
}

/// The fields after `pass` has run on the same input state on the CPU and on lavapipe, each
/// backend binding what the pass declares.
fn after_pass<const D: usize>(model: &Model<D>, pass: &Pass) -> (Model<D>, Model<D>) {
    let mut on_cpu = model.clone();
    let mut cpu = Cpu::default();
    cpu.restore_neighbours(&mut on_cpu);
    cpu.run_pass(&mut on_cpu, pass);
    let mut on_gpu = model.clone();
    let mut gpu = lavapipe();
    Backend::<D>::restore_neighbours(&mut gpu, &mut on_gpu);
    gpu.run_pass(&mut on_gpu, pass);
    gpu.sync_host(&mut on_gpu);
    (on_cpu, on_gpu)
}

/// A moving, compressed state of a shipped case with the CPU's derived fields (pressure,
/// wall extrapolation, viscosity) computed.
fn cpu_state<const D: usize>(case: &Case) -> (Model<D>, Cpu<D>) {
    let mut model = perturbed::<D>(case);
    let mut cpu = Cpu::default();
    cpu.update_neighbours(&mut model);
    let c = model.particles.core;
    for (i, v) in model
        .particles
        .fields
        .vector_mut::<D>(c.v)
        .iter_mut()
        .enumerate()
    {
        *v = std::array::from_fn(|k| 0.3 * ((i * (k + 2)) as f64 * 0.71).sin());
    }
    cpu.evaluate(&mut model);
    (model, cpu)
}

fn force_parity<const D: usize>(name: &str, case: &Case) {
    let (model, _) = cpu_state::<D>(case);
    let (cpu, gpu) = after_pass(&model, &FORCE);
    let c = model.particles.core;
    let n = model.particles.len();
    let f = &cpu.particles.fields;
    let (acc_cpu, drho_cpu) = (&f.real[c.a.0].data, f.scalar(c.drho));
    let g = &gpu.particles.fields;
    let (acc_gpu, drho_gpu) = (&g.real[c.a.0].data, g.scalar(c.drho));
    let kinds = f.ints(c.kind);
    let scale_a = acc_cpu.iter().fold(0.0f64, |s, a| s.max(a.abs()));
    let scale_d = drho_cpu.iter().fold(0.0f64, |s, a| s.max(a.abs()));
    let (mut worst_a, mut worst_d) = (0.0f64, 0.0f64);
    for i in (0..n).filter(|&i| kinds[i] == Kind::FLUID) {
        for k in 0..D {
            worst_a = worst_a.max((acc_gpu[i * D + k] - acc_cpu[i * D + k]).abs());
        }
        worst_d = worst_d.max((drho_gpu[i] - drho_cpu[i]).abs());
    }
    eprintln!(
        "{name}: max |da| = {:.3e} of {scale_a:.3e}, max |drho| = {:.3e} of {scale_d:.3e}",
        worst_a, worst_d
    );
    // f32 positions carry about 1e-7 relative (6e-8 m at 1 m): each r_ab of order dp is known
    // to ~1e-5, and the pressure sum cancels to a few percent of its terms. Measured:
    // 2.8e-5 (dam break), 1.6e-6 (3-D tank), 3.8e-7 (Bingham) of the largest value.
    assert!(
        worst_a < 1e-4 * scale_a,
        "{name}: acceleration differs by {worst_a:e} (scale {scale_a:e})"
    );
    assert!(
        worst_d < 1e-4 * scale_d,
        "{name}: density rate differs by {worst_d:e} (scale {scale_d:e})"
    );
}

#[test]
fn force_kernel_matches_the_cpu_pass_in_2d_and_3d() {
    for name in ["dam_break_2d", "poiseuille_bingham_2d"] {
        force_parity::<2>(name, &shipped(name));
    }
    force_parity::<3>("hydrostatic_3d", &shipped("hydrostatic_3d"));
    // The correction applied to each particle's fluid pairs.
    force_parity::<2>(
        "dam_break_2d corrected",
        &corrected(&shipped("dam_break_2d")),
    );
    force_parity::<3>(
        "hydrostatic_3d corrected",
        &corrected(&shipped("hydrostatic_3d")),
    );
    // Five times the artificial viscosity in wall pairs, on the relative velocity along the
    // walls' normals, and on the plain kernel gradient.
    let dam_break = shipped("dam_break_2d");
    let walls_damped = dam_break
        .source
        .replacen(
            "alpha = 0.02",
            "alpha = 0.02\nwall_factor = 5.0\nwalls = \"normal\"",
            1,
        )
        .replacen("[particles]", "[particles]\nkernel_gradient = \"plain\"", 1);
    force_parity::<2>(
        "dam_break_2d plain, wall_factor 5 along wall normals",
        &Case::parse(&dam_break.path, walls_damped).unwrap(),
    );
    // Oil in a tank whose walls were built as water's: each wall shows the oil its density.
    let water_tank = shipped("hydrostatic_2d");
    let oil = water_tank
        .source
        .replacen(
            "[time]",
            "[[fluid]]\nname = \"oil\"\nrho0 = 800.0\nkinematic_viscosity = 1.0e-6\n\n[time]",
            1,
        )
        .replace("fluid = \"water\"", "fluid = \"oil\"");
    let oil = Case::parse(&water_tank.path, oil).unwrap();
    assert_eq!(oil.file.fluids[1].name, "oil");
    force_parity::<2>("oil in water walls", &oil);
    // Water under air, 1:1000: the number-density form and the interface repulsion.
    force_parity::<2>("two_layers", &shipped("two_layers"));
    // A drop with surface tension: the curvature and the surface-tension acceleration, and
    // in air (1:1000) the share of the tension each side takes and the pressure both share.
    let drop = shipped("laplace_drop");
    force_parity::<2>("laplace_drop", &drop);
    let in_air = drop.source.replacen(
        "name = \"ambient\"\nrho0 = 1000.0\n",
        "name = \"ambient\"\nrho0 = 1.0\ngamma = 1.4\n",
        1,
    );
    assert_ne!(in_air, drop.source);
    force_parity::<2>(
        "laplace_drop in air",
        &Case::parse(&drop.path, in_air.clone()).unwrap(),
    );
    // The Riemann interface pressure, one sound speed: the impedance weights and the
    // dissipation of approaching pairs (the state's velocities approach about half of them),
    // with walls and with surface tension.
    let shared = "interface_pressure = \"shared\"";
    let riemann = "interface_pressure = \"riemann\"";
    assert!(in_air.contains(shared));
    let drop_riemann = Case::parse(&drop.path, in_air.replacen(shared, riemann, 1)).unwrap();
    force_parity::<2>("laplace_drop in air, riemann", &drop_riemann);
    let layers = shipped("two_layers");
    let layers = Case::parse(
        &layers.path,
        format!("{}\n[multifluid]\n{riemann}\n", layers.source),
    )
    .unwrap();
    force_parity::<2>("two_layers, riemann", &layers);
    // The pressure term and the repulsion measured from 100 Pa rather than the case's -90.
    let layers = shipped("two_layers");
    let referenced = layers.source.replacen(
        "reference_pressure = -90.0",
        "reference_pressure = 100.0",
        1,
    );
    assert_ne!(referenced, layers.source);
    let referenced = Case::parse(&layers.path, referenced).unwrap();
    force_parity::<2>("two_layers, from the background", &referenced);
}

/// The colour gradients of a moving, compressed drop (`interaction::surface`).
#[test]
fn surface_kernel_matches_the_cpu_pass() {
    let (model, _) = cpu_state::<2>(&shipped("laplace_drop"));
    let (cpu, gpu) = after_pass(&model, &SURFACE);
    let id = model.particles.colour.unwrap();
    let (g_cpu, g_gpu) = (
        cpu.particles.fields.scalar(id),
        gpu.particles.fields.scalar(id),
    );
    let scale = g_cpu.iter().fold(0.0f64, |s, g| s.max(g.abs()));
    let worst = g_cpu
        .iter()
        .zip(g_gpu)
        .fold(0.0f64, |w, (a, b)| w.max((a - b).abs()));
    let carrying = g_cpu.chunks(2).filter(|g| g[0].hypot(g[1]) > 0.0).count();
    eprintln!(
        "laplace_drop: max |d grad C| = {worst:.3e} of {scale:.3e}; {carrying} particles carry one"
    );
    assert!(carrying > 100, "{carrying}");
    // Sums of order 1/h from f32 positions, as the correction's.
    assert!(worst < 1e-4 * scale, "colour gradients differ by {worst:e}");
}

/// `case` with the kernel-gradient correction on.
fn corrected(case: &Case) -> Case {
    let source = case
        .source
        .replacen("[particles]", "[particles]\nkernel_correction = true", 1);
    Case::parse(&case.path, source).unwrap()
}

/// The correction matrices of a moving, compressed state: complete neighbourhoods (about
/// `I / 0.974` at 1.3 dp), walls, and the blend to the identity at the free surface. Returns
/// how many fluid particles were corrected by more than 1 % and how many left alone.
fn correction_parity<const D: usize>(name: &str) -> (usize, usize) {
    let (model, _) = cpu_state::<D>(&corrected(&shipped(name)));
    let (cpu, gpu) = after_pass(&model, &CORRECTION);
    let c = model.particles.core;
    let width = lahar_physics::matrix::upper_len(D);
    let (l_cpu, l_gpu) = (
        cpu.particles.fields.scalar(c.correction),
        gpu.particles.fields.scalar(c.correction),
    );
    let kinds = cpu.particles.fields.ints(c.kind);
    let (mut worst, mut blended, mut corrected) = (0.0f64, 0, 0);
    for i in (0..model.particles.len()).filter(|&i| kinds[i] == Kind::FLUID) {
        for k in 0..width {
            worst = worst.max((l_gpu[i * width + k] - l_cpu[i * width + k]).abs());
        }
        match l_cpu[i * width] {
            1.0 => blended += 1,
            x if x > 1.01 => corrected += 1,
            _ => {}
        }
    }
    eprintln!("{name}: max |dL| = {worst:.3e}; {corrected} corrected, {blended} left alone");
    // Sums of order 1 from f32 positions, which carry ~1e-5 of r_ab. Measured: 2.0e-5
    // (dam break), 1.8e-6 (3-D tank).
    assert!(
        worst < 1e-4,
        "{name}: correction matrices differ by {worst:e}"
    );
    (corrected, blended)
}

#[test]
fn correction_kernel_matches_the_cpu_pass_in_2d_and_3d() {
    let (corrected, alone) = correction_parity::<2>("dam_break_2d");
    assert!(corrected > 0 && alone > 0, "the dam break tests no blend");
    let (corrected, _) = correction_parity::<3>("hydrostatic_3d");
    assert!(corrected > 0, "the 3-D tank corrects nothing");
}

fn wall_parity<const D: usize>(name: &str) {
    let (model, cpu_backend) = cpu_state::<D>(&shipped(name));
    let (cpu, gpu) = after_pass(&model, &WALL);
    let c = model.particles.core;
    let n = model.particles.len();
    let f = &cpu.particles.fields;
    let g = &gpu.particles.fields;
    let (p_gpu, rho_gpu, vm_gpu) = (g.scalar(c.p), g.scalar(c.rho), &g.real[c.v_mirror.0].data);
    let kinds = f.ints(c.kind);
    // A wall whose only fluid neighbours sit at the very edge of the support (r = 2h to
    // rounding, as on a lattice with h = 1.5 dp) has a Shepard weight near 1e-60 in f64 and
    // zero in f32: its pressure is then undefined, and acts on no fluid. Such walls are left out.
    let x = &f.real[c.x.0].data;
    let fluid = f.ints(c.fluid);
    let full = 1.0 / model.dp.powi(D as i32);
    // The Shepard weight of wall `w`'s neighbours of fluid `of` (all with `None`).
    let weight_of = |w: usize, of: Option<u32>| -> f64 {
        cpu_backend
            .neighbours
            .of(w)
            .iter()
            .filter(|&&b| {
                kinds[b as usize] == Kind::FLUID && of.is_none_or(|k| fluid[b as usize] == k)
            })
            .map(|&b| {
                let r = model.space.delta(
                    &std::array::from_fn(|k| x[w * D + k]),
                    &std::array::from_fn(|k| x[b as usize * D + k]),
                );
                let q = r.iter().map(|v| v * v).sum::<f64>().sqrt() / model.h();
                lahar_physics::kernel::wendland_w(q, model.kernel.w_norm)
            })
            .sum()
    };
    let walls: Vec<usize> = (0..n)
        .filter(|&i| kinds[i] == Kind::WALL && weight_of(i, None) > 1e-6 * full)
        .collect();
    let max_abs = |v: &[f64], of: &[usize], comps: usize| {
        of.iter()
            .flat_map(|&i| (0..comps).map(move |k| v[i * comps + k].abs()))
            .fold(0.0f64, f64::max)
    };
    let (p_cpu, rho_cpu, vm_cpu) = (f.scalar(c.p), f.scalar(c.rho), &f.real[c.v_mirror.0].data);
    let scale_p = max_abs(p_cpu, &walls, 1);
    let scale_v = max_abs(vm_cpu, &walls, D);
    let (mut worst_p, mut worst_rho, mut worst_v) = (0.0f64, 0.0f64, 0.0f64);
    for &w in &walls {
        worst_p = worst_p.max((p_gpu[w] - p_cpu[w]).abs());
        worst_rho = worst_rho.max((rho_gpu[w] / rho_cpu[w] - 1.0).abs());
        for k in 0..D {
            worst_v = worst_v.max((vm_gpu[w * D + k] - vm_cpu[w * D + k]).abs());
        }
    }
    eprintln!(
        "{name}: walls: max |dp| = {worst_p:.3e} of {scale_p:.3e}, max |drho/rho| = {worst_rho:.3e}, max |dv| = {worst_v:.3e} of {scale_v:.3e}"
    );
    // Shepard averages of f32 values: a few f32 roundings of the largest value.
    assert!(
        worst_p < 1e-5 * scale_p,
        "{name}: wall pressure differs by {worst_p:e}"
    );
    assert!(
        worst_rho < 1e-6,
        "{name}: wall density differs by {worst_rho:e} (relative)"
    );
    assert!(
        worst_v < 1e-5 * scale_v,
        "{name}: mirror velocity differs by {worst_v:e}"
    );
    // With several fluids, the pressure each wall shows each fluid, over the pairs of a wall
    // and a fluid it has neighbours of.
    if let Some(id) = model.particles.fluid_walls {
        let fluids = model.fluids.len();
        let (seen_cpu, seen_gpu) = (f.scalar(id), g.scalar(id));
        let pairs: Vec<usize> = walls
            .iter()
            .flat_map(|&w| (0..fluids).map(move |k| (w, k)))
            .filter(|&(w, k)| weight_of(w, Some(k as u32)) > 1e-6 * full)
            .map(|(w, k)| w * fluids + k)
            .collect();
        let scale = max_abs(seen_cpu, &pairs, 1);
        let worst = pairs
            .iter()
            .map(|&i| (seen_gpu[i] - seen_cpu[i]).abs())
            .fold(0.0f64, f64::max);
        eprintln!(
            "{name}: {} wall-fluid pairs: max |dp| = {worst:.3e} of {scale:.3e}",
            pairs.len()
        );
        assert!(
            !pairs.is_empty() && worst < 1e-5 * scale,
            "{name}: the pressure walls show each fluid differs by {worst:e}"
        );
    }
}

#[test]
fn wall_kernel_matches_the_cpu_pass_in_2d_and_3d() {
    wall_parity::<2>("dam_break_2d");
    wall_parity::<2>("poiseuille_bingham_2d");
    wall_parity::<2>("two_layers");
    wall_parity::<3>("hydrostatic_3d");
}

/// The corrector of a shifting case on both backends from the same moving, compressed state:
/// the shifts and their carried changes (per unit `U dt`), and the positions, velocities,
/// densities and temperatures (given a gradient) they leave. Returns how many fluid particles
/// shifted and how many did not.
fn shifting_parity<const D: usize>(name: &str) -> (usize, usize) {
    let (mut model, _) = cpu_state::<D>(&crate::common::shifted(&shipped(name)));
    let c = model.particles.core;
    let x = model.particles.fields.vector::<D>(c.x).to_vec();
    for (t, x) in model.particles.fields.scalar_mut(c.t).iter_mut().zip(&x) {
        *t = 300.0 + 40.0 * x[0] + 5.0 * (7.0 * x[D - 1]).sin();
    }
    // A step the case's own limits allow: a longer one flings the light fluid of a 1:1000
    // case across several cells, beyond the neighbour lists both backends walk.
    let dt = lahar_sim::passes::timestep::run(&model).dt().min(1.0e-3);
    let mut on_cpu = model.clone();
    let mut cpu = Cpu::default();
    cpu.restore_neighbours(&mut on_cpu);
    cpu.save_state(&mut on_cpu);
    cpu.corrector(&mut on_cpu, dt);
    let mut on_gpu = model.clone();
    let mut gpu = lavapipe();
    Backend::<D>::restore_neighbours(&mut gpu, &mut on_gpu);
    Backend::<D>::save_state(&mut gpu, &mut on_gpu);
    gpu.corrector(&mut on_gpu, dt);
    gpu.sync_host(&mut on_gpu);
    let s = model.particles.shift.unwrap();
    let kinds = model.particles.fields.ints(c.kind);
    let fluid: Vec<usize> = (0..model.particles.len())
        .filter(|&i| kinds[i] == Kind::FLUID)
        .collect();
    // The largest difference of a field over the fluid particles, and its largest value.
    let worst = |id: lahar_sim::fields::RealId| -> (f64, f64) {
        let (a, b) = (
            &on_cpu.particles.fields.real[id.0],
            &on_gpu.particles.fields.real[id.0],
        );
        let comps = a.comps;
        let (mut diff, mut scale) = (0.0f64, 0.0f64);
        for &i in &fluid {
            for k in i * comps..(i + 1) * comps {
                diff = diff.max((a.data[k] - b.data[k]).abs());
                scale = scale.max(a.data[k].abs());
            }
        }
        (diff, scale)
    };
    let step = on_cpu.physics.shifting.unwrap().velocity * dt;
    let v_scale = worst(c.v).1;
    // What each field's step adds besides its shifted change: f32 velocities carry 1e-7 of
    // themselves into `dt v`, f32 densities 1e-7 of rho.
    let rounding = [
        1e-6 * dt * v_scale,
        1e-6 * v_scale,
        1e-6 * model.fluids[0].rho0,
        1e-6 * 400.0,
    ];
    for (((what, id), field), rounding) in [
        ("shift", s.dr),
        ("carried velocity", s.velocity),
        ("carried density", s.density),
        ("carried temperature", s.temperature),
    ]
    .into_iter()
    .zip([c.x, c.v, c.rho, c.t])
    .zip(rounding)
    {
        let (diff, scale) = worst(id);
        let (after, _) = worst(field);
        eprintln!(
            "{name}: {what}: max difference {diff:.3e} of {scale:.3e}; after the step {after:.3e}, of a shifted change up to {:.3e}",
            step * scale
        );
        // From f32 positions, which carry ~1e-5 of r_ab, into sums that cancel to a tenth
        // or less of their terms on the lattice.
        assert!(diff < 1e-3 * scale, "{name}: {what} differs by {diff:e}");
        assert!(
            after < 1e-3 * step * scale + rounding,
            "{name}: after the step, what the {what} changes differs by {after:e}"
        );
    }
    let dr = on_cpu.particles.fields.vector::<D>(s.dr);
    let shifted = fluid.iter().filter(|&&i| dr[i] != [0.0; D]).count();
    (shifted, fluid.len() - shifted)
}

#[test]
fn shifting_kernels_match_the_cpu_pass_and_corrector_in_2d_and_3d() {
    for (shifted, still) in [
        shifting_parity::<2>("dam_break_2d"),
        shifting_parity::<3>("hydrostatic_3d"),
        shifting_parity::<2>("two_layers"),
    ] {
        assert!(
            shifted > 0 && still > 0,
            "{shifted} shifted, {still} left alone: both rules must be met"
        );
    }
}

#[test]
fn device_positions_keep_nanometre_steps_and_wrap_into_the_period() {
    use lahar_gpu::kernels::integrate::{AxesLaunch, advance_positions};
    let client = WgpuRuntime::client(&WgpuDevice::Cpu);
    // Particle 0 creeps at 1e-6 m/s one metre from the origin; particle 1 crosses the
    // periodic end x = 2 of axis 0 (period [0, 2)); both in 2-D.
    let n = 2;
    let x0: Vec<f64> = vec![1.0, 1.0, 1.999, 0.5];
    let v: Vec<f32> = vec![1.0e-6, 1.0e-6, 2.0, 0.0];
    let mut a = client.create_from_slice(f64::as_bytes(&x0));
    let mut b = client.empty(4 * 8);
    let x32 = client.empty(4 * 4);
    let vh = client.create_from_slice(f32::as_bytes(&v));
    let kh = client.create_from_slice(u32::as_bytes(&[0u32, 0u32]));
    let axis_min = client.create_from_slice(f64::as_bytes(&[0.0f64, 0.0]));
    let period = client.create_from_slice(f64::as_bytes(&[2.0f64, 1.0]));
    let periodic = client.create_from_slice(u32::as_bytes(&[1u32, 0]));
    let raw = |h: &cubecl::server::Handle, len| unsafe {
        // SAFETY: every buffer here holds `len` elements of the kernel argument's type.
        ArrayArg::from_raw_parts(h.clone(), len)
    };
    for _ in 0..1000 {
        advance_positions::launch::<f64, f32, WgpuRuntime>(
            &client,
            CubeCount::Static(1, 1, 1),
            CubeDim::new_1d(32),
            raw(&b, 4),
            raw(&x32, 4),
            raw(&a, 4),
            raw(&vh, 4),
            raw(&vh, 4),
            raw(&kh, n),
            AxesLaunch::new(raw(&axis_min, 2), raw(&period, 2), raw(&periodic, 2)),
            1.0e-3,
            2,
        );
        std::mem::swap(&mut a, &mut b);
    }
    let x = f64::from_bytes(&client.read_one(a).unwrap()).to_vec();
    let single = f32::from_bytes(&client.read_one(x32).unwrap()).to_vec();
    // 1000 steps of 1e-9 m (1e-6 m/s in f32: 3e-8 relative) on both axes of particle 0.
    assert!((x[0] - 1.000001).abs() < 1e-13, "x = {}", x[0]);
    assert!((x[1] - 1.000001).abs() < 1e-13, "y = {}", x[1]);
    // Particle 1 moved 2 m along the periodic axis: back where it started, inside [0, 2).
    assert!(
        (x[2] - 1.999).abs() < 1e-9 && (0.0..2.0).contains(&x[2]),
        "x = {}",
        x[2]
    );
    assert_eq!(single[2], x[2] as f32);
}

/// Air's density at 1:1000 changes by about 1e-8 of itself per step (dt set by its sound
/// speed): 1000 such steps must add up on the device, where an f32 density keeps none of them
/// (each is under half an ulp of 1.0, 6e-8).
#[test]
fn device_densities_keep_steps_under_an_f32_ulp() {
    use lahar_gpu::kernels::integrate::{advance, advance_wide};
    let client = WgpuRuntime::client(&WgpuDevice::Cpu);
    let raw = |h: &cubecl::server::Handle| unsafe {
        // SAFETY: every buffer here holds one element of the kernel argument's type.
        ArrayArg::from_raw_parts(h.clone(), 1)
    };
    // A rate of 1e-5 kg/m^3/s over steps of 1e-3 s: 1e-8 a step.
    let rate = client.create_from_slice(f32::as_bytes(&[1.0e-5f32]));
    let kind = client.create_from_slice(u32::as_bytes(&[0u32]));
    let (mut wide, mut narrow) = (
        client.create_from_slice(f64::as_bytes(&[1.0f64])),
        client.create_from_slice(f32::as_bytes(&[1.0f32])),
    );
    let copy = client.empty(4);
    for _ in 0..1000 {
        let (next, next32) = (client.empty(8), client.empty(4));
        advance_wide::launch::<f64, f32, WgpuRuntime>(
            &client,
            CubeCount::Static(1, 1, 1),
            CubeDim::new_1d(32),
            raw(&next),
            raw(&copy),
            raw(&wide),
            raw(&rate),
            raw(&kind),
            1.0e-3,
            1,
        );
        advance::launch::<f32, WgpuRuntime>(
            &client,
            CubeCount::Static(1, 1, 1),
            CubeDim::new_1d(32),
            raw(&next32),
            raw(&narrow),
            raw(&rate),
            raw(&kind),
            1.0e-3,
            1,
        );
        (wide, narrow) = (next, next32);
    }
    let rho = f64::from_bytes(&client.read_one(wide).unwrap())[0];
    let single = f32::from_bytes(&client.read_one(copy).unwrap())[0];
    let lost = f32::from_bytes(&client.read_one(narrow).unwrap())[0];
    // 1e-5 in f32 is 1e-5 to 3e-8 of itself.
    assert!((rho - 1.00001).abs() < 1e-12, "rho = {rho}");
    assert_eq!(single, rho as f32);
    assert_eq!(
        lost, 1.0,
        "the f32 sum kept its steps: the test no longer shows the loss"
    );
}

fn viscosity_parity<const D: usize>(case: &Case) {
    let name = case.path.display().to_string();
    let (model, _) = cpu_state::<D>(case);
    let (cpu, gpu) = after_pass(&model, &VISCOSITY);
    let c = model.particles.core;
    let n = model.particles.len();
    let f = &cpu.particles.fields;
    let shear = model.particles.shear_rate.expect("non-Newtonian case");
    let (gd_gpu, mu_gpu) = (
        gpu.particles.fields.scalar(shear),
        gpu.particles.fields.scalar(c.mu),
    );
    let gd_cpu = f.scalar(shear);
    let mu_cpu = f.scalar(c.mu);
    let kinds = f.ints(c.kind);
    let scale = gd_cpu.iter().fold(0.0f64, |s, g| s.max(*g));
    let (mut worst_gd, mut worst_mu) = (0.0f64, 0.0f64);
    for i in (0..n).filter(|&i| kinds[i] == Kind::FLUID) {
        worst_gd = worst_gd.max((gd_gpu[i] - gd_cpu[i]).abs());
        worst_mu = worst_mu.max((mu_gpu[i] / mu_cpu[i] - 1.0).abs());
    }
    eprintln!(
        "{name}: max |d gd| = {worst_gd:.3e} of {scale:.3e}, max |d mu / mu| = {worst_mu:.3e}"
    );
    // Shear rates are sums like the force pass's (f32 positions and velocities); the
    // viscosity then follows to the same relative order wherever it is not capped.
    assert!(
        worst_gd < 1e-4 * scale,
        "{name}: shear rate differs by {worst_gd:e}"
    );
    assert!(
        worst_mu < 1e-3,
        "{name}: viscosity differs by {worst_mu:e} (relative)"
    );
}

#[test]
fn viscosity_kernel_matches_the_cpu_pass_in_2d_and_3d() {
    viscosity_parity::<2>(&shipped("poiseuille_bingham_2d"));
    viscosity_parity::<2>(&shipped("poiseuille_herschel_bulkley_2d"));
    viscosity_parity::<3>(&shipped("poiseuille_bingham_narrow"));
    // Temperature laws: K from a table, tau0 exponential, n from a VFT law.
    let hb = shipped("poiseuille_herschel_bulkley_2d");
    let source = hb
        .source
        .replace(
            "consistency = 0.1",
            "consistency = { law = \"table\", temperature = [280.0, 290.0, 300.0], value = [0.3, 0.15, 0.05] }",
        )
        .replace(
            "yield_stress = 0.005",
            "yield_stress = { law = \"exponential\", value = 0.005, b = 0.03, reference_temperature = 280.0 }",
        )
        .replace(
            "index = 0.5",
            "index = { law = \"vft\", a = -0.5, b = 10.0, c = 250.0 }",
        )
        .replace("rho0 = 1.0\n", "rho0 = 1.0\ntemperature = 293.15\n");
    viscosity_parity::<2>(&Case::parse(&hb.path, source).unwrap());
}

/// Each kernel binds exactly the particle fields its pass declares (besides per-fluid
/// constant tables), so a declaration cannot drift from what the device reads and writes.
#[test]
fn every_kernel_binds_what_its_pass_declares() {
    use lahar_gpu::kernels::{
        correction, eos, force, probes, reduce, shifting, step, surface, viscosity, wall,
    };
    use lahar_sim::passes::declare::{DT, LISTS_CHECK, SAMPLE, SEAL, STABILITY, SUMMARY};
    use std::collections::BTreeSet;
    let mut registry = lahar_sim::particles::Particles::new(3);
    registry.enable_shear_rate();
    registry.enable_shift();
    registry.enable_heat();
    registry.enable_surface();
    registry.enable_fluid_walls(2);
    let is_field = |n: &str| {
        registry.fields.real.iter().any(|f| f.name == n)
            || registry.fields.int.iter().any(|f| f.name == n)
    };
    let fields = |names: &[&[&'static str]]| -> BTreeSet<&'static str> {
        names
            .iter()
            .flat_map(|n| n.iter().copied())
            // The f32 positions and the f64 values of fields kept wide are those fields.
            .map(|n| if n == "position32" { "position" } else { n })
            .map(|n| n.strip_suffix("_wide").unwrap_or(n))
            .filter(|n| is_field(n))
            .collect()
    };
    let declared =
        |p: &Pass| -> BTreeSet<&'static str> { p.reads.iter().chain(p.writes).copied().collect() };
    let cases: [(&Pass, BTreeSet<&str>); 13] = [
        (
            &EOS,
            fields(&[eos::State::<f32, f64>::NAMES, eos::Pressure::<f32>::NAMES]),
        ),
        (&WALL, fields(&[wall::Particles::<f32>::NAMES])),
        (
            &VISCOSITY,
            fields(&[
                viscosity::State::<f32>::NAMES,
                viscosity::Viscous::<f32>::NAMES,
            ]),
        ),
        (
            &CORRECTION,
            fields(&[
                correction::State::<f32>::NAMES,
                correction::Matrices::<f32>::NAMES,
            ]),
        ),
        (
            &SURFACE,
            fields(&[
                surface::State::<f32>::NAMES,
                surface::Gradients::<f32>::NAMES,
            ]),
        ),
        (
            &FORCE,
            fields(&[force::State::<f32, f64>::NAMES, force::Rates::<f32>::NAMES]),
        ),
        (
            &SHIFTING,
            fields(&[
                shifting::State::<f32>::NAMES,
                shifting::Shifts::<f32>::NAMES,
            ]),
        ),
        // The reduction's key, the id, is bound beside the limit's inputs.
        (&DT, fields(&[step::Limited::<f32>::NAMES, &["id"]])),
        (&SAMPLE, fields(&[probes::Fluid::<f32, f64>::NAMES])),
        (&STABILITY, fields(&[step::Checked::<f64, f32>::NAMES])),
        (&SEAL, fields(&[reduce::Sealed::<f32, f64>::NAMES])),
        (&LISTS_CHECK, fields(&[step::Moved::<f64>::NAMES])),
        (
            &SUMMARY,
            fields(&[
                reduce::Summed::<f32>::NAMES,
                reduce::Shared::<f32, f64>::NAMES,
            ]),
        ),
    ];
    for (pass, bound) in cases {
        assert_eq!(bound, declared(pass), "pass {}", pass.name);
    }
}

/// Probes and gauges on lavapipe read what the CPU reads, from a moving, compressed state:
/// pressures carried to wall sensors, velocities, dry probes (NaN on both) and gauge levels.
#[test]
fn probe_and_gauge_readings_match_the_cpu() {
    for name in ["dam_break_2d", "hydrostatic_2d"] {
        let case = shipped(name);
        let setup = case::build::<2>(&case).unwrap();
        let (model, _) = cpu_state::<2>(&case);
        let mut probes = setup.probes.clone();
        // A probe above the water, dry on both backends.
        let mut dry = probes[0].clone();
        dry.point[1] = 0.99;
        dry.sensor = dry.point;
        probes.push(dry);
        let mut cpu = Cpu::default();
        let mut on_cpu = model.clone();
        cpu.restore_neighbours(&mut on_cpu);
        let mut gpu = lavapipe();
        let mut on_gpu = model.clone();
        Backend::<2>::restore_neighbours(&mut gpu, &mut on_gpu);
        let read = |b: &dyn Backend<2>, m: &Model<2>| {
            lahar_sim::probes::readings(b, m, &probes, &setup.gauges)
        };
        let (a, b) = (read(&cpu, &on_cpu), read(&gpu, &on_gpu));
        // A pressure column is the first of each probe's 1 + D; f32 carries the EOS to about
        // 2e-6 of B (as in the EOS parity), the other columns to a few f32 roundings.
        let pressure = |j: usize| j < 3 * probes.len() && j.is_multiple_of(3);
        let others = (0..a.len())
            .filter(|&j| !pressure(j) && a[j].is_finite())
            .fold(0.0f64, |m, j| m.max(a[j].abs()));
        let stiffness = model.fluids[0].stiffness();
        for (j, (x, y)) in a.iter().zip(&b).enumerate() {
            assert_eq!(x.is_nan(), y.is_nan(), "{name}: column {j}: {a:?} vs {b:?}");
            let bar = if pressure(j) {
                2e-6 * stiffness
            } else {
                1e-5 * others
            };
            assert!(
                x.is_nan() || (x - y).abs() < bar,
                "{name}: column {j}: {x} vs {y} (bar {bar:.2e})"
            );
        }
        eprintln!("{name}: {} readings within their bars", a.len());
        assert!(
            a[a.len() - 1 - setup.gauges.len()].is_nan(),
            "{name}: the dry probe"
        );
    }
}
