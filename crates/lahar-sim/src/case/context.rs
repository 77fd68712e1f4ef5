//! What every stage of a case build shares: the locator for errors (file, key, line and
//! column), the record of every default applied, and the checks of single values.

use super::error::{CaseError, Locator};
use crate::vector::{Vector, from_slice};

pub(super) struct Ctx<'a> {
    pub(super) loc: Locator<'a>,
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

    pub(super) fn vector<const D: usize>(
        &self,
        key: &str,
        v: &[f64],
    ) -> Result<Vector<D>, CaseError> {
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
    pub(super) fn ball<const D: usize>(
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

    pub(super) fn ordered_box<const D: usize>(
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

pub(super) fn axis_index(name: &str, dim: usize) -> Option<usize> {
    AXES[..dim].iter().position(|a| *a == name)
}
