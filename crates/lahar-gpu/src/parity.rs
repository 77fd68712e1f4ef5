//! CPU/GPU parity: one case stepped by the CPU backend (f64) and by another backend, the
//! fluid particles' positions, velocities and densities compared by id after N steps. The
//! tests run it on lavapipe; `lahar parity` runs it on any device (scripts/device-check.sh).

use lahar_sim::backend::{Backend, Cpu};
use lahar_sim::case::{self, Case};
use lahar_sim::model::Model;
use lahar_sim::particles::Kind;
use lahar_sim::simulation::Simulation;
use lahar_validate::poiseuille::{self, Analytic};
use std::fmt;

/// The shipped cases and sizes parity is checked on: (case, dp, steps). The Poiseuille
/// cases start from the analytic steady profile, so that the viscosity varies with the shear
/// rate from the first step (from rest it sits at its cap everywhere).
pub const CASES: [(&str, f64, usize); 7] = [
    ("dam_break_2d", 0.02, 300),
    ("two_layers", 0.05, 200),
    ("rayleigh_taylor", 0.04, 200),
    ("laplace_drop", 0.01, 200),
    ("dam_break_3d", 0.05, 60),
    ("poiseuille_bingham_2d", 1.0 / 16.0, 200),
    ("poiseuille_bingham_narrow", 1.0 / 16.0, 50),
];

/// Sets the fluid's velocity to the analytic steady profile of a plane Poiseuille case
/// (plates across the last axis, flow along the first).
fn steady_profile<const D: usize>(model: &mut Model<D>) {
    let z = D - 1;
    let (lo, gap) = poiseuille::plates(model);
    let analytic = Analytic::of_model(model);
    let c = model.particles.core;
    let f = &mut model.particles.fields;
    let kind = f.ints(c.kind).to_vec();
    let x = f.vector::<D>(c.x).to_vec();
    for (i, v) in f.vector_mut::<D>(c.v).iter_mut().enumerate() {
        if kind[i] == Kind::FLUID {
            v[0] = analytic.velocity(x[i][z] - lo - 0.5 * gap);
        }
    }
}

/// The bars. The device rounds every field but positions, densities and temperatures to f32
/// (relative 6e-8; those it keeps in f64, `kernels::integrate`) and sums pair terms in f32, and the
/// acoustic noise of a weakly compressible flow amplifies such differences step by step.
/// Measured on lavapipe for [`CASES`]: dam break 2-D after 300 steps (13 sorts on the device)
/// |dx| 9.7e-6 dp, |dv| 3.3e-6 of the peak speed, |drho| 1.0e-7 rho0, elapsed time 3.2e-8;
/// 3-D after 60 steps 1.2e-6 dp, 6.1e-6, 9.8e-8, 5.7e-8; Bingham Poiseuille from the steady
/// profile, 2-D after 200 steps 1.9e-9 dp, 4.0e-7, 1.9e-10, 4.0e-8, narrow 3-D after 50 steps
/// 1.4e-10 dp, 2.1e-7, 8.1e-12, 4.0e-8 (the 50 steps keep a minute of the test suite); the
/// multi-fluid cases' densities within 1.2e-7. With f32 densities the dam breaks' were 2.4e-7
/// and 1.8e-7, and `two_layers` with the shared interface pressure 1.8e-6, its volume 9.3e-7:
/// a step's change of a density (1e-8 of it where air's sound speed sets dt) was lost under
/// half an f32 ulp. The bars sit about ten times above the largest of these, and far below
/// what a wrong term, a lost neighbour or a mis-sorted cell gives (1e-2 and more).
pub const POSITION_BAR: f64 = 1e-4;
pub const VELOCITY_BAR: f64 = 2e-4;
pub const DENSITY_BAR: f64 = 1e-6;
pub const TIME_BAR: f64 = 2e-6;
/// The global diagnostics summed on the device (f64 sums of f32 fields): kinetic energy and
/// volume relative to the CPU's. Measured for [`CASES`]: at most 7.3e-6 (`two_layers`, whose
/// bar [`SEVERAL_FLUIDS_FACTOR`] widens) and 1.6e-8 (volume), each fluid's volume 2.8e-8.
pub const ENERGY_BAR: f64 = 5e-6;
pub const VOLUME_BAR: f64 = 2e-7;
/// What the velocity bar is multiplied by in a case of several fluids, whose kinetic-energy
/// bar is then twice that velocity bar (the energy goes as the square of the speeds).
/// A light fluid's acceleration beside a heavy one is the heavy fluid's pressure difference
/// over the light density: at 1:1000 the f32 rounding of water's pressure (6e-8 of 5 kPa)
/// over air's density is 0.01 m/s^2 over a particle spacing, 1e-4 m/s over the run. Measured
/// for `two_layers` after 200 steps: velocity 2.0e-4 of the peak speed, kinetic energy
/// 7.3e-6, where positions (2.6e-6 dp), densities (1.2e-7) and each fluid's volume (2.3e-8)
/// and centroid (2.5e-7 dp) keep their bars.
pub const SEVERAL_FLUIDS_FACTOR: f64 = 10.0;

/// Largest differences after `steps` steps: position (in dp), velocity (of the largest CPU
/// speed, or of `|g| t` where that is larger: a fluid at rest), density (of each particle's fluid's rho0), elapsed time (relative).
#[derive(Clone, Debug)]
pub struct Differences {
    pub case: String,
    pub dim: usize,
    pub particles: usize,
    pub steps: usize,
    pub time: f64,
    pub x: f64,
    pub v: f64,
    pub rho: f64,
    pub elapsed: f64,
    /// Relative differences of the kinetic energy (of that of the speed `|g| t` where the
    /// fluid is at rest) and the fluid volume (diagnostics).
    pub energy: f64,
    pub volume: f64,
    /// With several fluids, the largest relative difference of a fluid's volume and of its
    /// centroid (in dp) in the diagnostics; zero with one.
    pub fluid_volume: f64,
    pub centroid: f64,
    /// Whether the case has several fluids ([`SEVERAL_FLUIDS_FACTOR`]).
    pub several_fluids: bool,
    /// Sorts the other backend did on the device and on the host.
    pub sorts: (usize, usize),
}

impl Differences {
    /// Which bars are exceeded (empty when none).
    pub fn failures(&self) -> Vec<String> {
        let (velocity_bar, energy_bar) = if self.several_fluids {
            let v = VELOCITY_BAR * SEVERAL_FLUIDS_FACTOR;
            (v, 2.0 * v)
        } else {
            (VELOCITY_BAR, ENERGY_BAR)
        };
        [
            ("position", self.x, POSITION_BAR),
            ("velocity", self.v, velocity_bar),
            ("density", self.rho, DENSITY_BAR),
            ("elapsed time", self.elapsed, TIME_BAR),
            ("kinetic energy", self.energy, energy_bar),
            ("volume", self.volume, VOLUME_BAR),
            ("a fluid's volume", self.fluid_volume, VOLUME_BAR),
            ("a fluid's centroid", self.centroid, POSITION_BAR),
        ]
        .iter()
        .filter(|(_, d, bar)| d.is_nan() || d >= bar)
        .map(|(what, d, bar)| format!("{what} differs by {d:.3e} (bar {bar:.0e})"))
        .collect()
    }
}

impl fmt::Display for Differences {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ({}-D, {} particles, {} steps to t = {:.4e} s): max |dx| {:.2e} dp, |dv| {:.2e} of the peak speed, |drho| {:.2e} rho0, elapsed time {:.1e}, kinetic energy {:.1e}, volume {:.1e}, each fluid's volume {:.1e} and centroid {:.1e} dp; sorts on the device {}, on the host {}",
            self.case,
            self.dim,
            self.particles,
            self.steps,
            self.time,
            self.x,
            self.v,
            self.rho,
            self.elapsed,
            self.energy,
            self.volume,
            self.fluid_volume,
            self.centroid,
            self.sorts.0,
            self.sorts.1
        )
    }
}

/// Fluid positions, velocities and densities (of the fluid's rho0) by particle id.
fn by_id<const D: usize>(model: &Model<D>) -> Vec<(u32, [f64; D], [f64; D], f64)> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let mut out: Vec<_> = (0..f.len())
        .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
        .map(|i| {
            (
                f.ints(c.id)[i],
                f.vector::<D>(c.x)[i],
                f.vector::<D>(c.v)[i],
                f.scalar(c.rho)[i] / model.fluids[f.ints(c.fluid)[i] as usize].rho0,
            )
        })
        .collect();
    out.sort_by_key(|p| p.0);
    out
}

/// Steps `case` on the CPU and on `other`, `steps` times, and compares.
pub fn compare<const D: usize>(
    case: &Case,
    other: Box<dyn Backend<D>>,
    steps: usize,
) -> Result<Differences, String> {
    let poiseuille = case.name().starts_with("poiseuille");
    let setup = || {
        let mut model = case::build::<D>(case).map_err(|e| e.to_string())?.model;
        if poiseuille {
            steady_profile(&mut model);
        }
        Ok::<_, String>(model)
    };
    let mut cpu = Simulation::new(setup()?, Cpu::default());
    let mut dev = Simulation::new(setup()?, other);
    for _ in 0..steps {
        cpu.step().map_err(|e| format!("cpu: {e}"))?;
        dev.step()
            .map_err(|e| format!("{}: {e}", dev.backend.name()))?;
    }
    let (s_cpu, s_dev) = (
        cpu.backend.summary(&cpu.model),
        dev.backend.summary(&dev.model),
    );
    if s_cpu.fluid_particles != s_dev.fluid_particles {
        return Err(format!(
            "fluid count in the diagnostics: {} on the CPU, {} on {}",
            s_cpu.fluid_particles,
            s_dev.fluid_particles,
            dev.backend.name()
        ));
    }
    dev.backend.sync_host(&mut dev.model);
    if cpu.removed != dev.removed {
        return Err(format!(
            "particles removed: {} on the CPU, {} on {}",
            cpu.removed,
            dev.removed,
            dev.backend.name()
        ));
    }
    let (a, b) = (by_id(&cpu.model), by_id(&dev.model));
    if a.len() != b.len() || a.iter().zip(&b).any(|(p, q)| p.0 != q.0) {
        return Err("the fluid particles differ".into());
    }
    // Where the fluid stays at rest, its velocity is what is left of gravity against the
    // pressure gradient, and the f32 rounding of those two terms is measured against the
    // speed gravity alone gives over the run, `|g| t`: the kinetic energy too, against that
    // speed's.
    let peak = a
        .iter()
        .map(|p| p.2.iter().map(|v| v * v).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    let fallen = cpu
        .model
        .physics
        .gravity
        .iter()
        .map(|g| g * g)
        .sum::<f64>()
        .sqrt()
        * cpu.time;
    let speed = peak.max(fallen);
    let energy_scale = if fallen > peak {
        let c = cpu.model.particles.core;
        let f = &cpu.model.particles.fields;
        let mass: f64 = (0..f.len())
            .filter(|&i| f.ints(c.kind)[i] == Kind::FLUID)
            .map(|i| f.scalar(c.m)[i])
            .sum();
        0.5 * mass * fallen * fallen
    } else {
        s_cpu.kinetic_energy
    };
    let dp = cpu.model.dp;
    let (mut fluid_volume, mut centroid) = (0.0f64, 0.0f64);
    for (p, q) in s_cpu.fluids.iter().zip(&s_dev.fluids) {
        fluid_volume = fluid_volume.max((q.volume / p.volume - 1.0).abs());
        let dc: f64 = (0..D)
            .map(|k| (q.centroid[k] - p.centroid[k]).powi(2))
            .sum();
        centroid = centroid.max(dc.sqrt() / dp);
    }
    let mut d = Differences {
        case: case.name(),
        dim: D,
        particles: cpu.model.particles.len(),
        steps,
        time: cpu.time,
        x: 0.0,
        v: 0.0,
        rho: 0.0,
        elapsed: (dev.time / cpu.time - 1.0).abs(),
        energy: (s_dev.kinetic_energy - s_cpu.kinetic_energy).abs() / energy_scale,
        volume: (s_dev.volume / s_cpu.volume - 1.0).abs(),
        fluid_volume,
        centroid,
        several_fluids: cpu.model.fluids.len() > 1,
        sorts: dev.backend.sorts(),
    };
    for (p, q) in a.iter().zip(&b) {
        let dx = cpu.model.space.delta(&p.1, &q.1);
        d.x = d.x.max(dx.iter().map(|v| v * v).sum::<f64>().sqrt() / dp);
        let dv: f64 = (0..D)
            .map(|k| (p.2[k] - q.2[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        d.v = d.v.max(dv / speed);
        d.rho = d.rho.max((p.3 - q.3).abs());
    }
    Ok(d)
}
