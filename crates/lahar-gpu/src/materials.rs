//! The materials table as the device reads it: flat arrays per fluid and per
//! temperature-dependent parameter (`codes::PARAMETERS`; see `kernels::viscosity` for the
//! layout).

use lahar_physics::codes;
use lahar_sim::materials::{Fluid, Parameter, Regularisation};

/// Host copies of the arrays of `kernels::viscosity::Rheology`, in f32.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RheologyTables {
    pub law: Vec<u32>,
    pub c0: Vec<f32>,
    pub c1: Vec<f32>,
    pub c2: Vec<f32>,
    pub table_start: Vec<u32>,
    pub table_len: Vec<u32>,
    pub table_t: Vec<f32>,
    pub table_p: Vec<f32>,
    pub regularisation: Vec<u32>,
    pub time: Vec<f32>,
    pub min_shear_rate: Vec<f32>,
    pub max_viscosity: Vec<f32>,
    pub needs_shear_rate: Vec<u32>,
}

impl RheologyTables {
    pub fn of(fluids: &[Fluid]) -> Self {
        let mut t = RheologyTables::default();
        for f in fluids {
            let r = &f.rheology;
            // A fluid that conducts nothing: k 0, cp 1 (`Fluid::heat_properties`).
            let (k, cp) = match &f.thermal {
                Some(th) => (th.conductivity.clone(), th.specific_heat.clone()),
                None => (Parameter::Constant(0.0), Parameter::Constant(1.0)),
            };
            let parameters: [&Parameter; codes::PARAMETERS] =
                [&r.consistency, &r.index, &r.yield_stress, &k, &cp];
            for p in parameters {
                let (law, c) = match p {
                    Parameter::Constant(v) => (codes::LAW_CONSTANT, [*v, 0.0, 0.0]),
                    Parameter::Exponential {
                        value,
                        b,
                        reference,
                    } => (codes::LAW_EXPONENTIAL, [*value, *b, *reference]),
                    Parameter::Vft { a, b, c } => (codes::LAW_VFT, [*a, *b, *c]),
                    Parameter::Table { .. } => (codes::LAW_TABLE, [0.0; 3]),
                };
                t.law.push(law);
                t.c0.push(c[0] as f32);
                t.c1.push(c[1] as f32);
                t.c2.push(c[2] as f32);
                t.table_start.push(t.table_t.len() as u32);
                if let Parameter::Table { temperature, value } = p {
                    t.table_len.push(temperature.len() as u32);
                    t.table_t.extend(temperature.iter().map(|&x| x as f32));
                    t.table_p.extend(value.iter().map(|&x| x as f32));
                } else {
                    t.table_len.push(0);
                }
            }
            let (code, time) = match r.regularisation {
                Regularisation::Papanastasiou { time } => (codes::PAPANASTASIOU, time),
                Regularisation::BiViscosity => (codes::BI_VISCOSITY, 0.0),
            };
            t.regularisation.push(code);
            t.time.push(time as f32);
            t.min_shear_rate.push(r.min_shear_rate as f32);
            // An uncapped viscosity: the largest f32, which `min` leaves alone.
            t.max_viscosity.push((r.max_viscosity as f32).min(f32::MAX));
            t.needs_shear_rate.push(u32::from(r.needs_shear_rate()));
        }
        // Kernels index the table arrays only for table laws; keep them non-empty to bind.
        if t.table_t.is_empty() {
            t.table_t.push(0.0);
            t.table_p.push(0.0);
        }
        t
    }
}
