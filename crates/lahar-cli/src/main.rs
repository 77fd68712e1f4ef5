//! `lahar`: run, resume, check, benchmark and validate SPH cases.

mod bench;
mod progress;
mod regress;
mod resolve;
mod validate;

use clap::{Parser, Subcommand};
use lahar_gpu::select::{Choice, Selection};
use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::particles::Kind;
use lahar_sim::run::{Ended, Run};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Parser)]
#[command(
    name = "lahar",
    version,
    about = "Smoothed Particle Hydrodynamics for complex fluids"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case: a case file, or the name of a shipped case (e.g. dam_break_3d).
    Run {
        case: String,
        /// Output directory (default: runs/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long)]
        threads: Option<usize>,
        /// Stop at this simulated time instead of the case's end.
        #[arg(long)]
        until: Option<f64>,
        /// Stop after this many steps (regression checks), or at the end time if sooner.
        #[arg(long)]
        steps: Option<u64>,
        /// Write a checkpoint every T simulated seconds (one is always written at the end).
        #[arg(long, value_name = "T")]
        checkpoint_every: Option<f64>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Continue a run from the checkpoint in its output directory.
    Resume {
        dir: PathBuf,
        #[arg(long)]
        threads: Option<usize>,
        #[arg(long)]
        until: Option<f64>,
        #[command(flatten)]
        device: DeviceArgs,
    },
    /// Check a case: particle counts, memory, every default applied, initial dt.
    Check { case: String },
    /// Measure throughput (particle-steps per second) without output.
    Bench(bench::Args),
    /// Run a validation against its analytic or experimental reference.
    Validate(validate::Args),
    /// Step every shipped case 200 times and compare its diagnostics and probes with the
    /// stored regression series (`--update` rewrites them).
    Regress(regress::Args),
    /// List the compute devices this machine offers: CPU threads, CUDA GPUs, wgpu adapters.
    Info,
    /// Step the parity cases (small dam breaks 2-D and 3-D, Bingham Poiseuille) on the CPU and
    /// on a GPU backend and compare the fields.
    Parity {
        #[command(flatten)]
        device: DeviceArgs,
    },
}

fn main() -> ExitCode {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // Mesa's Vulkan drivers complain on every adapter query without a runtime directory.
        // SAFETY: nothing else runs yet (no thread has been started), so no other code can
        // read the environment while it is written.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            case,
            out,
            threads,
            until,
            steps,
            checkpoint_every,
            device,
        } => set_threads(threads).and_then(|_| {
            let stop = Stop { until, steps };
            run(&case, out, stop, checkpoint_every, &device)
        }),
        Command::Resume {
            dir,
            threads,
            until,
            device,
        } => set_threads(threads).and_then(|_| resume(&dir, Stop { until, steps: None }, &device)),
        Command::Check { case } => check(&case),
        Command::Bench(args) => bench::run(&args),
        Command::Validate(args) => validate::run(&args),
        Command::Regress(args) => regress::run(&args),
        Command::Info => {
            info();
            Ok(())
        }
        Command::Parity { device } => parity(&device),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn info() {
    println!("cpu: {} threads", rayon::current_num_threads());
    match lahar_gpu::device::cuda_devices() {
        Ok(list) if list.is_empty() => println!("cuda: the driver reports no device"),
        Ok(list) => list.iter().for_each(|d| println!("{d}")),
        Err(why) => println!("cuda: none ({why})"),
    }
    let adapters = lahar_gpu::device::wgpu_devices();
    if !cfg!(feature = "wgpu") {
        println!("wgpu: none (this lahar was built without the `wgpu` cargo feature)");
    } else if adapters.is_empty() {
        println!("wgpu: no adapter (no Vulkan, Metal or DX12 driver found)");
    }
    adapters.iter().for_each(|d| println!("{d}"));
}

fn parity(device: &DeviceArgs) -> CliResult {
    use lahar_gpu::parity::{CASES, compare};
    let (backend, on) = device.open::<3>()?;
    if backend.name() == "cpu" {
        return Err("parity compares the CPU with a GPU backend, and none was chosen or found: name one with --backend".into());
    }
    drop(backend);
    let mut failed = Vec::new();
    for (name, dp, steps) in CASES {
        let mut case = resolve::case(name)?;
        case.file.particles.dp = dp;
        let d = match case.dimension() {
            2 => compare::<2>(&case, device.open::<2>()?.0, steps),
            _ => compare::<3>(&case, device.open::<3>()?.0, steps),
        };
        match d {
            Ok(d) => {
                println!("{d}");
                failed.extend(d.failures().into_iter().map(|f| format!("{name}: {f}")));
            }
            Err(e) => failed.push(format!("{name}: {e}")),
        }
    }
    for f in &failed {
        println!("FAILED {f}");
    }
    println!(
        "result: parity on={} cases={} passed={}",
        on.replace(' ', "_"),
        CASES.len(),
        failed.is_empty()
    );
    if failed.is_empty() {
        Ok(())
    } else {
        Err("parity bars exceeded".into())
    }
}

pub type CliResult = Result<(), Box<dyn std::error::Error>>;

/// Where the time loop runs.
#[derive(clap::Args, Clone, Debug)]
pub struct DeviceArgs {
    /// cpu, cuda, wgpu, or auto: a real GPU when there is one (CUDA, then a hardware wgpu
    /// adapter), else the CPU. The default stays cpu until the GPU backend has been checked
    /// on GPU hardware (scripts/device-check.sh); so far it is checked on lavapipe.
    #[arg(long, default_value = "cpu")]
    backend: Choice,
    /// The wgpu adapter, by part of its name as `lahar info` lists it; a software adapter
    /// (llvmpipe) is used only when named here.
    #[arg(long)]
    adapter: Option<String>,
}

impl DeviceArgs {
    pub fn selection(&self) -> Selection {
        Selection {
            choice: self.backend,
            adapter: self.adapter.clone(),
        }
    }

    /// The backend, and the device it runs on.
    pub fn open<const D: usize>(&self) -> Result<(Box<dyn Backend<D>>, String), String> {
        self.selection().open::<D>()
    }
}

fn set_threads(threads: Option<usize>) -> CliResult {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()?;
    }
    Ok(())
}

/// Calls `$f::<D>(args)` with the case's dimension.
#[macro_export]
macro_rules! with_dim {
    ($case:expr, $f:ident ( $($arg:expr),* )) => {
        match $case.dimension() {
            2 => $f::<2>($($arg),*),
            _ => $f::<3>($($arg),*),
        }
    };
}

/// Ctrl-C sets the flag; the run finishes its current output and stops.
pub fn stop_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    let _ = ctrlc::set_handler(move || f.store(true, Ordering::Relaxed));
    flag
}

/// Where a `run` or `resume` stops before the case's end: a simulated time, a step count.
#[derive(Clone, Copy, Debug)]
struct Stop {
    until: Option<f64>,
    steps: Option<u64>,
}

fn run(
    name: &str,
    out: Option<PathBuf>,
    stop: Stop,
    checkpoint_every: Option<f64>,
    device: &DeviceArgs,
) -> CliResult {
    let case = resolve::case(name)?;
    let dir = out.unwrap_or_else(|| PathBuf::from("runs").join(case.name()));
    with_dim!(
        case,
        run_dim(&case, &dir, stop, checkpoint_every, false, device)
    )
}

fn resume(dir: &std::path::Path, stop: Stop, device: &DeviceArgs) -> CliResult {
    let case = Case::load(&dir.join("case.toml"))?;
    with_dim!(case, run_dim(&case, dir, stop, None, true, device))
}

fn run_dim<const D: usize>(
    case: &Case,
    dir: &std::path::Path,
    stop: Stop,
    checkpoint_every: Option<f64>,
    resume: bool,
    device: &DeviceArgs,
) -> CliResult {
    let setup = case::build::<D>(case)?;
    let (backend, on) = device.open::<D>()?;
    for w in &setup.warnings {
        eprintln!("warning: {w}");
    }
    let particles = setup.model.particles.len();
    let fluid = setup.model.particles.count_kind(Kind::FLUID);
    let mut run = if resume {
        Run::resume(case, setup, backend, dir)?
    } else {
        Run::create(case, setup, backend, dir, checkpoint_every)?
    };
    run.stop_at_step = stop.steps.map(|n| run.sim.step + n);
    let end = stop
        .until
        .unwrap_or(run.settings.end_time)
        .min(run.settings.end_time);
    eprintln!(
        "lahar: {} ({D}-D), {particles} particles ({fluid} fluid), {} backend on {on}, {} CPU threads, from t = {:.4} s to {end} s, output in {}",
        case.name(),
        Backend::<D>::name(&run.sim.backend),
        rayon::current_num_threads(),
        run.sim.time,
        dir.display()
    );
    let interrupt = stop_flag();
    let mut bar = progress::Progress::new(run.sim.time, end);
    let ended = run.advance(end, &interrupt, |r, info| {
        bar.update(r.sim.time, r.sim.step, info)
    });
    bar.finish();
    match ended? {
        Ended::Reached => eprintln!(
            "{}",
            bar.summary(
                run.sim.time,
                run.sim.step,
                &run.fluid.describe(run.sim.model.dp)
            )
        ),
        Ended::Interrupted => eprintln!(
            "interrupted at t = {:.6} s; continue with `lahar resume {}`",
            run.sim.time,
            dir.display()
        ),
    }
    Ok(())
}

fn check(name: &str) -> CliResult {
    let case = resolve::case(name)?;
    with_dim!(case, check_dim(&case))
}

fn check_dim<const D: usize>(case: &Case) -> CliResult {
    let setup = case::build::<D>(case)?;
    let m = &setup.model;
    println!("case {} ({}), {D}-D", case.name(), case.path.display());
    println!(
        "particles: {} total, {} fluid, {} wall",
        m.particles.len(),
        m.particles.count_kind(Kind::FLUID),
        m.particles.count_kind(Kind::WALL)
    );
    println!(
        "memory estimate: {:.1} MiB",
        setup.memory_bytes as f64 / (1024.0 * 1024.0)
    );
    println!(
        "dp = {} m, h = {:.6} m, support 2h = {:.6} m",
        m.dp,
        m.h(),
        2.0 * m.h()
    );
    let scale = m.kernel.gradient_scale;
    if scale == 1.0 {
        println!("kernel gradient: plain");
    } else {
        let measured = if m.physics.measured_gradient {
            "; then at every force evaluation by its mean moment over the fluid particles with complete neighbourhoods"
        } else {
            ""
        };
        println!(
            "kernel gradient: normalised on the lattice (its moment there is {:.4}; gradient x {scale:.5}){measured}",
            1.0 / scale
        );
    }
    for f in &m.fluids {
        println!(
            "fluid {}: rho0 = {} kg/m^3, gamma = {}, c0 = {:.4} m/s, B = {:.4e} Pa, T0 = {} K",
            f.name,
            f.rho0,
            f.gamma,
            f.c0,
            f.stiffness(),
            f.temperature
        );
        println!("  rheology: {}", f.rheology);
        if let Some(th) = &f.thermal {
            let (k, cp) = f.heat_properties(f.temperature);
            println!(
                "  heat: conductivity k = {} W/(m K), specific heat cp = {} J/(kg K); at T0 kappa = {:.4e} m^2/s",
                th.conductivity,
                th.specific_heat,
                k / (f.rho0 * cp)
            );
            if th.expansion > 0.0 {
                println!("  thermal expansion coefficient: {} 1/K", th.expansion);
            }
        }
    }
    if let Some(e) = m.physics.expansion {
        print_expansion(m, e);
    }
    if let Some(n) = m.physics.number_density {
        println!(
            "several fluids: number-density form (Grenier et al. 2009), interface repulsion {}, {} pressure between fluids",
            n.interface_repulsion,
            n.interface_pressure.name()
        );
    }
    if let Some(s) = m.physics.sealed {
        let v = s.volume.host;
        match s.rest {
            Some(r) => println!(
                "sealed box: after each step one pressure shift holds the fluid volume sum m / rho at its start, {v:.9e} m^{D}, scaled by the change of the rest volume sum m / rho0(T) from its start, {:.9e} m^{D} (the fluids expand with temperature)",
                r.host
            ),
            None => println!(
                "sealed box: after each step one pressure shift holds the fluid volume sum m / rho at its start, {v:.9e} m^{D}"
            ),
        }
    }
    if m.physics.reference_pressure != 0.0 {
        println!(
            "pressure term: every pressure measured from {} Pa ([boundary] reference_pressure)",
            m.physics.reference_pressure
        );
    }
    for i in &m.physics.interfaces {
        println!(
            "interface {} / {}: surface tension sigma = {} N/m (Adami, Hu & Adams 2010); capillary limit {:.4e} s over all interfaces",
            m.fluids[i.fluids[0] as usize].name,
            m.fluids[i.fluids[1] as usize].name,
            i.sigma,
            m.physics.dt.capillary
        );
    }
    if m.particles.heat.is_some() {
        println!(
            "heat: Cleary-Monaghan conduction, temperature integrated; walls adiabatic unless given; heat.csv: {}",
            if m.heat_walls.is_empty() {
                "none (no wall exchanges heat)".to_string()
            } else {
                m.heat_walls
                    .iter()
                    .map(|w| w.name.clone())
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        );
        for (i, s) in m.wall_schedules.iter().enumerate() {
            println!(
                "  wall temperature table {i}: {} points from t = {} s to {} s, {} K to {} K (held at the ends)",
                s.time.len(),
                s.time[0],
                s.time[s.time.len() - 1],
                s.value[0],
                s.value[s.value.len() - 1]
            );
        }
    }
    for l in &setup.lattices {
        let what = if l.kind == Kind::FLUID {
            "fluid"
        } else {
            "wall"
        };
        let spacing: Vec<String> = l
            .spacing
            .iter()
            .map(|s| format!("{:.4}", s / m.dp))
            .collect();
        println!(
            "{}: {} {what} particles, lattice spacing [{}] dp",
            l.key,
            l.particles,
            spacing.join(", ")
        );
    }
    for f in &setup.faces {
        println!(
            "{} face {}: at {:.6} m (requested {:.6} m, offset {:+.3} dp), first layer half a cell of {:.4} dp inside",
            f.key,
            f.face,
            f.effective,
            f.requested,
            f.offset() / m.dp,
            f.spacing / m.dp
        );
    }
    for p in &setup.probes {
        println!(
            "probe {}: reads the pressure at {:?} (each neighbour's carried there along the \
             hydrostatic gradient), sampled at {:?}, dry below a fluid fraction of {}",
            p.name, p.sensor, p.point, p.min_fraction
        );
        if p.averaged() {
            let face = match p.face.len() {
                0 => "at its centre".to_string(),
                n => format!("over {n} points of its face (dry ones at 0 Pa)"),
            };
            println!(
                "  {}_p_mean: {face}, over the {} s before each row",
                p.name, p.window
            );
        }
    }
    for g in &setup.gauges {
        println!(
            "gauge {}: at {:?} from {} to {} m",
            g.name,
            &g.base[..D - 1],
            g.bottom,
            g.top
        );
    }
    println!("defaults applied:");
    for (k, v) in &setup.defaults {
        println!("  {k} = {v}");
    }
    for w in &setup.warnings {
        println!("warning: {w}");
    }
    let mut sim = lahar_sim::simulation::Simulation::new(setup.model, Cpu::default());
    let limits = sim.initial_limits();
    let (term, lim) = limits.limiting();
    println!(
        "initial dt = {:.4e} s, limited by {term} (particle {})",
        lim.dt, lim.id
    );
    for (name, l) in limits.all() {
        println!("  {name} limit {:.4e} s", l.dt);
    }
    Ok(())
}

/// The form of thermal expansion a case takes, and what it makes of the case's temperatures.
fn print_expansion<const D: usize>(m: &lahar_sim::model::Model<D>, e: lahar_sim::model::Expansion) {
    use lahar_sim::model::ExpansionForm;
    let c = m.particles.core;
    let f = &m.particles.fields;
    let t = f.scalar(c.t);
    let (lo, hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &t| {
            (lo.min(t), hi.max(t))
        });
    let t_ref = e.reference_temperature;
    match e.form {
        ExpansionForm::Boussinesq => println!(
            "thermal expansion: Boussinesq, the buoyancy -beta (T - T_ref) g with T_ref = {t_ref} K; gravity acts through it alone (the uniform rho0 g is absorbed in the pressure) and the automatic c0 follows g beta dT"
        ),
        ExpansionForm::RestDensity => {
            println!(
                "thermal expansion: rest density rho0 (1 - alpha (T - T_ref)) in the equation of state, T_ref = {t_ref} K; B = rho0 c0^2 / gamma of the reference rho0 at every temperature; gravity acts whole"
            );
            for (i, fl) in m.fluids.iter().enumerate() {
                let eos = m.eos(i);
                let rest = |t: f64| eos.rest_at(t);
                println!(
                    "  fluid {}: rest density {:.6} kg/m^3 at {hi} K to {:.6} kg/m^3 at {lo} K (the particles' initial temperatures)",
                    fl.name,
                    rest(hi),
                    rest(lo)
                );
            }
        }
    }
}
