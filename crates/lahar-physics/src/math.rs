//! The few transcendental functions the formulas need, behind one trait.
//!
//! Generic `F::sqrt` and friends panic when a `#[cube]` function is called from host code
//! (they exist only as expansions), so the formulas call `Real::sqrt_of` etc., whose host
//! bodies are the inherent std methods and whose device bodies are CubeCL intrinsics.

use cubecl::prelude::*;

#[cube]
pub trait Real: Float + CubeElement {
    fn sqrt_of(x: Self) -> Self;
    fn exp_of(x: Self) -> Self;
    fn ln_of(x: Self) -> Self;
    /// `x^y` for `x > 0`, as `exp(y ln x)`: `pow(0, negative)` is undefined on GPUs.
    fn powf_of(x: Self, y: Self) -> Self;
}

#[cube]
impl Real for f32 {
    #[inline(always)]
    fn sqrt_of(x: f32) -> f32 {
        x.sqrt()
    }
    #[inline(always)]
    fn exp_of(x: f32) -> f32 {
        x.exp()
    }
    #[inline(always)]
    fn ln_of(x: f32) -> f32 {
        x.ln()
    }
    #[inline(always)]
    fn powf_of(x: f32, y: f32) -> f32 {
        (y * x.ln()).exp()
    }
}

#[cube]
impl Real for f64 {
    #[inline(always)]
    fn sqrt_of(x: f64) -> f64 {
        x.sqrt()
    }
    #[inline(always)]
    fn exp_of(x: f64) -> f64 {
        x.exp()
    }
    #[inline(always)]
    fn ln_of(x: f64) -> f64 {
        x.ln()
    }
    #[inline(always)]
    fn powf_of(x: f64, y: f64) -> f64 {
        (y * x.ln()).exp()
    }
}
