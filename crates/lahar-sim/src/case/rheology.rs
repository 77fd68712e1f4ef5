//! A fluid's rheology from its case-file table: Newtonian (`viscosity` or
//! `kinematic_viscosity`) or a member of the Herschel–Bulkley family (`[fluid.rheology]`),
//! each parameter a number or a law of temperature. Every combination that would give an
//! undefined viscosity (n < 1 at zero shear rate, an unregularised yield stress) is refused.

use super::context::Ctx;
use super::error::CaseError;
use super::schema::{
    FluidSpec, LawSpec, ParameterSpec, RegularisationSpec, RheologyModel, RheologySpec,
};
use crate::materials::{Parameter, Regularisation, Rheology};

/// Which values a parameter may take.
#[derive(Clone, Copy)]
pub(super) enum Range {
    NonNegative,
    Positive,
}

impl Range {
    fn check(self, cx: &Ctx, key: &str, v: f64) -> Result<f64, CaseError> {
        match self {
            Range::NonNegative => cx.non_negative(key, v),
            Range::Positive => cx.positive(key, v),
        }
    }
}

fn finite(cx: &Ctx, key: &str, v: f64) -> Result<f64, CaseError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(cx.err(key, format!("must be a finite number, found {v}")))
    }
}

pub(super) fn parameter(
    cx: &Ctx,
    key: &str,
    spec: &ParameterSpec,
    range: Range,
) -> Result<Parameter, CaseError> {
    Ok(match spec {
        ParameterSpec::Value(v) => Parameter::Constant(range.check(cx, key, *v)?),
        ParameterSpec::Law(LawSpec::Exponential {
            value,
            b,
            reference_temperature,
        }) => Parameter::Exponential {
            value: range.check(cx, &format!("{key}.value"), *value)?,
            b: finite(cx, &format!("{key}.b"), *b)?,
            reference: finite(
                cx,
                &format!("{key}.reference_temperature"),
                *reference_temperature,
            )?,
        },
        ParameterSpec::Law(LawSpec::Vft { a, b, c }) => Parameter::Vft {
            a: finite(cx, &format!("{key}.a"), *a)?,
            b: finite(cx, &format!("{key}.b"), *b)?,
            c: finite(cx, &format!("{key}.c"), *c)?,
        },
        ParameterSpec::Law(LawSpec::Table { temperature, value }) => {
            if temperature.len() != value.len() || temperature.len() < 2 {
                return Err(cx.err(
                    key,
                    format!(
                        "a table needs temperature and value lists of the same length, at least 2 (found {} and {})",
                        temperature.len(),
                        value.len()
                    ),
                ));
            }
            for (i, t) in temperature.iter().enumerate() {
                finite(cx, &format!("{key}.temperature"), *t)?;
                if i > 0 && *t <= temperature[i - 1] {
                    return Err(cx.err(
                        &format!("{key}.temperature"),
                        format!(
                            "temperatures must increase, found {} then {t}",
                            temperature[i - 1]
                        ),
                    ));
                }
            }
            for v in value {
                range.check(cx, &format!("{key}.value"), *v)?;
            }
            Parameter::Table {
                temperature: temperature.clone(),
                value: value.clone(),
            }
        }
    })
}

pub(super) fn rheology(cx: &mut Ctx, key: &str, fl: &FluidSpec) -> Result<Rheology, CaseError> {
    match (&fl.viscosity, &fl.kinematic_viscosity, &fl.rheology) {
        (Some(mu), None, None) => Ok(Rheology::newtonian(parameter(
            cx,
            &format!("{key}.viscosity"),
            mu,
            Range::NonNegative,
        )?)),
        (None, Some(nu), None) => Ok(Rheology::newtonian(
            parameter(
                cx,
                &format!("{key}.kinematic_viscosity"),
                nu,
                Range::NonNegative,
            )?
            .scaled(fl.rho0),
        )),
        (None, None, Some(r)) => non_newtonian(cx, &format!("{key}.rheology"), r),
        (None, None, None) => Err(cx.err(
            key,
            "missing viscosity (dynamic, Pa s), kinematic_viscosity (m^2/s) or a [fluid.rheology] table",
        )),
        _ => Err(cx.err(
            key,
            "give one of viscosity (dynamic), kinematic_viscosity or [fluid.rheology], not both",
        )),
    }
}

fn non_newtonian(cx: &mut Ctx, key: &str, r: &RheologySpec) -> Result<Rheology, CaseError> {
    let name = match r.model {
        RheologyModel::PowerLaw => "power_law",
        RheologyModel::Bingham => "bingham",
        RheologyModel::HerschelBulkley => "herschel_bulkley",
    };
    let wants_index = r.model != RheologyModel::Bingham;
    let wants_yield = r.model != RheologyModel::PowerLaw;
    let index = match (&r.index, wants_index) {
        (Some(n), true) => parameter(cx, &format!("{key}.index"), n, Range::Positive)?,
        (None, false) => Parameter::Constant(1.0),
        (None, true) => {
            return Err(cx.err(
                key,
                format!("model {name} needs the flow index `index` (n)"),
            ));
        }
        (Some(_), false) => {
            return Err(cx.err(
                &format!("{key}.index"),
                "a Bingham fluid has n = 1: use model = \"herschel_bulkley\" for another index",
            ));
        }
    };
    let yield_stress = match (&r.yield_stress, wants_yield) {
        (Some(t), true) => parameter(cx, &format!("{key}.yield_stress"), t, Range::NonNegative)?,
        (None, false) => Parameter::Constant(0.0),
        (None, true) => {
            return Err(cx.err(key, format!("model {name} needs `yield_stress` (tau0, Pa)")));
        }
        (Some(_), false) => {
            return Err(cx.err(
                &format!("{key}.yield_stress"),
                "a power-law fluid has no yield stress: use model = \"herschel_bulkley\"",
            ));
        }
    };
    let max_viscosity = match r.max_viscosity {
        Some(m) => cx.positive(&format!("{key}.max_viscosity"), m)?,
        None => f64::INFINITY,
    };
    let regularisation = match (r.regularisation, wants_yield) {
        (Some(RegularisationSpec::Papanastasiou), true) => {
            let time = r.regularisation_time.ok_or_else(|| {
                cx.err(
                    key,
                    "the papanastasiou regularisation needs `regularisation_time` (m_r, s)",
                )
            })?;
            Regularisation::Papanastasiou {
                time: cx.positive(&format!("{key}.regularisation_time"), time)?,
            }
        }
        (Some(RegularisationSpec::BiViscosity), true) => {
            if max_viscosity.is_infinite() {
                return Err(cx.err(
                    key,
                    "the bi_viscosity regularisation needs `max_viscosity` (mu_max, Pa s)",
                ));
            }
            Regularisation::BiViscosity
        }
        (None, true) => {
            return Err(cx.err(
                key,
                "a yield stress needs `regularisation` = \"papanastasiou\" or \"bi_viscosity\"",
            ));
        }
        (Some(_), false) => {
            return Err(cx.err(
                &format!("{key}.regularisation"),
                "only a fluid with a yield stress is regularised",
            ));
        }
        (None, false) => Regularisation::BiViscosity,
    };
    if r.regularisation_time.is_some() && regularisation == Regularisation::BiViscosity {
        return Err(cx.err(
            &format!("{key}.regularisation_time"),
            "only the papanastasiou regularisation has a regularisation time",
        ));
    }
    let min_shear_rate = cx.default_f64(&format!("{key}.min_shear_rate"), r.min_shear_rate, 0.0);
    let min_shear_rate = cx.non_negative(&format!("{key}.min_shear_rate"), min_shear_rate)?;
    let shear_thinning = index.constant().is_none_or(|n| n < 1.0);
    if shear_thinning && min_shear_rate == 0.0 {
        return Err(cx.err(
            key,
            "with n < 1 (or n depending on temperature) the viscosity K gd^(n-1) is infinite at rest: set `min_shear_rate` (gd_min, 1/s) above 0",
        ));
    }
    Ok(Rheology {
        consistency: parameter(
            cx,
            &format!("{key}.consistency"),
            &r.consistency,
            Range::NonNegative,
        )?,
        index,
        yield_stress,
        regularisation,
        min_shear_rate,
        max_viscosity,
    })
}
