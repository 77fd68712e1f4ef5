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
//!
//! Where the fluids expand with temperature (the rest-density form, PHYSICS.md §2), the box
//! holds the fluid's mean compression `V / R` instead, `R = sum_a m_a / rho0_a(T_a)` its rest
//! volume: the target is `V_0 R / R_0` ([`held_volume`]). Why: a box that holds its volume
//! while the fluid's rest volume changes moves its whole pressure level by `rho c^2` times
//! that change, as a rigid box full of a liquid does in nature. The lava lamp's cooling lava
//! took 0.61 % off R in 150 s, which took the lid's pressure from 22.5 Pa to 0.47 Pa and then
//! tore the oil from it; a lamp has a headspace (or an expansion volume) that keeps its level,
//! which this rule models, and which leaves every pressure difference as it was. Without
//! thermal expansion `R` stays `R_0` and the rule is the one above.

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

/// The volume a sealed box holds when its fluid's rest volume is `rest`: its volume at the
/// start, `start`, scaled by the rest volume's change from its start, `start_rest`.
#[cube]
pub fn held_volume<F: Float>(start: F, start_rest: F, rest: F) -> F {
    start * (rest / start_rest)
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

    /// A box whose fluid cools by a uniform 1e-3 of its rest density keeps its pressures
    /// (Cole, gamma 7) within 2 % of that drop when it holds its volume scaled by the rest
    /// volume; held at its volume, they fall by `rho c^2` 1e-3.
    #[test]
    fn the_held_volume_keeps_the_pressure_level_of_a_cooling_box() {
        use crate::eos::{cole_pressure, sound_speed, stiffness};
        let (m, rho0, c0, gamma) = (0.4, 1000.0, 44.0, 7.0);
        let b = stiffness(rho0, c0, gamma);
        let rho: Vec<f64> = (0..100).map(|i| rho0 + 0.05 * i as f64).collect();
        let pressures = |rho: &[f64], rest: f64| -> Vec<f64> {
            rho.iter()
                .map(|&r| cole_pressure(r, rest, b, gamma))
                .collect()
        };
        let sums = |rho: &[f64], rest: f64| {
            rho.iter().fold((0.0, 0.0), |s, &r| {
                let (v, k) = volume_and_compliance(m, r, sound_speed(r, rest, c0, gamma));
                (s.0 + v, s.1 + k)
            })
        };
        let (volume, rest_volume) = (sums(&rho, rho0).0, 100.0 * m / rho0);
        let before = pressures(&rho, rho0);
        let cooled = rho0 * (1.0 + 1e-3);
        let shifted = |target: f64| -> Vec<f64> {
            let (v, k) = sums(&rho, cooled);
            let dp = level_shift(v, k, target);
            let out: Vec<f64> = rho
                .iter()
                .map(|&r| shifted_density(r, sound_speed(r, cooled, c0, gamma), dp))
                .collect();
            pressures(&out, cooled)
        };
        let held = shifted(held_volume(volume, rest_volume, 100.0 * m / cooled));
        let fixed = shifted(volume);
        for (i, &r) in rho.iter().enumerate() {
            let drop = r * sound_speed(r, rho0, c0, gamma).powi(2) * 1e-3;
            assert!(
                (held[i] - before[i]).abs() < 0.02 * drop,
                "{i}: {} Pa",
                held[i] - before[i]
            );
            assert!(
                (before[i] - fixed[i] - drop).abs() < 0.02 * drop,
                "{i}: {} Pa",
                before[i] - fixed[i]
            );
        }
    }
}
