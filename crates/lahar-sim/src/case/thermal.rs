//! Heat in a case file: each fluid's conduction (`specific_heat` with `conductivity` or
//! `thermal_diffusivity`, each a number or a law of temperature) and what each wall piece,
//! or each face of a tank, does to heat (`thermal`; adiabatic where not given). A case
//! conducts heat when one of its fluids does; then every fluid must.

use super::context::Ctx;
use super::error::CaseError;
use super::pieces::face_named;
use super::rheology::{Range, parameter};
use super::schema::{
    CaseFile, ExpansionForm as ExpansionSpec, FluidSpec, Shape, ThermalSpec, WallTemperatureSpec,
};
use crate::geometry::face;
use crate::heat::{HeatWall, WallSchedule};
use crate::materials::{Fluid, Parameter, Thermal, WallHeat};
use crate::model::{Expansion, ExpansionForm};

/// Fluid `fl`'s conduction, or `None` where it gives none.
pub(super) fn fluid_thermal(
    cx: &Ctx,
    key: &str,
    fl: &FluidSpec,
) -> Result<Option<Thermal>, CaseError> {
    let cp_key = format!("{key}.specific_heat");
    let cp = match &fl.specific_heat {
        Some(cp) => Some(parameter(cx, &cp_key, cp, Range::Positive)?),
        None => None,
    };
    let conductivity = match (&fl.conductivity, &fl.thermal_diffusivity, &cp) {
        (None, None, None) => return Ok(None),
        (None, None, Some(_)) => {
            return Err(cx.err(
                key,
                "a specific_heat without conductivity (W/(m K)) or thermal_diffusivity (m^2/s): give one of them for the fluid to conduct heat",
            ));
        }
        (_, _, None) => {
            return Err(cx.err(
                &cp_key,
                "missing: a fluid that conducts heat needs its specific heat cp (J/(kg K))",
            ));
        }
        (Some(_), Some(_), _) => {
            return Err(cx.err(key, "give conductivity or thermal_diffusivity, not both"));
        }
        (Some(k), None, _) => parameter(cx, &format!("{key}.conductivity"), k, Range::Positive)?,
        (None, Some(kappa), Some(cp)) => {
            let kappa_key = format!("{key}.thermal_diffusivity");
            let kappa = parameter(cx, &kappa_key, kappa, Range::Positive)?;
            // k = rho0 cp kappa: a law of kappa scales only by a constant cp.
            match cp {
                Parameter::Constant(cp) => kappa.scaled(fl.rho0 * cp),
                _ => {
                    return Err(cx.err(
                        &kappa_key,
                        "with a specific heat that depends on temperature, give the conductivity instead",
                    ));
                }
            }
        }
    };
    let expansion = match fl.expansion {
        Some(beta) => cx.non_negative(&format!("{key}.expansion"), beta)?,
        None => 0.0,
    };
    Ok(Some(Thermal {
        conductivity,
        specific_heat: cp.expect("checked above"),
        expansion,
    }))
}

/// Thermal expansion where a fluid expands, with `beta dT` (largest `beta`, the span of the
/// case's temperatures from `T_ref`), by which the Boussinesq form scales gravity for the
/// sound speed.
pub(super) struct ExpansionSetup {
    pub form: Expansion,
    pub expanded: f64,
}

/// Thermal expansion, where a fluid gives `expansion`: refused where that fluid conducts no
/// heat (its temperature would never change) and where `alpha dT` reaches 1 (the rest
/// density would reach zero; the Boussinesq form needs it small). Warned about: the
/// Boussinesq form above 0.1, the rest-density form below.
///
/// `spans` holds each fluid's least and largest initial temperature.
pub(super) fn expansion(
    cx: &mut Ctx,
    f: &CaseFile,
    spans: &[(f64, f64)],
    path: &std::path::Path,
    warnings: &mut Vec<String>,
) -> Result<Option<ExpansionSetup>, CaseError> {
    let mut beta: f64 = 0.0;
    for (i, fl) in f.fluids.iter().enumerate() {
        if let Some(b) = fl.expansion {
            if fl.conductivity.is_none() && fl.thermal_diffusivity.is_none() {
                return Err(cx.err(
                    &format!("fluid[{i}].expansion"),
                    "a fluid that conducts no heat keeps its temperature: give it specific_heat and conductivity (or thermal_diffusivity), or leave expansion out",
                ));
            }
            beta = beta.max(b);
        }
    }
    if beta <= 0.0 {
        if f.heat.expansion.is_some() || f.heat.reference_temperature.is_some() {
            return Err(cx.err(
                "heat",
                "no fluid gives an expansion coefficient for [heat] to apply",
            ));
        }
        return Ok(None);
    }
    let mut temperatures: Vec<f64> = spans.iter().flat_map(|&(lo, hi)| [lo, hi]).collect();
    for shape in &f.geometry {
        let specs: Vec<&ThermalSpec> = match shape {
            Shape::Tank { thermal, .. } => thermal.values().collect(),
            Shape::WallBox { thermal, .. }
            | Shape::ObstacleBox { thermal, .. }
            | Shape::Cylinder { thermal, .. }
            | Shape::Sphere { thermal, .. } => thermal.iter().collect(),
            Shape::FluidBox { .. } => Vec::new(),
        };
        temperatures.extend(specs.into_iter().flat_map(|s| match s {
            ThermalSpec::Isothermal {
                temperature: WallTemperatureSpec::Constant(t),
            } => vec![*t],
            ThermalSpec::Isothermal {
                temperature: WallTemperatureSpec::Table { value, .. },
            } => value.clone(),
            _ => Vec::new(),
        }));
    }
    let lo = temperatures.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = temperatures
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let form = match f.heat.expansion {
        Some(ExpansionSpec::Boussinesq) => ExpansionForm::Boussinesq,
        Some(ExpansionSpec::RestDensity) => ExpansionForm::RestDensity,
        None => {
            cx.defaults
                .push(("heat.expansion".into(), "\"boussinesq\"".into()));
            ExpansionForm::Boussinesq
        }
    };
    let reference = cx.default_f64(
        "heat.reference_temperature",
        f.heat.reference_temperature,
        0.5 * (lo + hi),
    );
    if !reference.is_finite() {
        return Err(cx.err(
            "heat.reference_temperature",
            format!("must be a finite number, found {reference}"),
        ));
    }
    let span = (hi - reference).max(reference - lo);
    let expanded = beta * span;
    let what = format!(
        "(expansion {beta} 1/K over the {span} K between T_ref = {reference} K and the furthest of the case's temperatures)"
    );
    match form {
        ExpansionForm::Boussinesq if expanded >= 1.0 => {
            return Err(cx.err(
                "heat",
                format!(
                    "beta dT = {expanded:.3} {what} is not small: the Boussinesq form needs beta dT well below 1"
                ),
            ));
        }
        ExpansionForm::Boussinesq if expanded > 0.1 => warnings.push(format!(
            "{}: beta dT = {expanded:.3} {what}: the Boussinesq form neglects density changes of that size; [heat] expansion = \"rest_density\" keeps them",
            path.display()
        )),
        ExpansionForm::RestDensity if expanded >= 1.0 => {
            return Err(cx.err(
                "heat",
                format!(
                    "alpha dT = {expanded:.3} {what}: the rest density rho0 (1 - alpha (T - T_ref)) would reach zero"
                ),
            ));
        }
        ExpansionForm::RestDensity if expanded < 0.1 => warnings.push(format!(
            "{}: alpha dT = {expanded:.3} {what}: under the rest-density form so small a buoyancy is what is left of gravity against the pressure gradient, and its flow is noisy (README, Known limitations); the Boussinesq form suits it",
            path.display()
        )),
        _ => {}
    }
    Ok(Some(ExpansionSetup {
        form: Expansion {
            form,
            reference_temperature: reference,
        },
        expanded,
    }))
}

/// Every fluid conducts heat or none does.
pub(super) fn check_all_conduct(
    cx: &Ctx,
    fluids: &[(String, Option<Thermal>)],
) -> Result<bool, CaseError> {
    let conducting = fluids.iter().filter(|f| f.1.is_some()).count();
    if conducting > 0
        && let Some(i) = fluids.iter().position(|f| f.1.is_none())
    {
        return Err(cx.err(
            &format!("fluid[{i}]"),
            format!(
                "fluid `{}` conducts no heat while another does: give it specific_heat and conductivity (or thermal_diffusivity)",
                fluids[i].0
            ),
        ));
    }
    Ok(conducting > 0)
}

/// What one piece's walls do to heat: the same everywhere, or by face code (`geometry::face`)
/// for a tank (with its inner box), adiabatic where not given.
#[derive(Clone, Debug, PartialEq)]
pub enum PieceHeat {
    Whole(WallHeat),
    Faces {
        faces: Vec<(u32, WallHeat)>,
        min: Vec<f64>,
        max: Vec<f64>,
    },
}

impl PieceHeat {
    /// The condition of a wall particle on face `code`.
    pub fn on(&self, code: u32) -> WallHeat {
        match self {
            PieceHeat::Whole(w) => *w,
            PieceHeat::Faces { faces, .. } => faces
                .iter()
                .find(|f| f.0 == code)
                .map_or(WallHeat::Adiabatic, |f| f.1),
        }
    }

    /// Where a tank's wall particle at `x` lies in a corner, outside an adiabatic face and a
    /// face that exchanges heat, the latter: its face code, the normal into the tank and how
    /// far outside it the particle lies. A fluid particle near the corner then sees the
    /// whole of that wall's temperature or flux continued through the corner, as the image of
    /// the wall across the adiabatic face would give it; with the corner on the adiabatic
    /// face, a plate loses its flux within h of each corner (1.3 % of the Nusselt number of a
    /// 40-particle cavity).
    pub fn corner_face<const D: usize>(&self, x: &[f64; D], code: u32) -> Option<(u32, f64)> {
        let PieceHeat::Faces { min, max, .. } = self else {
            return None;
        };
        if self.on(code) != WallHeat::Adiabatic {
            return None;
        }
        (0..D)
            .flat_map(|k| {
                [
                    (face::of_box(k, 0), min[k] - x[k]),
                    (face::of_box(k, 1), x[k] - max[k]),
                ]
            })
            .filter(|&(c, out)| out > 0.0 && self.on(c) != WallHeat::Adiabatic)
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn adiabatic(&self) -> bool {
        match self {
            PieceHeat::Whole(w) => *w == WallHeat::Adiabatic,
            PieceHeat::Faces { faces, .. } => faces.iter().all(|f| f.1 == WallHeat::Adiabatic),
        }
    }
}

/// A wall's condition; a temperature table joins `schedules`.
fn condition(
    cx: &Ctx,
    key: &str,
    spec: &ThermalSpec,
    schedules: &mut Vec<WallSchedule>,
) -> Result<WallHeat, CaseError> {
    let finite = |name: &str, v: f64| {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(cx.err(
                &format!("{key}.{name}"),
                format!("must be a finite number, found {v}"),
            ))
        }
    };
    Ok(match spec {
        ThermalSpec::Adiabatic => WallHeat::Adiabatic,
        ThermalSpec::Isothermal {
            temperature: WallTemperatureSpec::Constant(t),
        } => WallHeat::Isothermal(finite("temperature", *t)?),
        ThermalSpec::Isothermal {
            temperature: WallTemperatureSpec::Table { time, value },
        } => {
            let tkey = format!("{key}.temperature");
            if time.len() != value.len() || time.len() < 2 {
                return Err(cx.err(
                    &tkey,
                    format!(
                        "a table needs time and value lists of the same length, at least 2 (found {} and {})",
                        time.len(),
                        value.len()
                    ),
                ));
            }
            for (i, t) in time.iter().enumerate() {
                finite("temperature.time", *t)?;
                if i > 0 && *t <= time[i - 1] {
                    return Err(cx.err(
                        &format!("{tkey}.time"),
                        format!("times must increase, found {} then {t}", time[i - 1]),
                    ));
                }
            }
            for v in value {
                finite("temperature.value", *v)?;
            }
            schedules.push(WallSchedule {
                time: time.clone(),
                value: value.clone(),
            });
            WallHeat::Scheduled(schedules.len() as u32 - 1)
        }
        ThermalSpec::HeatFlux { flux } => WallHeat::HeatFlux(finite("flux", *flux)?),
    })
}

/// `k dT / L` (W/m^2) of the case's Nusselt reference, if it gives one; `k` defaults to the
/// first fluid's at its initial temperature.
pub(super) fn nusselt_flux(
    cx: &mut Ctx,
    f: &CaseFile,
    fluids: &[Fluid],
) -> Result<Option<f64>, CaseError> {
    let Some(spec) = &f.heat.nusselt else {
        return Ok(None);
    };
    let length = cx.positive("heat.nusselt.length", spec.length)?;
    let dt = cx.positive(
        "heat.nusselt.temperature_difference",
        spec.temperature_difference,
    )?;
    let k = match (spec.conductivity, fluids.first()) {
        (Some(k), _) => cx.positive("heat.nusselt.conductivity", k)?,
        (None, Some(fl)) if fl.thermal.is_some() => {
            let k = fl.heat_properties(fl.temperature).0;
            cx.defaults
                .push(("heat.nusselt.conductivity".into(), format!("{k}")));
            k
        }
        _ => {
            return Err(cx.err(
                "heat.nusselt",
                "a Nusselt number needs a fluid that conducts heat",
            ));
        }
    };
    Ok(Some(k * dt / length))
}

/// What the walls of a case do to heat.
pub(super) struct WallsHeat {
    /// Each `[[geometry]]` entry's conditions.
    pub pieces: Vec<PieceHeat>,
    /// The walls that exchange heat.
    pub exchanging: Vec<HeatWall>,
    /// The isothermal walls' temperature tables (`WallHeat::Scheduled` indices).
    pub schedules: Vec<WallSchedule>,
}

/// Each `[[geometry]]` entry's thermal walls, and those that exchange heat (named
/// `geometry<i>`, or `geometry<i>_<face>` for a tank's face); refused where the case conducts
/// no heat. With a Nusselt reference flux `k dT / L`, each exchanging tank face takes the
/// reference power through its area (the face of the tank's inner box); another wall's area
/// is not known, and a warning says so.
pub(super) fn wall_heat<const D: usize>(
    cx: &Ctx,
    shapes: &[Shape],
    conducts: bool,
    nusselt: Option<f64>,
    warnings: &mut Vec<String>,
) -> Result<WallsHeat, CaseError> {
    let mut out = Vec::with_capacity(shapes.len());
    let mut exchanging = Vec::new();
    let mut schedules = Vec::new();
    for (i, shape) in shapes.iter().enumerate() {
        let key = format!("geometry[{i}].thermal");
        let heat = match shape {
            Shape::FluidBox { .. } => PieceHeat::Whole(WallHeat::Adiabatic),
            Shape::WallBox { thermal, .. }
            | Shape::ObstacleBox { thermal, .. }
            | Shape::Cylinder { thermal, .. }
            | Shape::Sphere { thermal, .. } => match thermal {
                Some(spec) => {
                    let w = condition(cx, &key, spec, &mut schedules)?;
                    if w != WallHeat::Adiabatic {
                        if nusselt.is_some() {
                            warnings.push(format!(
                                "{}: geometry[{i}]: heat.csv gives no Nusselt number for it: only a tank face's area is known",
                                cx.loc.file.display()
                            ));
                        }
                        exchanging.push(HeatWall {
                            name: format!("geometry{i}"),
                            piece: i as u32,
                            face: None,
                            reference: None,
                        });
                    }
                    PieceHeat::Whole(w)
                }
                None => PieceHeat::Whole(WallHeat::Adiabatic),
            },
            Shape::Tank {
                walls,
                thermal,
                min,
                max,
            } => {
                let mut faces = Vec::new();
                for (name, spec) in thermal {
                    let fkey = format!("{key}.\"{name}\"");
                    if !walls.contains(name) {
                        return Err(cx.err(
                            &fkey,
                            format!("the tank has no wall on face `{name}` (its walls: {walls:?})"),
                        ));
                    }
                    let (axis, side) = face_named::<D>(cx, &fkey, name)?;
                    let (code, w) = (
                        face::of_box(axis, side),
                        condition(cx, &fkey, spec, &mut schedules)?,
                    );
                    if w != WallHeat::Adiabatic {
                        let area: f64 = (0..D)
                            .filter(|&k| k != axis)
                            .map(|k| max[k] - min[k])
                            .product();
                        exchanging.push(HeatWall {
                            name: format!("geometry{i}_{name}"),
                            piece: i as u32,
                            face: Some(code),
                            reference: nusselt.map(|q| q * area),
                        });
                    }
                    faces.push((code, w));
                }
                PieceHeat::Faces {
                    faces,
                    min: min.clone(),
                    max: max.clone(),
                }
            }
        };
        if !conducts && !heat.adiabatic() {
            return Err(cx.err(
                &key,
                "a thermal wall in a case whose fluids conduct no heat: give the fluids specific_heat and conductivity (or thermal_diffusivity)",
            ));
        }
        out.push(heat);
    }
    Ok(WallsHeat {
        pieces: out,
        exchanging,
        schedules,
    })
}
