//! The case-file schema, as written by users (SI units). Every table rejects unknown keys;
//! `Option` fields are the ones with a default, applied (and reported) by `case::build`.

use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub name: Option<String>,
    pub description: Option<String>,
    pub dimension: u32,
    #[serde(default)]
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
    /// Delta-plus particle shifting; off without the section.
    pub shifting: Option<ShiftingSpec>,
    #[serde(default)]
    pub heat: HeatSpec,
    #[serde(default)]
    pub multifluid: MultiFluidSpec,
    #[serde(rename = "geometry")]
    pub geometry: Vec<Shape>,
    #[serde(default, rename = "probe")]
    pub probes: Vec<ProbeSpec>,
    #[serde(default, rename = "gauge")]
    pub gauges: Vec<GaugeSpec>,
    #[serde(default, rename = "interface")]
    pub interfaces: Vec<InterfaceSpec>,
}

/// Surface tension between two fluids (`lahar_physics::interaction::surface`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterfaceSpec {
    /// The two fluids, by name.
    pub fluids: Vec<String>,
    /// sigma (N/m).
    pub surface_tension: f64,
}

/// The region fluid particles may occupy (they are removed once outside it). Without `min`
/// and `max`, the bounding box of the geometry's particles grown by 2h (not along periodic
/// axes, whose period is the geometry's length along them).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    pub min: Option<Vec<f64>>,
    pub max: Option<Vec<f64>>,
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
    /// How the kernel gradient is normalised (default "measured").
    pub kernel_gradient: Option<KernelGradient>,
    /// Whether kernel gradients are corrected (renormalised; default false).
    pub kernel_correction: Option<bool>,
}

/// `measured`: the Wendland gradient divided by its mean moment over the fluid particles whose
/// neighbourhood is complete, measured at every force evaluation (`interaction::force::packing`),
/// from its moment on the initial lattice; `lattice`: divided by its moment on the lattice of
/// spacing dp, so that gradients and Laplacians are exact there (`lahar_physics::kernel`);
/// `plain`: as it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KernelGradient {
    Measured,
    Lattice,
    Plain,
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
    /// Newtonian dynamic viscosity (Pa s); exclusive with `kinematic_viscosity` and `rheology`.
    pub viscosity: Option<ParameterSpec>,
    /// Newtonian kinematic viscosity (m^2/s).
    pub kinematic_viscosity: Option<ParameterSpec>,
    /// A non-Newtonian fluid (PHYSICS.md §4).
    pub rheology: Option<RheologySpec>,
    /// Initial temperature of the fluid's particles (K): a number or an expression of the
    /// coordinates (`case/initial.rs`); default 293.15.
    pub temperature: Option<FieldSpec>,
    /// Initial velocity of the fluid's particles (m/s), each component a number or an
    /// expression of the coordinates; default at rest.
    pub velocity: Option<Vec<FieldSpec>>,
    /// Initial pressure of the fluid's particles beyond the hydrostatic (Pa), a number or an
    /// expression of the coordinates; their initial density follows by the equation of state
    /// (default 0).
    pub pressure: Option<FieldSpec>,
    /// cp (J/(kg K)); with `conductivity` or `thermal_diffusivity` the fluid conducts heat
    /// and its temperature evolves.
    pub specific_heat: Option<ParameterSpec>,
    /// k (W/(m K)); exclusive with `thermal_diffusivity`.
    pub conductivity: Option<ParameterSpec>,
    /// kappa = k / (rho0 cp) (m^2/s).
    pub thermal_diffusivity: Option<ParameterSpec>,
    /// The volumetric thermal expansion coefficient beta (1/K), in the form `[heat]
    /// expansion` chooses.
    pub expansion: Option<f64>,
}

/// An initial value: a number, or an expression of the coordinates `x`, `y`, `z`.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum FieldSpec {
    Number(f64),
    Expression(String),
}

/// How heat acts on the flow.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatSpec {
    /// How the fluids' `expansion` acts (default `boussinesq`).
    pub expansion: Option<ExpansionForm>,
    /// T_ref (K) that expansion is measured from; default the middle of the case's
    /// temperatures (its fluids' initial ones and its isothermal walls').
    pub reference_temperature: Option<f64>,
    /// The conduction reference of each wall's Nusselt number in `heat.csv`.
    pub nusselt: Option<NusseltSpec>,
}

/// `Nu = (Q / A) L / (k dT)` of a wall that passes the power `Q` through its area `A`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NusseltSpec {
    /// L (m), for example the distance between the hot and the cold wall.
    pub length: f64,
    /// dT (K) across that length.
    pub temperature_difference: f64,
    /// k (W/(m K)); default the first fluid's at its initial temperature.
    pub conductivity: Option<f64>,
}

/// `boussinesq`: the buoyancy `-beta (T - T_ref) g` alone, for small `beta dT`;
/// `rest_density`: the rest density `rho0 (1 - alpha (T - T_ref))` in the equation of state,
/// with gravity acting whole.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExpansionForm {
    Boussinesq,
    RestDensity,
}

/// What a wall does to heat, in a case that conducts it (default `adiabatic`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "condition", rename_all = "snake_case", deny_unknown_fields)]
pub enum ThermalSpec {
    /// No heat through it.
    Adiabatic,
    /// Its face held at `temperature` (K): a number, or a table in time.
    Isothermal { temperature: WallTemperatureSpec },
    /// `flux` (W/m^2) into the fluid through its face.
    HeatFlux { flux: f64 },
}

/// An isothermal wall's temperature: constant, or `{ time = [...], value = [...] }` (s, K),
/// piecewise linear in time and held at the end values outside.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum WallTemperatureSpec {
    Constant(f64),
    Table { time: Vec<f64>, value: Vec<f64> },
}

/// The Herschel–Bulkley family, `tau = tau0 + K gd^n`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RheologySpec {
    pub model: RheologyModel,
    /// K (Pa s^n).
    pub consistency: ParameterSpec,
    /// n: power_law and herschel_bulkley only.
    pub index: Option<ParameterSpec>,
    /// tau0 (Pa): bingham and herschel_bulkley only.
    pub yield_stress: Option<ParameterSpec>,
    /// How the yield stress is made finite at rest (required with a yield stress).
    pub regularisation: Option<RegularisationSpec>,
    /// m_r (s), with the papanastasiou regularisation.
    pub regularisation_time: Option<f64>,
    /// gd_min (1/s); default 0, required above 0 for n < 1.
    pub min_shear_rate: Option<f64>,
    /// mu_max (Pa s); default none, required with bi_viscosity.
    pub max_viscosity: Option<f64>,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RheologyModel {
    PowerLaw,
    Bingham,
    HerschelBulkley,
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RegularisationSpec {
    Papanastasiou,
    BiViscosity,
}

/// A rheological parameter: a number, or a law of temperature.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterSpec {
    Value(f64),
    Law(LawSpec),
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum LawSpec {
    /// `value exp(-b (T - reference_temperature))` (Pearson).
    Exponential {
        value: f64,
        b: f64,
        reference_temperature: f64,
    },
    /// `log10 p = a + b / (T - c)`, T in kelvin (Vogel–Fulcher–Tammann).
    Vft { a: f64, b: f64, c: f64 },
    /// Piecewise linear in T, held at the end values outside.
    Table {
        temperature: Vec<f64>,
        value: Vec<f64>,
    },
}

impl<'de> Deserialize<'de> for ParameterSpec {
    // Written out rather than `#[serde(untagged)]`, whose one message for every mistake
    // ("did not match any variant") would hide which key of a law is wrong.
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = ParameterSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or a temperature law { law = \"exponential\" | \"vft\" | \"table\", ... }")
            }
            fn visit_f64<E>(self, v: f64) -> Result<ParameterSpec, E> {
                Ok(ParameterSpec::Value(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<ParameterSpec, E> {
                Ok(ParameterSpec::Value(v as f64))
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<ParameterSpec, A::Error> {
                LawSpec::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(ParameterSpec::Law)
            }
        }
        d.deserialize_any(Visitor)
    }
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
    /// Clamp extrapolated wall pressure at zero; default true, false where `sealed`.
    pub clamp_pressure: Option<bool>,
    /// The fluids fill a box closed on every side (walls or periodic axes): their total
    /// volume is held at its start, scaled by their rest volume's change where they expand
    /// with temperature (`lahar_physics::sealed`); default false.
    pub sealed: Option<bool>,
    /// The pressure the pressure term measures from (Pa), in a box the fluid fills; default 0
    /// (`lahar_physics::interaction::force::measured_pressure`).
    pub reference_pressure: Option<f64>,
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
    /// The factor on alpha in a fluid particle's pairs with walls (DualSPHysics'
    /// `ViscoBoundFactor`); default 1.
    pub wall_factor: Option<f64>,
    /// What of the relative velocity the wall pairs damp (default `all`).
    pub walls: Option<WallDissipation>,
}

/// `all`: the whole relative velocity, as in fluid pairs; `normal`: its part along the wall's
/// normal while the fluid particle is in front of the wall particle's face (the whole of it
/// behind), so that sliding along a wall is free of artificial viscosity
/// (`interaction::force::wall_dissipated_velocity`). `all` stays the default: in SPHERIC Test
/// 2 `normal` softens the first impact on P1 by a third but lets the run-up over the obstacle
/// hold a tension of -5 to -8 kPa at P4 for a second (README).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WallDissipation {
    Normal,
    All,
}

/// How several fluids interact (`lahar_physics::interaction::force`).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MultiFluidSpec {
    /// Default `number_density` in a case of several fluids.
    pub formulation: Option<Formulation>,
    /// Grenier's repulsion between particles of different fluids, a fraction of their
    /// pressure term (default 0.01).
    pub interface_repulsion: Option<f64>,
    /// The pressure a pair of different fluids takes (default `own`).
    pub interface_pressure: Option<InterfacePressure>,
}

pub use crate::model::InterfacePressure;

/// The SPH form of continuity and the pressure term.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Weighed by the neighbours' masses: PHYSICS.md §3.
    Mass,
    /// Weighed by the particles' volumes (Grenier et al. 2009): PHYSICS.md §7.
    NumberDensity,
}

#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftingSpec {
    /// The reference speed `U` of the shift's coefficient `4 h U dt`; default the fastest
    /// fluid's `c0 / 10` (Sun's Mach number 0.1).
    pub velocity: Option<f64>,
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
    /// Coefficient C4 of the thermal limit `C4 h^2 rho cp / k` (0.1).
    pub thermal_coefficient: Option<f64>,
    /// Coefficient C5 of the capillary limit `C5 sqrt(rho_avg h^3 / (2 pi sigma))` (0.25).
    pub capillary_coefficient: Option<f64>,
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
        /// An expression of the coordinates: only the box's particles where it is positive
        /// (`case/initial.rs`), for example fluid below a wavy interface,
        /// `1 + 0.01*cos(2*PI*x) - y`, or an ellipse.
        inside: Option<String>,
    },
    /// A box filled with wall particles.
    WallBox {
        min: Vec<f64>,
        max: Vec<f64>,
        thermal: Option<ThermalSpec>,
    },
    /// The inside of a tank; wall layers lie outside the chosen faces ("x-", "x+", ...).
    Tank {
        min: Vec<f64>,
        max: Vec<f64>,
        walls: Vec<String>,
        /// Per face (of `walls`), what it does to heat.
        #[serde(default)]
        thermal: BTreeMap<String, ThermalSpec>,
    },
    /// A solid box: wall layers inside its faces, fluid inside it removed.
    ObstacleBox {
        min: Vec<f64>,
        max: Vec<f64>,
        thermal: Option<ThermalSpec>,
    },
    /// A cylinder (a disk in 2-D) of wall (default) or of a named fluid.
    Cylinder {
        center: Vec<f64>,
        radius: f64,
        /// 3-D only: axis ("x", "y" or "z", default "z") and length along it.
        axis: Option<String>,
        length: Option<f64>,
        fluid: Option<String>,
        thermal: Option<ThermalSpec>,
    },
    /// A sphere (a disk in 2-D) of wall (default) or of a named fluid.
    Sphere {
        center: Vec<f64>,
        radius: f64,
        fluid: Option<String>,
        thermal: Option<ThermalSpec>,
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
    /// The fluid fraction below which the probe is dry and reads nothing (default 0.5, as
    /// the gauges' level).
    pub min_fraction: Option<f64>,
    /// The diameter (m) of the sensor's face (a disk in 3-D, a segment in 2-D), centred on
    /// `position` across `normal`: the averaged reading is the mean over it.
    pub diameter: Option<f64>,
    /// The time window (s) that the averaged reading is the mean over, ending at each row.
    pub window: Option<f64>,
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
