//! A sealed box (PHYSICS.md §6, Lahar's addition): fluids that fill a box closed on every side
//! keep their total volume `V = sum_a m_a / rho_a` at its start, `V_0`.
//!
//! Why: with a uniform mass, continuity `d rho_a/dt = m sum_b v_ab . grad_a W_ab` is the time
//! derivative of the kernel sum `m sum_b W_ab`, so an interior particle's density follows the
//! kernel sum of its neighbourhood. That sum depends on the arrangement, not only on the
//! number of particles per volume: at h = 1.6 dp in 2-D, Wendland's sum on a hexagonal lattice
//! is 3.05e-4 below the square lattice's at the same area per particle. Where the box has a free
//! surface the surface rises or falls to absorb it; in a box full of fluid nothing does, and
//! the whole box's pressure level moves by `rho c^2` times it as the particles rearrange
//! (water, 1 m, c0 44 m/s: V grew by 2.4e-4 in 2 s and the level fell 470 Pa, 5 % of
//! `rho g H`, in step with it). The exact sealed box has `dV/dt = 0`: after each step every
//! fluid particle's pressure is moved by the one `dp = (V - V_0) / sum_a m_a / (rho_a c_a)^2`,
//! that is its density by `dp / c_a^2`, which puts V back at `V_0` (to second order in the
//! step's drift) and leaves every pressure difference as it was.

use cubecl::prelude::*;

/// Fluid particle `a`'s volume `m / rho` and compliance `m / (rho c)^2`, the change of its
/// volume per pascal.
#[cube]
pub fn volume_and_compliance<F: Float>(m: F, rho: F, c: F) -> (F, F) {
    let volume = m / rho;
    (volume, volume / (rho * c * c))
}

/// The pressure shift that takes the fluid's summed `volume` back to `target`, given its
/// summed compliance.
#[cube]
pub fn level_shift<F: Float>(volume: F, compliance: F, target: F) -> F {
    (volume - target) / compliance
}

/// A fluid particle's density after the box's pressure shift `dp`.
#[cube]
pub fn shifted_density<F: Float>(rho: F, c: F, dp: F) -> F {
    rho + dp / (c * c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shift from the summed volume and compliance returns the volume to its target to
    /// second order in the drift: a drift of 1e-4 leaves about 1e-8.
    #[test]
    fn the_shift_puts_the_volume_back() {
        let (m, c) = (0.4, 44.0);
        let rho: Vec<f64> = (0..100).map(|i| 1000.0 + 0.5 * i as f64).collect();
        let sums = |rho: &[f64]| {
            rho.iter().fold((0.0, 0.0), |s, &r| {
                let (v, k) = volume_and_compliance(m, r, c);
                (s.0 + v, s.1 + k)
            })
        };
        let target = sums(&rho).0;
        let drifted: Vec<f64> = rho.iter().map(|r| r * (1.0 - 1e-4)).collect();
        let (v, k) = sums(&drifted);
        assert!((v / target - 1.0 - 1e-4).abs() < 1e-7);
        let dp = level_shift(v, k, target);
        // The shift is the density drift's pressure, rho c^2 1e-4.
        assert!((dp / (1000.0 * c * c * 1e-4) - 1.0).abs() < 0.05, "{dp} Pa");
        let back: Vec<f64> = drifted.iter().map(|&r| shifted_density(r, c, dp)).collect();
        let err = sums(&back).0 / target - 1.0;
        assert!(err.abs() < 2e-8, "{err}");
    }
}
