//! Wendland C2 kernel (PHYSICS.md §1): `W = alpha_d/h^d (1 - q/2)^4 (2q + 1)`,
//! `F = (1/r) dW/dr = beta_d (q - 2)^3`, both zero for `q >= 2`.

use cubecl::prelude::*;

/// Normalisation constants for one dimension and smoothing length, computed once on the host
/// (in f64) and passed to the formulas as scalars.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KernelConsts {
    pub h: f64,
    /// `alpha_d / h^d`
    pub w_norm: f64,
    /// `beta_d`, which already holds its `h^-(d+2)`
    pub f_norm: f64,
}

impl KernelConsts {
    pub fn new(dim: usize, h: f64) -> Self {
        use std::f64::consts::PI;
        let (alpha, beta) = match dim {
            2 => (7.0 / (4.0 * PI), 35.0 / (32.0 * PI)),
            3 => (21.0 / (16.0 * PI), 105.0 / (128.0 * PI)),
            _ => panic!("dimension must be 2 or 3, got {dim}"),
        };
        let hd = h.powi(dim as i32);
        KernelConsts {
            h,
            w_norm: alpha / hd,
            f_norm: beta / (hd * h * h),
        }
    }

    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// The support squared, computed as `4 h h` (the pair cut-offs compare `r^2` with it).
    pub fn support2(&self) -> f64 {
        4.0 * self.h * self.h
    }
}

/// `W(q)`, `q = r/h`.
#[cube]
pub fn wendland_w<F: Float>(q: F, w_norm: F) -> F {
    let mut w = F::new(0.0);
    if q < F::new(2.0) {
        let s = F::new(1.0) - q * F::new(0.5);
        let s2 = s * s;
        w = w_norm * s2 * s2 * (F::new(2.0) * q + F::new(1.0));
    }
    w
}

/// `F(q) = (1/r) dW/dr`, so that `grad_a W_ab = F r_ab`. Non-positive.
#[cube]
pub fn wendland_f<F: Float>(q: F, f_norm: F) -> F {
    let mut f = F::new(0.0);
    if q < F::new(2.0) {
        let s = q - F::new(2.0);
        f = f_norm * s * s * s;
    }
    f
}
