//! `lahar bench`: fixed steps without output at one or more thread counts, reporting wall
//! time per step, particle-steps per second (total and fluid-only) and where the time goes.

use crate::CliResult;
use crate::resolve;
use crate::with_dim;
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::particles::Kind;
use lahar_sim::run::Run;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Case file or shipped case name.
    case: String,
    /// Particle spacing (overrides the case's dp).
    #[arg(long, conflicts_with = "particles")]
    dp: Option<f64>,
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
}

pub fn run(args: &Args) -> CliResult {
    let mut case = resolve::case(&args.case)?;
    if let Some(dp) = args.dp {
        case.file.particles.dp = dp;
    }
    if let Some(n) = args.particles {
        with_dim!(case, scale_to_count(&mut case, n))?;
    }
    with_dim!(case, bench_dim(&case, args))
}

/// Adjusts dp until the case builds about `target` particles.
fn scale_to_count<const D: usize>(case: &mut Case, target: usize) -> CliResult {
    for _ in 0..3 {
        let n = case::build::<D>(case)?.model.particles.len();
        case.file.particles.dp *= (n as f64 / target as f64).powf(1.0 / D as f64);
    }
    Ok(())
}

fn bench_dim<const D: usize>(case: &Case, args: &Args) -> CliResult {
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
            let mut run = Run::quiet(setup, Cpu::default());
            for _ in 0..args.warmup {
                run.sim.step().map_err(|e| e.to_string())?;
            }
            run.sim.backend.timings = Default::default();
            let start = Instant::now();
            for _ in 0..args.steps {
                run.sim.step().map_err(|e| e.to_string())?;
            }
            let wall = start.elapsed().as_secs_f64();
            let total = run.sim.model.particles.len();
            let fluid = run.sim.model.particles.count_kind(Kind::FLUID);
            let pairs = Backend::<D>::pair_count(&run.sim.backend);
            Ok((
                total,
                fluid,
                wall,
                run.sim.backend.timings,
                pairs,
                run.sim.last.map(|l| l.dt).unwrap_or(0.0),
            ))
        });
        let (total, fluid, wall, timings, pairs, dt) = r.map_err(|e| e.to_string())?;
        let per_step = wall / args.steps as f64;
        let pss = total as f64 * args.steps as f64 / wall;
        let fss = fluid as f64 * args.steps as f64 / wall;
        println!(
            "{} dp={} threads={n}: {total} particles ({fluid} fluid), {} steps, {:.2} ms/step, {:.3e} particle-steps/s ({:.3e} fluid), dt {:.3e} s, time ratio {:.4}, {:.1} neighbours/particle",
            case.name(),
            case.file.particles.dp,
            args.steps,
            per_step * 1e3,
            pss,
            fss,
            dt,
            dt / per_step,
            pairs as f64 / total as f64
        );
        println!("  time per step: {}", timings.breakdown(args.steps));
        results.push((n, total, fluid, per_step, pss, fss));
    }
    let mut line = format!(
        "result: case={} dp={} steps={}",
        case.name(),
        case.file.particles.dp,
        args.steps
    );
    for (n, total, fluid, per_step, pss, fss) in results {
        line.push_str(&format!(
            " particles={total} fluid={fluid} threads{n}_ms_per_step={:.3} threads{n}_particle_steps_per_s={pss:.4e} threads{n}_fluid_steps_per_s={fss:.4e}",
            per_step * 1e3
        ));
    }
    println!("{line}");
    Ok(())
}
