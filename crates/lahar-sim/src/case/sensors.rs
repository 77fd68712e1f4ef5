//! Probes and gauges of a case: sensor points (moved into the fluid along a face normal, with
//! the fraction below which they are dry) and vertical gauge lines.

use super::context::Ctx;
use super::error::CaseError;
use super::schema::CaseFile;
use crate::probes::{Gauge, Probe};
use crate::vector::{Vector, norm};

pub(super) fn gauges<const D: usize>(
    cx: &Ctx,
    f: &CaseFile,
    dp: f64,
) -> Result<Vec<Gauge<D>>, CaseError> {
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

    Ok(gauges)
}

pub(super) fn build_probes<const D: usize>(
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
        let min_fraction = cx.default_f64(&format!("{key}.min_fraction"), p.min_fraction, 0.5);
        if !(0.0..=1.0).contains(&min_fraction) {
            return Err(cx.err(
                &format!("{key}.min_fraction"),
                format!("must lie in [0, 1], found {min_fraction}"),
            ));
        }
        probes.push(Probe {
            name: p.name.clone(),
            sensor,
            point,
            min_fraction,
        });
    }
    Ok(probes)
}
