//! From a checked case file to a model: geometry to particles (dp/2 convention, fluid inside
//! solids removed), materials with their sound speed, hydrostatic initial density, probes,
//! and the report of every default applied.

use super::Case;
use super::error::{CaseError, Locator};
use super::schema::{CaseFile, Shape};
use crate::geometry::{Region, fill, lattice_dims, tank_outer, tank_walls};
use crate::materials::Fluid;
use crate::model::{
    DensityDiffusion, DtCoefficients, LeavingPolicy, Model, Physics, search_radius,
};
use crate::particles::{Kind, Particles};
use crate::probes::{Gauge, Probe};
use crate::space::Space;
use crate::vector::{Vector, dot, from_slice, norm};
use lahar_physics::eos::cole_density;
use lahar_physics::kernel::KernelConsts;
use std::collections::HashMap;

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
    /// Estimated memory of the run, bytes.
    pub memory_bytes: usize,
}

/// Bytes of the neighbour list and sort keys per neighbour, beside the fields.
const BYTES_PER_NEIGHBOUR: usize = 4;

pub(super) struct Ctx<'a> {
    loc: Locator<'a>,
    pub(super) defaults: Vec<(String, String)>,
}

impl Ctx<'_> {
    pub(super) fn default_f64(&mut self, key: &str, given: Option<f64>, value: f64) -> f64 {
        given.unwrap_or_else(|| {
            self.defaults.push((key.to_string(), format!("{value}")));
            value
        })
    }

    pub(super) fn err(&self, key: &str, reason: impl Into<String>) -> CaseError {
        self.loc.at(key, reason)
    }

    fn vector<const D: usize>(&self, key: &str, v: &[f64]) -> Result<Vector<D>, CaseError> {
        if v.len() != D {
            return Err(self.err(
                key,
                format!("needs {D} components (dimension {D}), found {}", v.len()),
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(self.err(key, "components must be finite numbers"));
        }
        Ok(from_slice(v))
    }

    /// Centre and radius of a round shape.
    fn ball<const D: usize>(
        &self,
        key: &str,
        center: &[f64],
        radius: f64,
    ) -> Result<(Vector<D>, f64), CaseError> {
        Ok((
            self.vector::<D>(&format!("{key}.center"), center)?,
            self.positive(&format!("{key}.radius"), radius)?,
        ))
    }

    pub(super) fn positive(&self, key: &str, v: f64) -> Result<f64, CaseError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be positive, found {v}")))
        }
    }

    pub(super) fn non_negative(&self, key: &str, v: f64) -> Result<f64, CaseError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(key, format!("must be zero or positive, found {v}")))
        }
    }

    fn ordered_box<const D: usize>(
        &self,
        key: &str,
        min: &[f64],
        max: &[f64],
    ) -> Result<(Vector<D>, Vector<D>), CaseError> {
        let lo = self.vector::<D>(&format!("{key}.min"), min)?;
        let hi = self.vector::<D>(&format!("{key}.max"), max)?;
        if let Some(k) = (0..D).find(|&k| hi[k] <= lo[k]) {
            return Err(self.err(
                &format!("{key}.max"),
                format!("max must exceed min along {}", AXES[k]),
            ));
        }
        Ok((lo, hi))
    }
}

pub const AXES: [&str; 3] = ["x", "y", "z"];

fn axis_index(name: &str, dim: usize) -> Option<usize> {
    AXES[..dim].iter().position(|a| *a == name)
}

/// Particles of one primitive.
struct Piece<const D: usize> {
    kind: u32,
    fluid: u32,
    points: Vec<Vector<D>>,
    /// Region where fluid from other primitives is removed.
    solid: Vec<Region<D>>,
    /// A fluid piece's region: it replaces fluid of earlier pieces there.
    fills: Option<Region<D>>,
}

impl<const D: usize> Piece<D> {
    /// A region filled with fluid.
    fn fluid(fluid: u32, region: Region<D>, dp: f64) -> Self {
        Piece {
            kind: Kind::FLUID,
            fluid,
            points: fill(&region, dp, None),
            solid: vec![],
            fills: Some(region),
        }
    }

    /// A solid region: wall particles within `thickness` of its surface (all of it for `None`).
    fn solid(region: Region<D>, dp: f64, thickness: Option<f64>) -> Self {
        Piece {
            kind: Kind::WALL,
            fluid: 0,
            points: fill(&region, dp, thickness),
            solid: vec![region],
            fills: None,
        }
    }
}

pub fn build<const D: usize>(case: &Case) -> Result<Setup<D>, CaseError> {
    let f: &CaseFile = &case.file;
    let mut cx = Ctx {
        loc: case.locator(),
        defaults: Vec::new(),
    };
    let mut warnings = Vec::new();

    // Discretisation and domain.
    let dp = cx.positive("particles.dp", f.particles.dp)?;
    let h_factor = cx.default_f64("particles.h_factor", f.particles.h_factor, 1.3);
    if !(1.0..=3.0).contains(&h_factor) {
        return Err(cx.err(
            "particles.h_factor",
            format!("must lie in [1, 3], found {h_factor}"),
        ));
    }
    let h = h_factor * dp;
    let kernel = KernelConsts::new(D, h);
    let (dmin, dmax) = cx.ordered_box::<D>("domain", &f.domain.min, &f.domain.max)?;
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

    // Forces.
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

    // Fluids (sound speed comes after the geometry, which sets the fluid height).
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
    let fluid_id = |cx: &Ctx, key: &str, name: &str| -> Result<u32, CaseError> {
        names.get(name).copied().ok_or_else(|| {
            let known: Vec<&str> = f.fluids.iter().map(|f| f.name.as_str()).collect();
            cx.err(
                key,
                format!("no fluid named `{name}` (fluids: {})", known.join(", ")),
            )
        })
    };

    // Boundary model.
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
    let clamp = f.boundary.clamp_pressure.unwrap_or_else(|| {
        cx.defaults
            .push(("boundary.clamp_pressure".into(), "true".into()));
        true
    });

    // Geometry: count first, so that a case too large for memory fails before allocating.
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

    let eps = 1e-9 * dp;
    let inside_domain = |lo: &Vector<D>, hi: &Vector<D>| {
        (0..D).all(|k| lo[k] >= dmin[k] - eps && hi[k] <= dmax[k] + eps)
    };
    let mut pieces: Vec<Piece<D>> = Vec::new();
    for (i, shape) in f.geometry.iter().enumerate() {
        let key = format!("geometry[{i}]");
        let piece = match shape {
            Shape::FluidBox { min, max, fluid } => {
                let (lo, hi) = cx.ordered_box::<D>(&key, min, max)?;
                if !inside_domain(&lo, &hi) {
                    return Err(cx.err(&key, "fluid box lies outside the domain"));
                }
                let fl = fluid_id(&cx, &format!("{key}.fluid"), fluid)?;
                Piece::fluid(fl, Region::Box { min: lo, max: hi }, dp)
            }
            Shape::WallBox { min, max } => {
                let (lo, hi) = cx.ordered_box::<D>(&key, min, max)?;
                if (0..D).any(|k| periodic[k] && (lo[k] < dmin[k] - eps || hi[k] > dmax[k] + eps)) {
                    return Err(cx.err(
                        &key,
                        "wall box extends beyond the period of a periodic axis",
                    ));
                }
                if let Some(k) = (0..D).find(|&k| hi[k] - lo[k] < thickness - eps) {
                    return Err(cx.err(
                        &key,
                        format!(
                            "wall box is {:.2} dp thick along {}: the kernel support needs {layers} layers",
                            (hi[k] - lo[k]) / dp,
                            AXES[k]
                        ),
                    ));
                }
                Piece::solid(Region::Box { min: lo, max: hi }, dp, None)
            }
            Shape::ObstacleBox { min, max } => {
                let (lo, hi) = cx.ordered_box::<D>(&key, min, max)?;
                if !inside_domain(&lo, &hi) {
                    return Err(cx.err(&key, "obstacle lies outside the domain"));
                }
                Piece::solid(Region::Box { min: lo, max: hi }, dp, Some(thickness))
            }
            Shape::Tank { min, max, walls } => {
                let (lo, hi) = cx.ordered_box::<D>(&key, min, max)?;
                if !inside_domain(&lo, &hi) {
                    return Err(cx.err(&key, "tank lies outside the domain"));
                }
                let mut faces = [(false, false); D];
                for (j, w) in walls.iter().enumerate() {
                    let wkey = format!("{key}.walls[{j}]");
                    let (axis, side) = w.split_at(w.len().saturating_sub(1));
                    let k = axis_index(axis, D)
                        .filter(|_| side == "-" || side == "+")
                        .ok_or_else(|| {
                            cx.err(
                                &wkey,
                                format!(
                                    "unknown face `{w}` (faces are x-, x+, y-, y+{})",
                                    if D == 3 { ", z-, z+" } else { "" }
                                ),
                            )
                        })?;
                    if periodic[k] {
                        return Err(cx.err(
                            &wkey,
                            format!("face `{w}` lies across the periodic axis {axis}"),
                        ));
                    }
                    if side == "-" {
                        faces[k].0 = true
                    } else {
                        faces[k].1 = true
                    }
                }
                let (olo, ohi) = tank_outer(&lo, &hi, &faces, thickness);
                let points = tank_walls(&lo, &hi, &faces, thickness, dp);
                // Fluid is removed from the wall layers: the outer box minus the inner one.
                let mut solid = Vec::new();
                for k in 0..D {
                    for (walled, low) in [(faces[k].0, true), (faces[k].1, false)] {
                        if walled {
                            let (mut a, mut b) = (olo, ohi);
                            if low {
                                b[k] = lo[k]
                            } else {
                                a[k] = hi[k]
                            }
                            solid.push(Region::Box { min: a, max: b });
                        }
                    }
                }
                Piece {
                    kind: Kind::WALL,
                    fluid: 0,
                    points,
                    solid,
                    fills: None,
                }
            }
            Shape::Cylinder {
                center,
                radius,
                axis,
                length,
                fluid,
            } => {
                let (c, r) = cx.ball::<D>(&key, center, *radius)?;
                let region = if D == 2 {
                    if axis.is_some() || length.is_some() {
                        return Err(cx.err(
                            &key,
                            "a 2-D cylinder is a disk: give only center and radius",
                        ));
                    }
                    Region::Ball {
                        center: c,
                        radius: r,
                    }
                } else {
                    let a = axis.as_deref().unwrap_or("z");
                    let k = axis_index(a, D).ok_or_else(|| {
                        cx.err(&format!("{key}.axis"), format!("unknown axis `{a}`"))
                    })?;
                    let len = length.ok_or_else(|| {
                        cx.err(&key, "a 3-D cylinder needs `length` along its axis")
                    })?;
                    let len = cx.positive(&format!("{key}.length"), len)?;
                    Region::Cylinder {
                        center: c,
                        radius: r,
                        axis: k,
                        half_length: 0.5 * len,
                    }
                };
                round_piece(
                    &cx,
                    &key,
                    region,
                    fluid.as_deref(),
                    &fluid_id,
                    dp,
                    thickness,
                    &inside_domain,
                )?
            }
            Shape::Sphere {
                center,
                radius,
                fluid,
            } => {
                let (c, r) = cx.ball::<D>(&key, center, *radius)?;
                round_piece(
                    &cx,
                    &key,
                    Region::Ball {
                        center: c,
                        radius: r,
                    },
                    fluid.as_deref(),
                    &fluid_id,
                    dp,
                    thickness,
                    &inside_domain,
                )?
            }
        };
        pieces.push(piece);
    }
    check_wall_overlap(&cx, &pieces, dp)?;
    warnings.extend(off_lattice_warnings::<D>(case, dp, &periodic));

    // A fluid shape replaces the fluid of earlier shapes where they overlap (a drop in a
    // pool), so no two fluid particles share a place.
    for j in 1..pieces.len() {
        let (earlier, later) = pieces.split_at_mut(j);
        if let Some(region) = &later[0].fills {
            for p in earlier.iter_mut().filter(|p| p.kind == Kind::FLUID) {
                p.points.retain(|x| !region.contains(x));
            }
        }
    }
    // Fluid inside solids is removed.
    let solids: Vec<Region<D>> = pieces
        .iter()
        .flat_map(|p| p.solid.iter().cloned())
        .collect();
    for p in pieces.iter_mut().filter(|p| p.kind == Kind::FLUID) {
        p.points.retain(|x| !solids.iter().any(|s| s.contains(x)));
    }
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

    // Sound speed per fluid (PHYSICS.md §2).
    let g_norm = norm(&gravity);
    let up: Vector<D> = if g_norm > 0.0 {
        std::array::from_fn(|k| -gravity[k] / g_norm)
    } else {
        [0.0; D]
    };
    let column = pieces
        .iter()
        .filter(|p| p.kind == Kind::FLUID)
        .map(|p| extent_along(&p.points, &up, dp))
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
    let hydrostatic_correction = f
        .density_diffusion
        .hydrostatic_correction
        .unwrap_or_else(|| {
            cx.defaults.push((
                "density_diffusion.hydrostatic_correction".into(),
                "true".into(),
            ));
            true
        });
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
        let rheology = super::rheology::rheology(&mut cx, &key, fl)?;
        let temperature = cx.default_f64(&format!("{key}.temperature"), fl.temperature, 293.15);
        let temperature = cx.positive(&format!("{key}.temperature"), temperature)?;
        let u = match f.sound_speed.velocity {
            Some(u) => cx.positive("sound_speed.velocity", u)?,
            None if g_norm > 0.0 => (2.0 * g_norm * column).sqrt(),
            None if fl.c0.is_some() => 0.0,
            None => {
                return Err(cx.err(
                    "sound_speed.velocity",
                    "the automatic c0 needs the expected velocity when there is no gravity (driven flows): set [sound_speed] velocity, or the fluid's c0",
                ));
            }
        };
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
        });
    }

    // Particles, with hydrostatic initial density below each fluid piece's free surface.
    let mut particles = Particles::new(D);
    if fluids.iter().any(|f| f.rheology.needs_shear_rate()) {
        particles.enable_shear_rate();
    }
    let total: usize = pieces.iter().map(|p| p.points.len()).sum();
    particles.fields.resize(total);
    let c = particles.core;
    let mut i = 0;
    for p in &pieces {
        let top = p
            .points
            .iter()
            .map(|x| dot(x, &up))
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * dp;
        let mat = &fluids[p.fluid as usize];
        for x in &p.points {
            let fl = &mut particles.fields;
            fl.vector_mut::<D>(c.x)[i] = *x;
            let rho = if p.kind == Kind::FLUID && g_norm > 0.0 {
                let depth = top - dot(x, &up);
                cole_density(
                    mat.rho0 * g_norm * depth,
                    mat.rho0,
                    mat.stiffness(),
                    mat.gamma,
                )
            } else {
                mat.rho0
            };
            fl.scalar_mut(c.rho)[i] = rho;
            fl.scalar_mut(c.m)[i] = mat.rho0 * dp.powi(D as i32);
            fl.scalar_mut(c.t)[i] = mat.temperature;
            fl.ints_mut(c.id)[i] = i as u32;
            fl.ints_mut(c.kind)[i] = p.kind;
            fl.ints_mut(c.fluid)[i] = p.fluid;
            i += 1;
        }
    }

    let (mut emin, mut emax) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for x in particles.fields.vector::<D>(c.x) {
        for k in 0..D {
            emin[k] = emin[k].min(x[k]);
            emax[k] = emax[k].max(x[k]);
        }
    }
    let space = Space::new(dmin, dmax, periodic, emin, emax, search_radius(h)).map_err(|e| {
        cx.err(
            "domain.periodic",
            format!(
                "periodic axis {} is {} m long: it needs at least 3 cells of {:.4} m (the neighbour search radius {}h), found {}",
                AXES[e.axis], e.period, e.radius, 2.0 + crate::model::SKIN, e.cells
            ),
        )
    })?;

    let alpha = cx.default_f64(
        "artificial_viscosity.alpha",
        f.artificial_viscosity.alpha,
        0.0,
    );
    cx.non_negative("artificial_viscosity.alpha", alpha)?;
    let dt = DtCoefficients {
        force: cx.default_f64("time.force_coefficient", f.time.force_coefficient, 0.3),
        sound: cx.default_f64("time.sound_coefficient", f.time.sound_coefficient, 0.3),
        viscous: cx.default_f64(
            "time.viscous_coefficient",
            f.time.viscous_coefficient,
            0.125,
        ),
    };
    for (k, v) in [
        ("time.force_coefficient", dt.force),
        ("time.sound_coefficient", dt.sound),
        ("time.viscous_coefficient", dt.viscous),
    ] {
        cx.positive(k, v)?;
    }
    let max_dev = cx.default_f64(
        "stability.max_density_deviation",
        f.stability.max_density_deviation,
        0.3,
    );
    cx.positive("stability.max_density_deviation", max_dev)?;
    let max_fraction = cx.default_f64("leaving.max_fraction", f.leaving.max_fraction, 0.05);
    cx.non_negative("leaving.max_fraction", max_fraction)?;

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

    let probes = build_probes::<D>(&mut cx, f, h, &dmin, &dmax)?;
    let mut gauges = Vec::new();
    for (i, g) in f.gauges.iter().enumerate() {
        let key = format!("gauge[{i}]");
        if g.position.len() != D - 1 {
            return Err(cx.err(
                &format!("{key}.position"),
                format!(
                    "needs {} horizontal coordinates, found {}",
                    D - 1,
                    g.position.len()
                ),
            ));
        }
        if g.top.is_nan() || g.bottom.is_nan() || g.top <= g.bottom {
            return Err(cx.err(&format!("{key}.top"), "top must exceed bottom"));
        }
        let mut base = [0.0; D];
        base[..D - 1].copy_from_slice(&g.position);
        gauges.push(Gauge {
            name: g.name.clone(),
            base,
            bottom: g.bottom,
            top: g.top,
            spacing: 0.25 * dp,
        });
    }

    let initial_fluid = particles.count_kind(Kind::FLUID);
    let model = Model {
        particles,
        fluids,
        dp,
        kernel,
        space,
        physics: Physics {
            gravity,
            body_force,
            density_diffusion: (delta > 0.0).then_some(DensityDiffusion {
                delta,
                hydrostatic_correction,
            }),
            artificial_viscosity: (alpha > 0.0).then_some(alpha),
            clamp_wall_pressure: clamp,
            dt,
            max_density_deviation: max_dev,
        },
        leaving: LeavingPolicy { max_fraction },
        initial_fluid,
    };
    Ok(Setup {
        model,
        run,
        probes,
        gauges,
        defaults: cx.defaults,
        warnings,
        memory_bytes: total * bytes_per_particle,
    })
}

const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

#[allow(clippy::too_many_arguments)]
fn round_piece<const D: usize>(
    cx: &Ctx,
    key: &str,
    region: Region<D>,
    fluid: Option<&str>,
    fluid_id: &dyn Fn(&Ctx, &str, &str) -> Result<u32, CaseError>,
    dp: f64,
    thickness: f64,
    inside_domain: &dyn Fn(&Vector<D>, &Vector<D>) -> bool,
) -> Result<Piece<D>, CaseError> {
    let (lo, hi) = region.bounds();
    if !inside_domain(&lo, &hi) {
        return Err(cx.err(key, "shape lies outside the domain"));
    }
    Ok(match fluid {
        Some(name) => {
            let fl = fluid_id(cx, &format!("{key}.fluid"), name)?;
            Piece::fluid(fl, region, dp)
        }
        None => Piece::solid(region, dp, Some(thickness)),
    })
}

fn build_probes<const D: usize>(
    cx: &mut Ctx,
    f: &CaseFile,
    h: f64,
    dmin: &Vector<D>,
    dmax: &Vector<D>,
) -> Result<Vec<Probe<D>>, CaseError> {
    let mut probes = Vec::new();
    for (i, p) in f.probes.iter().enumerate() {
        let key = format!("probe[{i}]");
        let sensor = cx.vector::<D>(&format!("{key}.position"), &p.position)?;
        let point = match &p.normal {
            Some(n) => {
                let n = cx.vector::<D>(&format!("{key}.normal"), n)?;
                let len = norm(&n);
                if len == 0.0 {
                    return Err(cx.err(&format!("{key}.normal"), "normal must not be zero"));
                }
                let offset = cx.default_f64(&format!("{key}.offset"), p.offset, 0.5 * h);
                std::array::from_fn(|k| sensor[k] + offset * n[k] / len)
            }
            None => sensor,
        };
        if (0..D).any(|k| point[k] < dmin[k] || point[k] > dmax[k]) {
            return Err(cx.err(
                &format!("{key}.position"),
                format!("probe point {point:?} lies outside the domain"),
            ));
        }
        probes.push(Probe {
            name: p.name.clone(),
            sensor,
            point,
        });
    }
    Ok(probes)
}

/// Boxes (and periods) that are not a whole number of dp: their particles cannot all sit at
/// dp/2 from both faces.
fn off_lattice_warnings<const D: usize>(case: &Case, dp: f64, periodic: &[bool; D]) -> Vec<String> {
    let f = &case.file;
    // (key, min, max, axes to check)
    type Span<'a, const D: usize> = (String, &'a [f64], &'a [f64], [bool; D]);
    let mut spans: Vec<Span<D>> = vec![("domain".into(), &f.domain.min, &f.domain.max, *periodic)];
    for (i, shape) in f.geometry.iter().enumerate() {
        if let Shape::FluidBox { min, max, .. }
        | Shape::WallBox { min, max }
        | Shape::ObstacleBox { min, max }
        | Shape::Tank { min, max, .. } = shape
        {
            spans.push((format!("geometry[{i}]"), min, max, [true; D]));
        }
    }
    let mut out = Vec::new();
    for (key, min, max, axes) in spans {
        for k in (0..D).filter(|&k| axes[k]) {
            let n = (max[k] - min[k]) / dp;
            if (n - n.round()).abs() > 0.05 {
                out.push(format!(
                    "{}: {key} spans {n:.2} dp along {}: particles there do not sit at dp/2 from both faces",
                    case.path.display(),
                    AXES[k]
                ));
            }
        }
    }
    out
}

/// Height of a set of lattice points along a direction, surfaces included.
fn extent_along<const D: usize>(points: &[Vector<D>], dir: &Vector<D>, dp: f64) -> f64 {
    if points.is_empty() || norm(dir) == 0.0 {
        return 0.0;
    }
    let (lo, hi) = points
        .iter()
        .map(|x| dot(x, dir))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    hi - lo + dp
}

/// Particle count of a primitive, computed without generating it.
fn estimate_count<const D: usize>(shape: &Shape, dp: f64, thickness: f64) -> usize {
    let boxed = |min: &[f64], max: &[f64]| -> usize {
        if min.len() != D || max.len() != D {
            return 0;
        }
        lattice_dims::<D>(&from_slice(min), &from_slice(max), dp)
            .iter()
            .product()
    };
    match shape {
        Shape::FluidBox { min, max, .. }
        | Shape::WallBox { min, max }
        | Shape::ObstacleBox { min, max } => boxed(min, max),
        Shape::Tank { min, max, .. } => {
            if min.len() != D || max.len() != D {
                return 0;
            }
            let grown: Vec<f64> = min.iter().map(|m| m - thickness).collect();
            let grown_max: Vec<f64> = max.iter().map(|m| m + thickness).collect();
            boxed(&grown, &grown_max)
        }
        Shape::Cylinder { radius, length, .. } => {
            let area = std::f64::consts::PI * (radius + dp).powi(2);
            (if D == 2 {
                area / (dp * dp)
            } else {
                area * (length.unwrap_or(0.0) + dp) / dp.powi(3)
            }) as usize
        }
        Shape::Sphere { radius, .. } => ((2.0 * (radius + dp) / dp).powi(D as i32)) as usize,
    }
}

/// Memory per particle: the registered fields plus neighbour-list entries for the expected
/// number of neighbours within the search radius.
fn bytes_per_particle(dim: usize, h: f64, dp: f64) -> usize {
    let p = Particles::new(dim);
    let fields: usize =
        p.fields.real.iter().map(|f| f.comps * 8).sum::<usize>() + p.fields.int.len() * 4;
    let r = search_radius(h) / dp;
    let neighbours = if dim == 2 {
        std::f64::consts::PI * r * r
    } else {
        4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
    };
    // Sort keys (16 bytes) and list offsets (4) besides the lists themselves.
    fields + 20 + (neighbours.ceil() as usize) * BYTES_PER_NEIGHBOUR
}

/// MemAvailable from /proc/meminfo, bytes.
fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Wall particles of different primitives closer than dp/2: the primitives overlap.
fn check_wall_overlap<const D: usize>(
    cx: &Ctx,
    pieces: &[Piece<D>],
    dp: f64,
) -> Result<(), CaseError> {
    let mut grid: HashMap<[i64; D], Vec<(usize, Vector<D>)>> = HashMap::new();
    let key = |x: &Vector<D>| -> [i64; D] { std::array::from_fn(|k| (x[k] / dp).floor() as i64) };
    for (pi, p) in pieces
        .iter()
        .enumerate()
        .filter(|(_, p)| p.kind == Kind::WALL)
    {
        for x in &p.points {
            grid.entry(key(x)).or_default().push((pi, *x));
        }
    }
    let limit2 = 0.25 * dp * dp;
    for (cell, entries) in &grid {
        for &(pi, x) in entries {
            let total = 3usize.pow(D as u32);
            for code in 0..total {
                let mut rest = code;
                let n: [i64; D] = std::array::from_fn(|k| {
                    let o = (rest % 3) as i64 - 1;
                    rest /= 3;
                    cell[k] + o
                });
                for &(pj, y) in grid.get(&n).into_iter().flatten() {
                    if pj > pi {
                        let d: Vector<D> = std::array::from_fn(|k| x[k] - y[k]);
                        if dot(&d, &d) < limit2 {
                            return Err(cx.err(
                                &format!("geometry[{pj}]"),
                                format!("walls overlap geometry[{pi}] near {x:?}: wall primitives must not share space"),
                            ));
                        }
                    }
                }
            }
        }
    }
    Ok(())
}
