//! The case-file schema, as written by users (SI units). Every table rejects unknown keys;
//! `Option` fields are the ones with a default, applied (and reported) by `case::build`.

use serde::Deserialize;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub name: Option<String>,
    pub description: Option<String>,
    pub dimension: u32,
    pub domain: DomainSpec,
    pub particles: ParticlesSpec,
    #[serde(rename = "fluid")]
    pub fluids: Vec<FluidSpec>,
    #[serde(default)]
    pub sound_speed: SoundSpeedSpec,
    #[serde(default)]
    pub boundary: BoundarySpec,
    #[serde(default)]
    pub density_diffusion: DensityDiffusionSpec,
    #[serde(default)]
    pub artificial_viscosity: ArtificialViscositySpec,
    #[serde(default)]
    pub forces: ForcesSpec,
    pub time: TimeSpec,
    #[serde(default)]
    pub output: OutputSpec,
    #[serde(default)]
    pub leaving: LeavingSpec,
    #[serde(default)]
    pub stability: StabilitySpec,
    #[serde(rename = "geometry")]
    pub geometry: Vec<Shape>,
    #[serde(default, rename = "probe")]
    pub probes: Vec<ProbeSpec>,
    #[serde(default, rename = "gauge")]
    pub gauges: Vec<GaugeSpec>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Axis names ("x", "y", "z") that wrap around.
    #[serde(default)]
    pub periodic: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSpec {
    pub dp: f64,
    /// h / dp (default 1.3).
    pub h_factor: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    pub name: String,
    pub rho0: f64,
    /// Default 7 (liquids).
    pub gamma: Option<f64>,
    /// Default: automatic (PHYSICS.md §2, Morris et al. 1997).
    pub c0: Option<f64>,
    /// Dynamic viscosity (Pa s); exclusive with `kinematic_viscosity`.
    pub viscosity: Option<f64>,
    /// Kinematic viscosity (m^2/s).
    pub kinematic_viscosity: Option<f64>,
}

/// Inputs of the automatic sound speed.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SoundSpeedSpec {
    /// Expected largest velocity; default `sqrt(2 |g| H)` with H the tallest fluid column.
    pub velocity: Option<f64>,
    /// Length scale; default the tallest fluid column (or the largest fluid extent without g).
    pub length: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundarySpec {
    /// Only "adami" (dummy particles with extrapolated pressure) so far.
    pub model: Option<String>,
    /// Wall layers; default `ceil(2h/dp)`.
    pub layers: Option<u32>,
    /// Clamp extrapolated wall pressure at zero; default true.
    pub clamp_pressure: Option<bool>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DensityDiffusionSpec {
    /// Molteni–Colagrossi delta; default 0.1, 0 turns it off.
    pub delta: Option<f64>,
    /// Subtract the hydrostatic density difference (default true).
    pub hydrostatic_correction: Option<bool>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscositySpec {
    /// Monaghan alpha; default 0 (off).
    pub alpha: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForcesSpec {
    pub gravity: Option<Vec<f64>>,
    pub body_force: Option<Vec<f64>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    pub end: f64,
    /// Coefficients of the force, sound and viscous dt limits (0.3, 0.3, 0.125).
    pub force_coefficient: Option<f64>,
    pub sound_coefficient: Option<f64>,
    pub viscous_coefficient: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Simulated seconds between VTU snapshots; default end/50.
    pub vtu_interval: Option<f64>,
    /// Seconds between probe and gauge samples; default 1e-3 (1 kHz).
    pub probe_interval: Option<f64>,
    /// Seconds between diagnostics rows; default end/500.
    pub diagnostics_interval: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeavingSpec {
    /// Fraction of the fluid particles that may leave the domain (they are removed and
    /// counted) before the run aborts; default 0.05.
    pub max_fraction: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StabilitySpec {
    /// Largest |rho/rho0 - 1| before the run stops as unstable; default 0.3.
    pub max_density_deviation: Option<f64>,
}

/// Geometry primitives. Particles sit on a lattice at dp/2 from every surface.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// A box of fluid.
    FluidBox {
        min: Vec<f64>,
        max: Vec<f64>,
        fluid: String,
    },
    /// A box filled with wall particles.
    WallBox { min: Vec<f64>, max: Vec<f64> },
    /// The inside of a tank; wall layers lie outside the chosen faces ("x-", "x+", ...).
    Tank {
        min: Vec<f64>,
        max: Vec<f64>,
        walls: Vec<String>,
    },
    /// A solid box: wall layers inside its faces, fluid inside it removed.
    ObstacleBox { min: Vec<f64>, max: Vec<f64> },
    /// A cylinder (a disk in 2-D) of wall (default) or of a named fluid.
    Cylinder {
        center: Vec<f64>,
        radius: f64,
        /// 3-D only: axis ("x", "y" or "z", default "z") and length along it.
        axis: Option<String>,
        length: Option<f64>,
        fluid: Option<String>,
    },
    /// A sphere (a disk in 2-D) of wall (default) or of a named fluid.
    Sphere {
        center: Vec<f64>,
        radius: f64,
        fluid: Option<String>,
    },
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    pub name: String,
    pub position: Vec<f64>,
    /// Outward normal of the face a pressure sensor sits on; the probe is moved along it
    /// into the fluid by `offset`.
    pub normal: Option<Vec<f64>>,
    /// Default 0.5 h when `normal` is given.
    pub offset: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    pub name: String,
    /// Horizontal coordinates of the vertical line (1 value in 2-D, 2 in 3-D).
    pub position: Vec<f64>,
    pub bottom: f64,
    pub top: f64,
}
