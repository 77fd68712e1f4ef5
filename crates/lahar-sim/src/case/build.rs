//! From a checked case file to a model, in stages: discretisation and domain, forces, fluids
//! by name, boundary model, size check, geometry to pieces (`pieces`), materials with their
//! sound speed, particles with hydrostatic initial density, the space, the physics terms, run
//! settings, probes and gauges, and the report of every default applied.

use super::Case;
use super::context::{AXES, Ctx, axis_index};
use super::error::CaseError;
use super::faces::{self, FacePlacement, Lattice};
use super::initial::Initial;
use super::pieces::{
    FluidNames, Frame, Piece, bounding_domain, check_wall_overlap, extent_along, pieces,
    resolve_overlaps, walls_outside,
};
use super::schema::{CaseFile, Formulation, InterfacePressure, KernelGradient, WallDissipation};
use super::sensors::{build_probes, gauges};
use super::sizing::{GIB, available_memory, bytes_per_particle, estimate_count};
use super::thermal;
use crate::geometry::{Region, face};
use crate::heat::WallSchedule;
use crate::materials::{Fluid, WallHeat};
use crate::model::{
    ArtificialViscosity, DensityDiffusion, DtCoefficients, ExpansionForm, Interface, LeavingPolicy,
    Model, NumberDensity, Physics, SealedVolume, Shifting, Summed, search_radius,
};
use crate::particles::{Kind, Particles};
use crate::probes::{Gauge, Probe};
use crate::space::Space;
use crate::vector::{Vector, dot, norm};
use lahar_physics::eos::{Eos, cole_density};
use lahar_physics::kernel::{KernelConsts, wendland_w};
use lahar_physics::timestep::capillary_limit;
use std::collections::HashMap;
use std::path::Path;

/// A fluid's initial temperature (K) where the case gives none.
pub(super) const DEFAULT_TEMPERATURE: f64 = 293.15;

/// Run-time settings of a case besides the model.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    pub end_time: f64,
    pub vtu_interval: f64,
    pub probe_interval: f64,
    pub diagnostics_interval: f64,
}

/// Everything a case builds into.
pub struct Setup<const D: usize> {
    pub model: Model<D>,
    pub run: RunSettings,
    pub probes: Vec<Probe<D>>,
    pub gauges: Vec<Gauge<D>>,
    /// Every value that was not written in the case file, as (key, value used).
    pub defaults: Vec<(String, String)>,
    pub warnings: Vec<String>,
    /// Each `[[geometry]]` entry's particles and lattice spacing (after fluid overlaps
    /// are resolved).
    pub lattices: Vec<Lattice>,
    /// Where each plane wall face lies, measured on the particles, against the case file.
    pub faces: Vec<FacePlacement>,
    /// The solid regions of the walls (behind their no-slip planes).
    pub walls: Vec<Region<D>>,
    /// Estimated memory of the run, bytes.
    pub memory_bytes: usize,
}

/// The boundary model's resolved options.
struct Boundary {
    layers: u32,
    thickness: f64,
    clamp: bool,
    sealed: bool,
}

pub fn build<const D: usize>(case: &Case) -> Result<Setup<D>, CaseError> {
    let f: &CaseFile = &case.file;
    let mut cx = Ctx {
        loc: case.locator(),
        defaults: Vec::new(),
    };
    let mut warnings = Vec::new();
    let (dp, h) = discretisation(&mut cx, f)?;
    let (kernel, measured_gradient) = kernel::<D>(&mut cx, f, dp, h);
    let (given_domain, periodic) = domain::<D>(&cx, f)?;
    let (gravity, body_force) = forces::<D>(&mut cx, f)?;
    let names = fluid_names(&cx, f)?;
    let boundary = boundary(&mut cx, f, dp, h)?;
    let bytes_per_particle = check_size::<D>(&cx, f, dp, h, boundary.thickness)?;
    let frame = Frame {
        dp,
        thickness: boundary.thickness,
        layers: boundary.layers,
        domain: given_domain,
        periodic,
        fluids: &names,
    };
    let mut pieces = pieces(&cx, &f.geometry, &frame)?;
    check_wall_overlap(&cx, &pieces, dp)?;
    let faces = faces::placements(&pieces, &periodic);
    let walls: Vec<Region<D>> = pieces
        .iter()
        .filter(|p| p.kind == Kind::WALL)
        .flat_map(|p| p.solid.iter().cloned())
        .collect();
    let (dmin, dmax) = match given_domain {
        Some(d) => d,
        None => {
            let d = bounding_domain(&pieces, &periodic, 2.0 * h);
            cx.defaults
                .push(("domain.min".into(), format!("{:?}", d.0)));
            cx.defaults
                .push(("domain.max".into(), format!("{:?}", d.1)));
            d
        }
    };
    for i in walls_outside(&pieces, (&dmin, &dmax), &periodic) {
        warnings.push(format!(
            "{}: wall particles of geometry[{i}] lie outside the domain: fluid that reaches them is removed as having left it (without [domain] min and max the domain holds every wall, plus 2h)",
            case.path.display()
        ));
    }
    resolve_overlaps(&cx, &mut pieces)?;
    let lattices = faces::lattices(&pieces);
    let fluid_count: usize = pieces
        .iter()
        .filter(|p| p.kind == Kind::FLUID)
        .map(|p| p.points.len())
        .sum();
    if fluid_count == 0 {
        return Err(cx.err(
            "geometry",
            "no fluid particles: add a fluid_box (or a shape with `fluid`) outside every solid",
        ));
    }
    let g_norm = norm(&gravity);
    let up: Vector<D> = if g_norm > 0.0 {
        std::array::from_fn(|k| -gravity[k] / g_norm)
    } else {
        [0.0; D]
    };
    let initial = Initial::evaluate(&cx, f, &pieces)?;
    let spans: Vec<(f64, f64)> = (0..f.fluids.len() as u32)
        .map(|i| {
            let (lo, _, hi) = initial.temperature_span(&pieces, i).unwrap_or((
                DEFAULT_TEMPERATURE,
                DEFAULT_TEMPERATURE,
                DEFAULT_TEMPERATURE,
            ));
            (lo, hi)
        })
        .collect();
    let expansion = thermal::expansion(&mut cx, f, &spans, &case.path, &mut warnings)?;
    let boussinesq = expansion
        .as_ref()
        .filter(|e| e.form.form == ExpansionForm::Boussinesq);
    // Under the Boussinesq form gravity acts as the buoyancy `g beta dT` alone: the sound
    // speed follows that, and the fluid starts without a hydrostatic profile.
    let (g_seen, g_hydrostatic) = match boussinesq {
        Some(b) => (gravity.map(|g| g * b.expanded), 0.0),
        None => (gravity, g_norm),
    };
    let (fluids, diffusion) = materials(
        &mut cx,
        case,
        &pieces,
        &up,
        norm(&g_seen),
        &g_seen,
        &body_force,
        dp,
        &mut warnings,
        boussinesq.is_some(),
        &initial,
    )?;
    let mut physics = physics(
        &mut cx,
        f,
        gravity,
        body_force,
        diffusion,
        boundary.clamp,
        measured_gradient,
    )?;
    physics.expansion = expansion.map(|e| e.form);
    (physics.interfaces, physics.dt.capillary) = interfaces(&mut cx, f, &fluids, h)?;
    let eos: Vec<_> = fluids
        .iter()
        .map(|fl| fl.eos(physics.rest_expansion(fl)))
        .collect();
    let (mut particles, compressions) =
        particles::<D>(&pieces, &fluids, &eos, &initial, &up, g_hydrostatic);
    initial_density_positive::<D>(&cx, &particles, &eos)?;
    warnings.extend(compression_warnings(&case.path, &fluids, &compressions));
    let conducts = fluids.iter().any(|fl| fl.thermal.is_some());
    let nusselt = thermal::nusselt_flux(&mut cx, f, &fluids)?;
    let walls_heat = thermal::wall_heat::<D>(&cx, &f.geometry, conducts, nusselt, &mut warnings)?;
    if conducts {
        thermal_walls::<D>(&mut particles, &walls_heat.pieces, &walls_heat.schedules);
    }
    let space = space(&cx, &particles, dmin, dmax, periodic, h)?;
    physics.shifting = shifting(&mut cx, f, &fluids)?;
    if physics.shifting.is_some() {
        particles.enable_shift();
    }
    if !physics.interfaces.is_empty() {
        particles.enable_surface();
    }
    if fluids.len() > 1 {
        particles.enable_fluid_walls(fluids.len());
    }
    let max_fraction = cx.default_f64("leaving.max_fraction", f.leaving.max_fraction, 0.05);
    cx.non_negative("leaving.max_fraction", max_fraction)?;
    let run = run_settings(&mut cx, f)?;
    let probes = build_probes::<D>(&mut cx, f, h, dp, &dmin, &dmax)?;
    let gauges = gauges::<D>(&cx, f, dp)?;
    let total = particles.len();
    let initial_fluid = particles.count_kind(Kind::FLUID);
    let mut model = Model {
        particles,
        fluids,
        dp,
        kernel,
        space,
        physics,
        leaving: LeavingPolicy { max_fraction },
        initial_fluid,
        heat_walls: walls_heat.exchanging,
        wall_schedules: walls_heat.schedules,
        scheduled_temperatures: Vec::new(),
    };
    if boundary.sealed {
        fills_a_closed_box(
            &cx,
            &model,
            ("boundary.sealed", "a sealed box"),
            FULL_NEIGHBOURHOOD,
        )?;
        let round32 = |v: f64| v as f32 as f64;
        let expands = model
            .fluids
            .iter()
            .any(|fl| model.physics.rest_expansion(fl).0 != 0.0);
        let sealed = SealedVolume {
            volume: Summed {
                host: fluid_volume(&model.particles, |v| v),
                device: fluid_volume(&model.particles, round32),
            },
            rest: expands.then(|| Summed {
                host: model.rest_volume(|v| v),
                device: model.rest_volume(round32),
            }),
        };
        model.physics.sealed = Some(sealed);
    }
    if model.physics.reference_pressure != 0.0 {
        // The missing neighbours of a free surface stand for a pressure of zero in the
        // pressure term, and measured from a reference for minus it.
        fills_a_closed_box(
            &cx,
            &model,
            ("boundary.reference_pressure", "a reference pressure"),
            UNCUT_NEIGHBOURHOOD,
        )?;
    }
    model.schedule_walls(0.0);
    if let Some(heat) = model.particles.heat {
        // The thermal energy and limit of the initial state read them before any pass.
        crate::passes::viscosity::heat_properties(&mut model, heat);
    }
    Ok(Setup {
        model,
        run,
        probes,
        gauges,
        defaults: cx.defaults,
        warnings,
        lattices,
        faces,
        walls,
        memory_bytes: total * bytes_per_particle,
    })
}

/// The least kernel sum `dp^D sum_b W_ab` (walls included, the particle's own term too) of a
/// fluid particle in a sealed box: 1.004 inside the lattice at h = 1.6 dp; 0.79 on the top
/// row of `hydrostatic_2d`'s free surface, less at its corners.
const FULL_NEIGHBOURHOOD: f64 = 0.9;

/// The least kernel sum, as [`FULL_NEIGHBOURHOOD`], that a reference pressure needs: what it
/// must not meet is a free surface (0.79 or less), while where two fluids' lattices meet at a
/// seam the sum may read 0.88 (`laplace_drop_3d` at 0.87 of its spacing).
const UNCUT_NEIGHBOURHOOD: f64 = 0.85;

/// That the fluid fills a closed box: no fluid particle's neighbourhood is cut by a free
/// surface (or by an open side), whose volume a sealed box's fluid volume would not include,
/// and whose pressure a reference pressure would misplace: no kernel sum below `bar`. `key`
/// and `what` name the setting that needs it.
fn fills_a_closed_box<const D: usize>(
    cx: &Ctx,
    model: &Model<D>,
    (key, what): (&str, &str),
    bar: f64,
) -> Result<(), CaseError> {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, kind) = (f.vector::<D>(c.x), f.ints(c.kind));
    let k = model.kernel;
    // The lists want the particles in cell order, which they take only at the run's start.
    let cells = crate::neighbours::cells_of(&model.space, x);
    let mut order: Vec<usize> = (0..f.len()).collect();
    order.sort_by_key(|&i| cells[i]);
    let sorted: Vec<Vector<D>> = order.iter().map(|&i| x[i]).collect();
    let lists = crate::neighbours::build(&model.space, &sorted, 2.0 * k.h, |a| {
        kind[order[a]] == Kind::FLUID
    });
    // Each particle counts as the lattice's cell: whether the box is full is a question of
    // where particles are, not of their volumes (at several rest densities a wall's stored
    // volume is not the one each fluid sees).
    let cell = model.dp.powi(D as i32);
    let shepard = |a: usize| {
        let own = wendland_w(0.0, k.w_norm);
        cell * (own
            + lists
                .of(a)
                .iter()
                .map(|&b| {
                    let r = model.space.delta(&sorted[a], &sorted[b as usize]);
                    wendland_w(norm(&r) / k.h, k.w_norm)
                })
                .sum::<f64>())
    };
    let least = (0..f.len())
        .filter(|&a| kind[order[a]] == Kind::FLUID)
        .map(|a| (shepard(a), order[a]))
        .min_by(|p, q| p.0.total_cmp(&q.0));
    match least {
        Some((s, a)) if s < bar => Err(cx.err(
            key,
            format!(
                "the fluid does not fill a closed box: the fluid particle at {:?} has {s:.3} of a full neighbourhood (at a free surface or an open side it is 0.8 or less; {what} needs at least {bar} everywhere)",
                x[a]
            ),
        )),
        _ => Ok(()),
    }
}

/// `sum mass(m) / rho` over the fluid particles.
fn fluid_volume(particles: &Particles, mass: impl Fn(f64) -> f64) -> f64 {
    let c = particles.core;
    let f = &particles.fields;
    let (m, rho, kind) = (f.scalar(c.m), f.scalar(c.rho), f.ints(c.kind));
    (0..particles.len())
        .filter(|&i| kind[i] == Kind::FLUID)
        .map(|i| mass(m[i]) / rho[i])
        .sum()
}

/// `dp` and `h`.
fn discretisation(cx: &mut Ctx, f: &CaseFile) -> Result<(f64, f64), CaseError> {
    let dp = cx.positive("particles.dp", f.particles.dp)?;
    let h_factor = cx.default_f64("particles.h_factor", f.particles.h_factor, 1.3);
    if !(1.0..=3.0).contains(&h_factor) {
        return Err(cx.err(
            "particles.h_factor",
            format!("must lie in [1, 3], found {h_factor}"),
        ));
    }
    Ok((dp, h_factor * dp))
}

/// The kernel at the start, and whether its gradient is renormalised as the run measures it.
fn kernel<const D: usize>(cx: &mut Ctx, f: &CaseFile, dp: f64, h: f64) -> (KernelConsts, bool) {
    let plain = KernelConsts::new(D, h);
    let gradient = f.particles.kernel_gradient.unwrap_or_else(|| {
        cx.defaults
            .push(("particles.kernel_gradient".into(), "\"measured\"".into()));
        KernelGradient::Measured
    });
    match gradient {
        KernelGradient::Measured => (plain.normalised_on_lattice(D, dp), true),
        KernelGradient::Lattice => (plain.normalised_on_lattice(D, dp), false),
        KernelGradient::Plain => (plain, false),
    }
}

/// The domain the case file gives (if any) and its periodic axes.
type Domain<const D: usize> = (Option<(Vector<D>, Vector<D>)>, [bool; D]);

fn domain<const D: usize>(cx: &Ctx, f: &CaseFile) -> Result<Domain<D>, CaseError> {
    let given = match (&f.domain.min, &f.domain.max) {
        (Some(min), Some(max)) => Some(cx.ordered_box::<D>("domain", min, max)?),
        (None, None) => None,
        _ => {
            return Err(cx.err(
                "domain",
                "give both min and max, or neither (the geometry's bounds plus 2h)",
            ));
        }
    };
    let mut periodic = [false; D];
    for (i, a) in f.domain.periodic.iter().enumerate() {
        let k = axis_index(a, D).ok_or_else(|| {
            cx.err(
                &format!("domain.periodic[{i}]"),
                format!(
                    "unknown axis `{a}` (use x, y{})",
                    if D == 3 { ", z" } else { "" }
                ),
            )
        })?;
        periodic[k] = true;
    }
    Ok((given, periodic))
}

/// Gravity and the body force.
fn forces<const D: usize>(cx: &mut Ctx, f: &CaseFile) -> Result<(Vector<D>, Vector<D>), CaseError> {
    let gravity: Vector<D> = match &f.forces.gravity {
        Some(g) => cx.vector("forces.gravity", g)?,
        None => {
            let mut g = [0.0; D];
            g[D - 1] = -9.81;
            cx.defaults
                .push(("forces.gravity".into(), format!("{g:?}")));
            g
        }
    };
    let body_force: Vector<D> = match &f.forces.body_force {
        Some(b) => cx.vector("forces.body_force", b)?,
        None => [0.0; D],
    };

    Ok((gravity, body_force))
}

/// The fluids by name (each once), their densities checked.
fn fluid_names<'a>(cx: &Ctx, f: &'a CaseFile) -> Result<FluidNames<'a>, CaseError> {
    if f.fluids.is_empty() {
        return Err(cx.err("fluid", "at least one [[fluid]] is needed"));
    }
    let mut names: HashMap<&str, u32> = HashMap::new();
    for (i, fl) in f.fluids.iter().enumerate() {
        if names.insert(fl.name.as_str(), i as u32).is_some() {
            return Err(cx.err(
                &format!("fluid[{i}].name"),
                format!("fluid `{}` is defined twice", fl.name),
            ));
        }
        cx.positive(&format!("fluid[{i}].rho0"), fl.rho0)?;
    }
    Ok(FluidNames { ids: names })
}

fn boundary(cx: &mut Ctx, f: &CaseFile, dp: f64, h: f64) -> Result<Boundary, CaseError> {
    let model_name = f.boundary.model.clone().unwrap_or_else(|| {
        cx.defaults.push(("boundary.model".into(), "adami".into()));
        "adami".into()
    });
    if model_name != "adami" {
        return Err(cx.err(
            "boundary.model",
            format!("unknown boundary model `{model_name}` (available: adami)"),
        ));
    }
    // Tolerance: 2h/dp = 3 must not round up to 4 layers through 3.0000000000000004.
    let min_layers = (2.0 * h / dp - 1e-9).ceil() as u32;
    let layers = match f.boundary.layers {
        Some(l) if l < min_layers => {
            return Err(cx.err("boundary.layers", format!("{l} layers do not cover the kernel support 2h = {:.4} m: at least {min_layers}", 2.0 * h)));
        }
        Some(l) => l,
        None => {
            cx.defaults
                .push(("boundary.layers".into(), min_layers.to_string()));
            min_layers
        }
    };
    let thickness = layers as f64 * dp;
    let sealed = f.boundary.sealed.unwrap_or(false);
    let clamp = f.boundary.clamp_pressure.unwrap_or_else(|| {
        cx.defaults
            .push(("boundary.clamp_pressure".into(), (!sealed).to_string()));
        !sealed
    });
    if sealed && clamp {
        return Err(cx.err(
            "boundary.clamp_pressure",
            "a sealed box's walls must be able to pull as well as push: its pressure level may fall below zero",
        ));
    }
    Ok(Boundary {
        layers,
        thickness,
        clamp,
        sealed,
    })
}

/// Counts the particles first, so that a case too large for memory fails before allocating;
/// returns the memory per particle.
fn check_size<const D: usize>(
    cx: &Ctx,
    f: &CaseFile,
    dp: f64,
    h: f64,
    thickness: f64,
) -> Result<usize, CaseError> {
    let estimate: usize = f
        .geometry
        .iter()
        .map(|s| estimate_count::<D>(s, dp, thickness))
        .sum();
    let bytes_per_particle = bytes_per_particle(D, h, dp);
    let memory_bytes = estimate.saturating_mul(bytes_per_particle);
    if let Some(avail) = available_memory()
        && memory_bytes as f64 > 0.8 * avail as f64
    {
        return Err(cx.err(
            "particles.dp",
            format!(
                "about {estimate} particles would need {:.1} GiB, more than the {:.1} GiB this machine has available: use a larger dp",
                memory_bytes as f64 / GIB,
                avail as f64 / GIB
            ),
        ));
    }

    Ok(bytes_per_particle)
}

/// The fluids' materials, with the sound speed of each (PHYSICS.md §2) from the fluid height
/// and extent of the pieces, and the density diffusion term.
#[allow(clippy::too_many_arguments)]
fn materials<const D: usize>(
    cx: &mut Ctx,
    case: &Case,
    pieces: &[Piece<D>],
    up: &Vector<D>,
    g_norm: f64,
    gravity: &Vector<D>,
    body_force: &Vector<D>,
    dp: f64,
    warnings: &mut Vec<String>,
    boussinesq: bool,
    initial: &Initial<D>,
) -> Result<(Vec<Fluid>, Option<DensityDiffusion>), CaseError> {
    let f = &case.file;
    let column = pieces
        .iter()
        .filter(|p| p.kind == Kind::FLUID)
        .map(|p| extent_along(&p.points, up, dp))
        .fold(0.0, f64::max);
    let largest_extent = pieces
        .iter()
        .filter(|p| p.kind == Kind::FLUID)
        .flat_map(|p| {
            (0..D).map(|k| {
                extent_along(
                    &p.points,
                    &std::array::from_fn(|j| if j == k { 1.0 } else { 0.0 }),
                    dp,
                )
            })
        })
        .fold(0.0, f64::max);
    let accel = norm(&std::array::from_fn::<f64, D, _>(|k| {
        gravity[k] + body_force[k]
    }));
    let delta = cx.default_f64("density_diffusion.delta", f.density_diffusion.delta, 0.1);
    cx.non_negative("density_diffusion.delta", delta)?;
    let key = "density_diffusion.hydrostatic_correction";
    let hydrostatic_correction = match (f.density_diffusion.hydrostatic_correction, boussinesq) {
        (Some(true), true) => {
            return Err(cx.err(
                key,
                "under the Boussinesq form the fluid has no hydrostatic density profile to correct for: leave it out",
            ));
        }
        (Some(given), _) => given,
        (None, _) => {
            cx.defaults.push((key.into(), (!boussinesq).to_string()));
            !boussinesq
        }
    };
    let mut fluids = Vec::new();
    for (i, fl) in f.fluids.iter().enumerate() {
        let key = format!("fluid[{i}]");
        let gamma = cx.default_f64(&format!("{key}.gamma"), fl.gamma, 7.0);
        if gamma.is_nan() || gamma < 1.0 {
            return Err(cx.err(
                &format!("{key}.gamma"),
                format!("must be at least 1, found {gamma}"),
            ));
        }
        let rheology = super::rheology::rheology(cx, &key, fl)?;
        // A fluid whose temperature varies is sized at its mean.
        let temperature = match initial.temperature_span(pieces, i as u32) {
            Some((_, mean, _)) => mean,
            None => {
                cx.defaults.push((
                    format!("{key}.temperature"),
                    format!("{DEFAULT_TEMPERATURE}"),
                ));
                DEFAULT_TEMPERATURE
            }
        };
        let temperature = cx.positive(&format!("{key}.temperature"), temperature)?;
        let u = match f.sound_speed.velocity {
            Some(u) => cx.positive("sound_speed.velocity", u)?,
            None if g_norm > 0.0 => (2.0 * g_norm * column).sqrt(),
            None if fl.c0.is_some() => 0.0,
            None if initial.fastest(pieces, i as u32) > 0.0 => 0.0,
            None => {
                return Err(cx.err(
                    "sound_speed.velocity",
                    "the automatic c0 needs the expected velocity when there is no gravity (driven flows): set [sound_speed] velocity, or the fluid's c0",
                ));
            }
        };
        // The flow is expected at least as fast as it starts.
        let u = u.max(initial.fastest(pieces, i as u32));
        let length = match f.sound_speed.length {
            Some(l) => cx.positive("sound_speed.length", l)?,
            None if g_norm > 0.0 => column,
            None => largest_extent,
        };
        let d = 0.01;
        // The viscosity of the flow at its characteristic shear rate U / L.
        let nu = rheology.viscosity(u / length, temperature) / fl.rho0;
        let auto_c0 = (10.0 * u)
            .max((nu * u / (length * d)).sqrt())
            .max((accel * length / d).sqrt());
        let c0 = match fl.c0 {
            Some(c0) => {
                let c0 = cx.positive(&format!("{key}.c0"), c0)?;
                if c0 < auto_c0 {
                    warnings.push(format!(
                        "{}: fluid `{}`: c0 = {c0} m/s is below {auto_c0:.3} m/s, the value that keeps density variations near 1 % (PHYSICS.md §2)",
                        case.path.display(),
                        fl.name
                    ));
                }
                c0
            }
            None => {
                cx.defaults.push((
                    format!("{key}.c0"),
                    format!("{auto_c0:.4} (automatic: U = {u:.4} m/s, L = {length:.4} m)"),
                ));
                auto_c0
            }
        };
        fluids.push(Fluid {
            name: fl.name.clone(),
            rho0: fl.rho0,
            gamma,
            c0,
            rheology,
            temperature,
            thermal: thermal::fluid_thermal(cx, &key, fl)?,
        });
    }
    share_stiffness(cx, f, &mut fluids);
    let named: Vec<_> = fluids
        .iter()
        .map(|fl| (fl.name.clone(), fl.thermal.clone()))
        .collect();
    thermal::check_all_conduct(cx, &named)?;

    Ok((
        fluids,
        (delta > 0.0).then_some(DensityDiffusion {
            delta,
            hydrostatic_correction,
        }),
    ))
}

/// Several fluids share one stiffness `B = rho0 c0^2 / gamma`, the largest their own sound
/// speeds ask for: each fluid without a given `c0` takes `sqrt(gamma B / rho0)`, so that
/// the pressure a relative compression gives is the same on both sides of an interface
/// (the paper's multi-fluid WCSPH; air with gamma 1.4 then gets the larger c0). With the
/// Riemann interface pressure they share one sound speed instead, the largest of theirs
/// (Rezavand et al. 2020): air is then as slow as water, and no longer sets the time step.
/// A given `c0` is kept, and counts towards either.
fn share_stiffness(cx: &mut Ctx, f: &CaseFile, fluids: &mut [Fluid]) {
    if fluids.len() < 2 {
        return;
    }
    let one_speed = f.multifluid.interface_pressure == Some(InterfacePressure::Riemann);
    let b = fluids.iter().map(Fluid::stiffness).fold(0.0, f64::max);
    let c = fluids.iter().map(|fl| fl.c0).fold(0.0, f64::max);
    for (i, fl) in fluids.iter_mut().enumerate() {
        if f.fluids[i].c0.is_some() {
            continue;
        }
        let shared = if one_speed {
            fl.c0 = c;
            "the fluids' one sound speed, for the Riemann interface pressure".to_string()
        } else {
            fl.c0 = (fl.gamma * b / fl.rho0).sqrt();
            format!("the fluids' shared B = {b:.4e} Pa")
        };
        let key = format!("fluid[{i}].c0");
        if let Some(entry) = cx.defaults.iter_mut().find(|(k, _)| *k == key) {
            entry.1 = format!("{:.4} ({shared})", fl.c0);
        }
    }
}

/// The particles of the pieces, with the initial density of their hydrostatic pressure (below
/// each fluid piece's free surface with one fluid, under the weight of the fluids above in each
/// particle's column with several: [`layered_pressures`]) and of the pressure the case adds. Under the rest-density form of thermal
/// expansion a fluid particle's mass and density start from its rest density at its initial
/// temperature.
fn particles<const D: usize>(
    pieces: &[Piece<D>],
    fluids: &[Fluid],
    eos: &[Eos<f64>],
    initial: &Initial<D>,
    up: &Vector<D>,
    g_norm: f64,
) -> (Particles, Vec<f64>) {
    let mut particles = Particles::new(D);
    if fluids.iter().any(|f| f.rheology.needs_shear_rate()) {
        particles.enable_shear_rate();
    }
    let total: usize = pieces.iter().map(|p| p.points.len()).sum();
    particles.fields.resize(total);
    let c = particles.core;
    let mut rests = Vec::with_capacity(total);
    let mut i = 0;
    for (piece, p) in pieces.iter().enumerate() {
        let volume: f64 = p.spacing.iter().product();
        let (mat, e) = (&fluids[p.fluid as usize], &eos[p.fluid as usize]);
        for (point, x) in p.points.iter().enumerate() {
            let fl = &mut particles.fields;
            fl.vector_mut::<D>(c.x)[i] = *x;
            let t = initial.temperature(piece, point).unwrap_or(mat.temperature);
            let rest = if p.kind == Kind::FLUID {
                e.rest_at(t)
            } else {
                e.rho0
            };
            rests.push(rest);
            fl.scalar_mut(c.m)[i] = rest * volume;
            fl.scalar_mut(c.t)[i] = t;
            fl.vector_mut::<D>(c.v)[i] = initial.velocity(piece, point);
            fl.ints_mut(c.id)[i] = i as u32;
            fl.ints_mut(c.kind)[i] = p.kind;
            fl.ints_mut(c.fluid)[i] = p.fluid;
            fl.ints_mut(c.piece)[i] = piece as u32;
            fl.ints_mut(c.face)[i] = p.surface.face(x);
            fl.vector_mut::<D>(c.normal)[i] = p.surface.normal(x);
            fl.scalar_mut(c.depth)[i] = p.surface.depth(x);
            i += 1;
        }
    }
    let pressures = if g_norm == 0.0 {
        vec![0.0; total]
    } else if fluids.len() > 1 {
        layered_pressures(pieces, &rests, up, g_norm)
    } else {
        piece_pressures(pieces, eos, up, g_norm)
    };
    let mut i = 0;
    let mut compressions = vec![0.0f64; fluids.len()];
    for (piece, p) in pieces.iter().enumerate() {
        let e = &eos[p.fluid as usize];
        for point in 0..p.points.len() {
            let pressure = pressures[i] + initial.pressure(piece, point);
            let rho = &mut particles.fields.scalar_mut(c.rho)[i];
            *rho = if p.kind == Kind::FLUID && pressure != 0.0 {
                cole_density(pressure, rests[i], e.stiffness, e.gamma)
            } else {
                rests[i]
            };
            if p.kind == Kind::FLUID {
                let most = &mut compressions[p.fluid as usize];
                *most = most.max((*rho / rests[i] - 1.0).abs());
            }
            i += 1;
        }
    }
    (particles, compressions)
}

/// The largest relative compression of a fluid's initial pressure beyond which the case is
/// warned: weakly compressible SPH keeps density variations near 1 % (PHYSICS.md §2), and a
/// light fluid given a heavy one's sound speed (the Riemann interface pressure) carries a
/// pressure `p` at a compression `p / (rho0 c0^2)` a thousand times the heavy one's. Gas
/// sharing water's stiffness under a water column is compressed five times more than the
/// water (gamma 1.4 against 7): the shipped bubbles' gas 3.8 % and 4.1 %.
const INITIAL_COMPRESSION: f64 = 0.05;

/// Warnings for fluids that their initial pressure (hydrostatic and given) compresses by more
/// than [`INITIAL_COMPRESSION`].
fn compression_warnings(path: &Path, fluids: &[Fluid], compressions: &[f64]) -> Vec<String> {
    fluids
        .iter()
        .zip(compressions)
        .filter(|(_, c)| **c > INITIAL_COMPRESSION)
        .map(|(fl, c)| {
            format!(
                "{}: fluid `{}`: its initial pressure changes its density by up to {:.1} % at c0 = {:.4} m/s, where weakly compressible SPH expects about 1 %: give it a larger c0",
                path.display(),
                fl.name,
                100.0 * c,
                fl.c0
            )
        })
        .collect()
}

/// A fluid particle's initial pressure at or below `-B` (a case's `pressure` too negative)
/// has no density: an error that names the fluid and the particle, not a zero density.
fn initial_density_positive<const D: usize>(
    cx: &Ctx,
    particles: &Particles,
    eos: &[Eos<f64>],
) -> Result<(), CaseError> {
    let (c, f) = (particles.core, &particles.fields);
    let (rho, kind, fluid, x) = (
        f.scalar(c.rho),
        f.ints(c.kind),
        f.ints(c.fluid),
        f.vector::<D>(c.x),
    );
    match (0..f.len()).find(|&i| kind[i] == Kind::FLUID && rho[i] <= 0.0) {
        None => Ok(()),
        Some(i) => {
            let fl = fluid[i] as usize;
            Err(cx.err(
                &format!("fluid[{fl}].pressure"),
                format!(
                    "the initial pressure of the particle at {:?} is at or below -B = {:.4e} Pa: the equation of state gives it no density",
                    x[i], -eos[fl].stiffness
                ),
            ))
        }
    }
}

/// Each fluid particle's hydrostatic pressure below its piece's free surface, `rho0 g depth`
/// (zero for a wall particle).
fn piece_pressures<const D: usize>(
    pieces: &[Piece<D>],
    eos: &[Eos<f64>],
    up: &Vector<D>,
    g_norm: f64,
) -> Vec<f64> {
    let mut out = Vec::new();
    for p in pieces {
        let half_cell_up: f64 = (0..D).map(|k| 0.5 * (up[k] * p.spacing[k]).abs()).sum();
        let top = p
            .points
            .iter()
            .map(|x| dot(x, up))
            .fold(f64::NEG_INFINITY, f64::max)
            + half_cell_up;
        let rho0 = eos[p.fluid as usize].rho0;
        out.extend(p.points.iter().map(|x| {
            if p.kind == Kind::FLUID {
                rho0 * g_norm * (top - dot(x, up))
            } else {
                0.0
            }
        }));
    }
    out
}

/// Each fluid particle's hydrostatic pressure under the fluid above it in its column (a
/// lattice cell wide, across pieces): `g sum_j rho_j s_j` over the particles above it, `s_j`
/// their lattice spacing up, plus half its own cell, so that layers of several fluids start
/// in equilibrium with the pressure continuous across each interface. Zero for a wall
/// particle.
fn layered_pressures<const D: usize>(
    pieces: &[Piece<D>],
    rests: &[f64],
    up: &Vector<D>,
    g_norm: f64,
) -> Vec<f64> {
    let mut fluid = Vec::new();
    let mut i = 0;
    for p in pieces {
        let s_up: f64 = (0..D).map(|k| (up[k] * p.spacing[k]).abs()).sum();
        for x in &p.points {
            if p.kind == Kind::FLUID {
                fluid.push((i, *x, s_up));
            }
            i += 1;
        }
    }
    let mut out = vec![0.0; i];
    let Some(&(_, origin, _)) = fluid.first() else {
        return out;
    };
    let dp = fluid.iter().map(|f| f.2).fold(f64::INFINITY, f64::min);
    let mut columns: std::collections::HashMap<Vec<i64>, Vec<(f64, usize, f64)>> =
        std::collections::HashMap::new();
    for &(i, x, s_up) in &fluid {
        let d: Vector<D> = std::array::from_fn(|k| x[k] - origin[k]);
        let height = dot(&d, up);
        let key = (0..D)
            .map(|k| ((d[k] - height * up[k]) / dp).round() as i64)
            .collect();
        columns.entry(key).or_default().push((height, i, s_up));
    }
    for column in columns.values_mut() {
        column.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut weight = 0.0;
        for &(_, i, s_up) in column.iter() {
            let layer = rests[i] * g_norm * s_up;
            out[i] = weight + 0.5 * layer;
            weight += layer;
        }
    }
    out
}

/// Registers heat conduction's fields and gives each wall particle the condition of its
/// piece's face (an isothermal wall's temperature is its own); a tank's corner takes the
/// face there that exchanges heat (`PieceHeat::corner_face`).
fn thermal_walls<const D: usize>(
    particles: &mut Particles,
    pieces: &[thermal::PieceHeat],
    schedules: &[WallSchedule],
) {
    let heat = particles.enable_heat();
    let c = particles.core;
    let f = &mut particles.fields;
    for i in 0..f.len() {
        if f.ints(c.kind)[i] != Kind::WALL {
            continue;
        }
        let piece = &pieces[f.ints(c.piece)[i] as usize];
        let x = f.vector::<D>(c.x)[i];
        if let Some((code, depth)) = piece.corner_face(&x, f.ints(c.face)[i]) {
            f.ints_mut(c.face)[i] = code;
            f.vector_mut::<D>(c.normal)[i] = face::box_normal(code, -1.0);
            f.scalar_mut(c.depth)[i] = depth;
        }
        let condition = piece.on(f.ints(c.face)[i]);
        let (code, temperature, flux) = condition.code();
        f.ints_mut(heat.wall)[i] = code;
        if let WallHeat::Scheduled(s) = condition {
            f.ints_mut(heat.schedule)[i] = s + 1;
            f.scalar_mut(c.t)[i] = schedules[s as usize].at(0.0);
        }
        f.scalar_mut(heat.flux)[i] = flux;
        if let Some(t) = temperature {
            f.scalar_mut(c.t)[i] = t;
        }
    }
}

/// The space: the domain, its periodic axes and the cell grid over every particle.
fn space<const D: usize>(
    cx: &Ctx,
    particles: &Particles,
    dmin: Vector<D>,
    dmax: Vector<D>,
    periodic: [bool; D],
    h: f64,
) -> Result<Space<D>, CaseError> {
    let c = particles.core;
    let (mut emin, mut emax) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for x in particles.fields.vector::<D>(c.x) {
        for k in 0..D {
            emin[k] = emin[k].min(x[k]);
            emax[k] = emax[k].max(x[k]);
        }
    }
    Space::new(dmin, dmax, periodic, emin, emax, search_radius(h)).map_err(|e| {
        cx.err(
            "domain.periodic",
            format!(
                "periodic axis {} is {} m long: it needs at least 3 cells of {:.4} m (the neighbour search radius {}h), found {}",
                AXES[e.axis], e.period, e.radius, 2.0 + crate::model::SKIN, e.cells
            ),
        )
    })
}

/// Particle shifting where the case has a `[shifting]` section; its `U` by default the fastest
/// fluid's `c0 / 10` (Sun's Mach number 0.1).
fn shifting(cx: &mut Ctx, f: &CaseFile, fluids: &[Fluid]) -> Result<Option<Shifting>, CaseError> {
    let Some(spec) = &f.shifting else {
        return Ok(None);
    };
    let fastest = fluids.iter().map(|fl| fl.c0).fold(0.0, f64::max);
    let velocity = cx.default_f64("shifting.velocity", spec.velocity, fastest / 10.0);
    cx.positive("shifting.velocity", velocity)?;
    Ok(Some(Shifting { velocity }))
}

/// The physics terms and their parameters.
fn physics<const D: usize>(
    cx: &mut Ctx,
    f: &CaseFile,
    gravity: Vector<D>,
    body_force: Vector<D>,
    density_diffusion: Option<DensityDiffusion>,
    clamp: bool,
    measured_gradient: bool,
) -> Result<Physics<D>, CaseError> {
    let conducts = f
        .fluids
        .iter()
        .any(|fl| fl.conductivity.is_some() || fl.thermal_diffusivity.is_some());
    let alpha = cx.default_f64(
        "artificial_viscosity.alpha",
        f.artificial_viscosity.alpha,
        0.0,
    );
    cx.non_negative("artificial_viscosity.alpha", alpha)?;
    let wall_factor = cx.default_f64(
        "artificial_viscosity.wall_factor",
        f.artificial_viscosity.wall_factor,
        1.0,
    );
    cx.non_negative("artificial_viscosity.wall_factor", wall_factor)?;
    let wall_normal_only = f.artificial_viscosity.walls.unwrap_or_else(|| {
        cx.defaults
            .push(("artificial_viscosity.walls".into(), "\"all\"".into()));
        WallDissipation::All
    }) == WallDissipation::Normal;
    let dt = DtCoefficients {
        force: cx.default_f64("time.force_coefficient", f.time.force_coefficient, 0.3),
        sound: cx.default_f64("time.sound_coefficient", f.time.sound_coefficient, 0.3),
        viscous: cx.default_f64(
            "time.viscous_coefficient",
            f.time.viscous_coefficient,
            0.125,
        ),
        thermal: match (conducts, f.time.thermal_coefficient) {
            (_, Some(c4)) => c4,
            (true, None) => cx.default_f64("time.thermal_coefficient", None, 0.1),
            (false, None) => 0.1,
        },
        capillary: f64::INFINITY,
    };
    for (k, v) in [
        ("time.force_coefficient", dt.force),
        ("time.sound_coefficient", dt.sound),
        ("time.viscous_coefficient", dt.viscous),
        ("time.thermal_coefficient", dt.thermal),
    ] {
        cx.positive(k, v)?;
    }
    let max_dev = cx.default_f64(
        "stability.max_density_deviation",
        f.stability.max_density_deviation,
        0.3,
    );
    cx.positive("stability.max_density_deviation", max_dev)?;
    let kernel_correction = f.particles.kernel_correction.unwrap_or_else(|| {
        cx.defaults
            .push(("particles.kernel_correction".into(), "false".into()));
        false
    });
    let reference_pressure = f.boundary.reference_pressure.unwrap_or(0.0);
    if !reference_pressure.is_finite() {
        return Err(cx.err(
            "boundary.reference_pressure",
            "must be a finite pressure (Pa)",
        ));
    }
    Ok(Physics {
        gravity,
        body_force,
        density_diffusion,
        artificial_viscosity: (alpha > 0.0).then_some(ArtificialViscosity {
            alpha,
            wall_factor,
            wall_normal_only,
        }),
        clamp_wall_pressure: clamp,
        sealed: None,
        reference_pressure,
        kernel_correction,
        measured_gradient,
        shifting: None,
        expansion: None,
        number_density: number_density(cx, f)?,
        interfaces: Vec::new(),
        dt,
        max_density_deviation: max_dev,
    })
}

/// The case's interfaces with surface tension, and the capillary limit: the least over them of
/// `C5 sqrt(rho_avg h^3 / (2 pi sigma))`, rho_avg their fluids' mean rest density.
fn interfaces(
    cx: &mut Ctx,
    f: &CaseFile,
    fluids: &[Fluid],
    h: f64,
) -> Result<(Vec<Interface>, f64), CaseError> {
    let mut out: Vec<Interface> = Vec::new();
    for (i, spec) in f.interfaces.iter().enumerate() {
        let key = |k: &str| format!("interface[{i}].{k}");
        let ids: Vec<u32> = spec
            .fluids
            .iter()
            .map(|name| {
                fluids
                    .iter()
                    .position(|fl| &fl.name == name)
                    .map(|p| p as u32)
                    .ok_or_else(|| cx.err(&key("fluids"), format!("no fluid named `{name}`")))
            })
            .collect::<Result<_, _>>()?;
        let [a, b] = ids[..] else {
            return Err(cx.err(
                &key("fluids"),
                "an interface is between two fluids: give two names",
            ));
        };
        if a == b {
            return Err(cx.err(
                &key("fluids"),
                "an interface is between two different fluids",
            ));
        }
        if let Some(other) = out
            .iter()
            .find(|o| o.fluids.contains(&a) || o.fluids.contains(&b))
        {
            return Err(cx.err(
                &key("fluids"),
                format!(
                    "a fluid has at most one interface with surface tension; `{}` and `{}` already have one",
                    fluids[other.fluids[0] as usize].name, fluids[other.fluids[1] as usize].name
                ),
            ));
        }
        let sigma = cx.positive(&key("surface_tension"), spec.surface_tension)?;
        out.push(Interface {
            fluids: [a, b],
            sigma,
        });
    }
    let c5 = if out.is_empty() {
        0.25
    } else {
        cx.default_f64(
            "time.capillary_coefficient",
            f.time.capillary_coefficient,
            0.25,
        )
    };
    cx.positive("time.capillary_coefficient", c5)?;
    let capillary = out
        .iter()
        .map(|i| {
            let rho_avg =
                0.5 * (fluids[i.fluids[0] as usize].rho0 + fluids[i.fluids[1] as usize].rho0);
            capillary_limit(c5, rho_avg, h, i.sigma)
        })
        .fold(f64::INFINITY, f64::min);
    Ok((out, capillary))
}

/// The number-density form, the default of a case of several fluids.
fn number_density(cx: &mut Ctx, f: &CaseFile) -> Result<Option<NumberDensity>, CaseError> {
    let spec = &f.multifluid;
    let several = f.fluids.len() > 1;
    let formulation = spec.formulation.unwrap_or_else(|| {
        if several {
            cx.defaults
                .push(("multifluid.formulation".into(), "\"number_density\"".into()));
            Formulation::NumberDensity
        } else {
            Formulation::Mass
        }
    });
    if formulation == Formulation::Mass {
        for (key, given) in [
            ("interface_repulsion", spec.interface_repulsion.is_some()),
            ("interface_pressure", spec.interface_pressure.is_some()),
        ] {
            if given {
                return Err(cx.err(
                    &format!("multifluid.{key}"),
                    format!("the {} belongs to the number-density formulation: leave it out or set `formulation = \"number_density\"`", key.replace('_', " ")),
                ));
            }
        }
        return Ok(None);
    }
    let key = "multifluid.interface_repulsion";
    let epsilon = cx.default_f64(key, spec.interface_repulsion, INTERFACE_REPULSION);
    cx.non_negative(key, epsilon)?;
    let pressure = spec.interface_pressure.unwrap_or_else(|| {
        cx.defaults
            .push(("multifluid.interface_pressure".into(), "\"own\"".into()));
        InterfacePressure::Own
    });
    Ok(Some(NumberDensity {
        interface_repulsion: epsilon,
        interface_pressure: pressure,
    }))
}

/// Grenier et al. (2009) give the repulsion as a small fraction of the pressure term; at a
/// hundredth it holds a sheared interface without opening a gap at one at rest.
const INTERFACE_REPULSION: f64 = 0.01;

fn run_settings(cx: &mut Ctx, f: &CaseFile) -> Result<RunSettings, CaseError> {
    let end = cx.positive("time.end", f.time.end)?;
    let run = RunSettings {
        end_time: end,
        vtu_interval: cx.default_f64("output.vtu_interval", f.output.vtu_interval, end / 50.0),
        probe_interval: cx.default_f64("output.probe_interval", f.output.probe_interval, 1e-3),
        diagnostics_interval: cx.default_f64(
            "output.diagnostics_interval",
            f.output.diagnostics_interval,
            end / 500.0,
        ),
    };
    cx.positive("output.vtu_interval", run.vtu_interval)?;
    cx.positive("output.probe_interval", run.probe_interval)?;
    cx.positive("output.diagnostics_interval", run.diagnostics_interval)?;

    Ok(run)
}
