//! `lahar bench`: fixed steps without output at one or more thread counts, reporting wall
//! time per step, particle-steps per second (total and fluid-only) and where the time goes.

use crate::CliResult;
use crate::resolve;
use crate::with_dim;
use lahar_sim::backend::Backend;
use lahar_sim::case::{self, Case};
use lahar_sim::particles::Kind;
use lahar_sim::run::Run;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Case file or shipped case name.
    case: String,
    /// Particle spacing (overrides the case's dp).
    #[arg(long, conflicts_with_all = ["particles", "ppm"])]
    dp: Option<f64>,
    /// Resolutions in particles per metre (dp = 1/ppm), each benchmarked in turn, e.g. 16,32,64.
    #[arg(long, value_delimiter = ',', conflicts_with = "particles")]
    ppm: Vec<f64>,
    /// Target total particle count (dp is scaled to reach it).
    #[arg(long)]
    particles: Option<usize>,
    /// Timed steps (each two force evaluations).
    #[arg(long, default_value_t = 20)]
    steps: u64,
    /// Untimed steps before timing.
    #[arg(long, default_value_t = 2)]
    warmup: u64,
    /// Thread counts, e.g. 1,2.
    #[arg(long, value_delimiter = ',')]
    threads: Vec<usize>,
    #[command(flatten)]
    device: crate::DeviceArgs,
}

/// The paper's Table 2 (Bingham Poiseuille on one NVIDIA TITAN X Maxwell, GPUSPH):
/// particles per metre, particles, dt (s), time ratio (simulated : wall).
const PAPER_TABLE_2: [(f64, f64, f64, f64); 3] = [
    (16.0, 6.1e3, 5.5e-5, 1.0 / 20.0),
    (32.0, 4.1e4, 1.4e-5, 1.0 / 170.0),
    (64.0, 3.0e5, 3.5e-6, 1.0 / 3000.0),
];

/// The paper's natural convection (section 6.3): about 55 000 particles at 33 per metre, dt
/// about 1e-5 s, time ratio nearly 1:400, on one GPU.
const PAPER_CONVECTION: (f64, f64, f64) = (5.5e4, 1.0e-5, 1.0 / 400.0);

/// One thread count's figures: threads, ms per step, and the force pass's ms per step.
struct Measured {
    threads: usize,
    per_step: f64,
    force: f64,
}

pub fn run(args: &Args) -> CliResult {
    // Fail before building a large case when the backend is not there.
    args.device.open::<3>()?;
    let mut case = resolve::case(&args.case)?;
    if let Some(dp) = args.dp {
        case.file.particles.dp = dp;
    }
    if let Some(n) = args.particles {
        with_dim!(case, scale_to_count(&mut case, n))?;
    }
    if args.ppm.is_empty() {
        let measured = with_dim!(case, bench_dim(&case, args))?;
        if case.name() == "convection_pearson" {
            let (n, dt, ratio) = PAPER_CONVECTION;
            println!(
                "  paper (GPUSPH, one 2015 GPU): {n:.1e} particles, dt {dt:.0e} s, time ratio {}",
                crate::progress::ratio_text(ratio)
            );
        }
        return thermal_share(&case, args, &measured);
    }
    for &ppm in &args.ppm {
        case.file.particles.dp = 1.0 / ppm;
        let measured = with_dim!(case, bench_dim(&case, args))?;
        thermal_share(&case, args, &measured)?;
        if case.name() == "poiseuille_bingham"
            && let Some((_, n, dt, ratio)) = PAPER_TABLE_2.iter().find(|r| r.0 == ppm)
        {
            println!(
                "  paper (GPUSPH, one 2015 TITAN X): {n:.1e} particles, dt {dt:.1e} s, time ratio {}",
                crate::progress::ratio_text(*ratio)
            );
        }
    }
    Ok(())
}

/// The same case with no heat: no fluid conducts or expands, and every wall is adiabatic.
fn without_heat(case: &Case) -> Case {
    use lahar_sim::case::schema::{HeatSpec, Shape};
    let mut plain = case.clone();
    for fl in &mut plain.file.fluids {
        fl.specific_heat = None;
        fl.conductivity = None;
        fl.thermal_diffusivity = None;
        fl.expansion = None;
    }
    plain.file.heat = HeatSpec::default();
    for shape in &mut plain.file.geometry {
        match shape {
            Shape::Tank { thermal, .. } => thermal.clear(),
            Shape::WallBox { thermal, .. }
            | Shape::ObstacleBox { thermal, .. }
            | Shape::Cylinder { thermal, .. }
            | Shape::Sphere { thermal, .. } => *thermal = None,
            Shape::FluidBox { .. } => {}
        }
    }
    plain
}

/// For a case that conducts heat, the share of the step the thermal term costs: the force
/// pass (where conduction rides in the neighbour loop) against the same case without heat,
/// benchmarked just after on the same machine.
fn thermal_share(case: &Case, args: &Args, with: &[Measured]) -> CliResult {
    let conducts = case
        .file
        .fluids
        .iter()
        .any(|f| f.conductivity.is_some() || f.thermal_diffusivity.is_some());
    if !conducts {
        return Ok(());
    }
    println!("without heat, for the thermal term's share:");
    let plain = without_heat(case);
    let without = with_dim!(plain, bench_dim(&plain, args))?;
    let mut line = format!("result: case={} thermal_share", case.name());
    for (a, b) in with.iter().zip(&without) {
        let share = (a.force - b.force) / a.per_step;
        println!(
            "  threads={}: force pass {:.3} ms/step with heat, {:.3} without: the thermal term costs {:.1} % of the step ({:.1} % of the force pass)",
            a.threads,
            a.force * 1e3,
            b.force * 1e3,
            100.0 * share,
            100.0 * (a.force - b.force) / a.force
        );
        line.push_str(&format!(" threads{}_thermal_share={share:.4}", a.threads));
    }
    println!("{line}");
    Ok(())
}

/// Adjusts dp until the case builds about `target` particles.
fn scale_to_count<const D: usize>(case: &mut Case, target: usize) -> CliResult {
    for _ in 0..3 {
        let n = case::build::<D>(case)?.model.particles.len();
        case.file.particles.dp *= (n as f64 / target as f64).powf(1.0 / D as f64);
    }
    Ok(())
}

fn bench_dim<const D: usize>(
    case: &Case,
    args: &Args,
) -> Result<Vec<Measured>, Box<dyn std::error::Error>> {
    let threads = if args.threads.is_empty() {
        vec![rayon::current_num_threads()]
    } else {
        args.threads.clone()
    };
    let mut results = Vec::new();
    for &n in &threads {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build()?;
        let r = pool.install(|| -> Result<_, Box<dyn std::error::Error + Send + Sync>> {
            let setup = case::build::<D>(case).map_err(|e| e.to_string())?;
            let (backend, on) = args.device.open::<D>()?;
            let mut run = Run::quiet(setup, backend);
            let steps = |run: &mut Run<D, Box<dyn Backend<D>>>, n: u64| -> Result<f64, String> {
                let start = Instant::now();
                for _ in 0..n {
                    run.sim.step().map_err(|e| e.to_string())?;
                }
                run.sim.backend.wait();
                Ok(start.elapsed().as_secs_f64())
            };
            steps(&mut run, args.warmup)?;
            run.sim.backend.reset_timings();
            let wall = steps(&mut run, args.steps)?;
            // A GPU backend attributes time to passes only when it waits for each: the
            // breakdown then comes from as many steps again, untimed.
            if run.sim.backend.name() != "cpu" {
                run.sim.backend.reset_timings();
                run.sim.backend.set_profiling(true);
                steps(&mut run, args.steps)?;
            }
            // Counts after the steps: a GPU backend holds the particles that are left.
            run.sim.backend.sync_host(&mut run.sim.model);
            let total = run.sim.model.particles.len();
            let fluid = run.sim.model.particles.count_kind(Kind::FLUID);
            let pairs = run.sim.backend.pair_count();
            let sorts = run.sim.backend.sorts();
            Ok((
                total,
                fluid,
                wall,
                run.sim.backend.timings(),
                pairs,
                sorts,
                on,
                run.sim.last.map(|l| l.dt).unwrap_or(0.0),
            ))
        });
        let (total, fluid, wall, timings, pairs, sorts, on, dt) = r.map_err(|e| e.to_string())?;
        let per_step = wall / args.steps as f64;
        let pss = total as f64 * args.steps as f64 / wall;
        let fss = fluid as f64 * args.steps as f64 / wall;
        println!(
            "{} dp={} on {on}, threads={n}: {total} particles ({fluid} fluid), {} steps, {:.2} ms/step, {:.3e} particle-steps/s ({:.3e} fluid), dt {:.3e} s, time ratio {}{}",
            case.name(),
            case.file.particles.dp,
            args.steps,
            per_step * 1e3,
            pss,
            fss,
            dt,
            crate::progress::ratio_text(dt / per_step),
            pairs.map_or(String::new(), |p| format!(
                ", {:.1} neighbours/particle",
                p as f64 / total as f64
            ))
        );
        println!(
            "  time per step: {}; sorts so far: {} on the device, {} on the host",
            timings.breakdown(args.steps),
            sorts.0,
            sorts.1
        );
        let force = timings
            .passes
            .iter()
            .find(|p| p.0 == "force")
            .map_or(0.0, |p| p.1 / args.steps as f64);
        results.push((n, total, fluid, per_step, pss, fss, dt, force));
    }
    let mut line = format!(
        "result: case={} dp={} steps={}",
        case.name(),
        case.file.particles.dp,
        args.steps
    );
    let mut measured = Vec::new();
    for (n, total, fluid, per_step, pss, fss, dt, force) in results {
        measured.push(Measured {
            threads: n,
            per_step,
            force,
        });
        line.push_str(&format!(
            " particles={total} fluid={fluid} dt={dt:.4e} threads{n}_ms_per_step={:.3} threads{n}_particle_steps_per_s={pss:.4e} threads{n}_fluid_steps_per_s={fss:.4e} threads{n}_time_ratio={:.4e}",
            per_step * 1e3,
            dt / per_step
        ));
    }
    println!("{line}");
    Ok(measured)
}
