//! Generalised Newtonian rheology (PHYSICS.md §4): the shear rate from the velocity
//! gradient, the Herschel–Bulkley effective viscosity with its two regularisations, and the
//! temperature laws of the rheological parameters.
//!
//! Herschel–Bulkley `tau = tau0 + K gd^n` covers Newtonian (`tau0 = 0, n = 1`), power law
//! (`tau0 = 0`) and Bingham (`n = 1`) fluids.

use crate::math::Real;
use cubecl::prelude::*;

/// Below this determinant the matrix that corrects the velocity gradient is not inverted: a
/// complete neighbourhood gives about 1, a half-space about 0.5^D, a few free-surface
/// neighbours less.
pub const MIN_CORRECTION_DETERMINANT: f32 = 0.05;

/// One neighbour's weight in the velocity gradient
/// `(grad v)_a = - sum_b V_b (v_a - v_b) (x) r_ab F_ab`: component `(i, j)` gains
/// `weight * v_ab[i] * r_ab[j]`. The same weight times `r_ab[i] r_ab[j]` builds the
/// correction matrix that makes the gradient of a linear field exact.
#[cube]
pub fn gradient_weight<F: Float>(vol_b: F, f: F) -> F {
    F::new(0.0) - vol_b * f
}

/// Shear rate `sqrt(D:D / 2)` from `D:D = sum_ij (g_ij + g_ji)^2`, `D = grad v + grad v^T`.
#[cube]
pub fn shear_rate<F: Real>(strain_rate_squared: F) -> F {
    F::sqrt_of(strain_rate_squared * F::new(0.5))
}

/// `K gd^(n-1)` at `gd >= gd_min > 0` (the caller clamps). Computed as `exp((n-1) ln gd)`:
/// `pow(0, negative)` is undefined on GPUs. Exactly `K` for `n = 1`, at any shear rate.
#[cube]
pub fn power_law_viscosity<F: Real>(k: F, n: F, gd: F) -> F {
    let mut mu = k;
    if n != F::new(1.0) {
        mu = k * F::exp_of((n - F::new(1.0)) * F::ln_of(gd));
    }
    mu
}

/// Papanastasiou's `phi(x) = (1 - exp(-x)) / x`, with its Taylor series where the quotient
/// loses precision (`phi(0) = 1`).
#[cube]
pub fn papanastasiou_phi<F: Real>(x: F) -> F {
    let mut phi = F::new(1.0) - x * F::new(0.5) + x * x / F::new(6.0);
    if x > F::new(1.0e-3) {
        phi = (F::new(1.0) - F::exp_of(F::new(0.0) - x)) / x;
    }
    phi
}

/// Papanastasiou / Zhu et al. (2005) regularised Herschel–Bulkley viscosity:
/// `min(K gd_e^(n-1) + tau0 m_r phi(m_r gd), mu_max)`, `gd_e = max(gd, gd_min)`.
#[cube]
pub fn papanastasiou_viscosity<F: Real>(
    k: F,
    n: F,
    tau0: F,
    m_r: F,
    gd: F,
    gd_min: F,
    mu_max: F,
) -> F {
    let mu = power_law_viscosity::<F>(k, n, F::max(gd, gd_min))
        + tau0 * m_r * papanastasiou_phi::<F>(m_r * gd);
    F::min(mu, mu_max)
}

/// Bi-viscosity Herschel–Bulkley viscosity: `min(K gd_e^(n-1) + tau0 / gd_e, mu_max)`, which
/// is `mu_max` wherever the yield term alone reaches it (also at `gd_e = 0`, without dividing).
#[cube]
pub fn bi_viscosity<F: Real>(k: F, n: F, tau0: F, gd: F, gd_min: F, mu_max: F) -> F {
    let gd_e = F::max(gd, gd_min);
    let mut mu = mu_max;
    if tau0 == F::new(0.0) {
        mu = F::min(power_law_viscosity::<F>(k, n, gd_e), mu_max);
    } else if tau0 < mu_max * gd_e {
        mu = F::min(power_law_viscosity::<F>(k, n, gd_e) + tau0 / gd_e, mu_max);
    }
    mu
}

/// Exponential (Pearson) law `p0 exp(-b (T - T0))`; `b < 0` makes `p` rise with temperature.
#[cube]
pub fn exponential_law<F: Real>(p0: F, b: F, t: F, t0: F) -> F {
    p0 * F::exp_of(F::new(0.0) - b * (t - t0))
}

/// Vogel–Fulcher–Tammann law `log10 p = A + B / (T - C)`, T in kelvin. At and below `C` the
/// law has no value: the parameter is `big` there (the viscosity cap then applies).
#[cube]
pub fn vft_law<F: Real>(a: F, b: F, c: F, t: F, ln10: F, big: F) -> F {
    let mut p = big;
    if t > c {
        p = F::exp_of(ln10 * (a + b / (t - c)));
    }
    p
}

/// Linear interpolation inside one segment `[t0, t1]` of a table (the caller finds the
/// segment and holds the end values outside the table).
#[cube]
pub fn table_segment<F: Float>(t: F, t0: F, p0: F, t1: F, p1: F) -> F {
    p0 + (p1 - p0) * (t - t0) / (t1 - t0)
}
