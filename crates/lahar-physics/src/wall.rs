//! Adami et al. (2012) dummy-wall extrapolation (PHYSICS.md §6). A wall particle w gathers,
//! over its fluid neighbours f, the sums `sum p_f W`, `sum rho_f r_wf W` (projected on the
//! acceleration `g - a_w` by the caller) and `sum W`.

use cubecl::prelude::*;

/// One fluid neighbour's contribution to the wall-pressure numerator:
/// `p_f W + rho_f ((g - a_w) . r_wf) W`.
#[cube]
pub fn adami_numerator<F: Float>(p_f: F, rho_f: F, accel_dot_r: F, w: F) -> F {
    (p_f + rho_f * accel_dot_r) * w
}

/// Wall pressure from the gathered sums: zero where no fluid is in reach, and never below
/// `floor` (0 for free surfaces, where each contribution is clamped already; the suction
/// floor in closed boxes).
#[cube]
pub fn adami_pressure<F: Float>(numerator: F, weight: F, floor: F) -> F {
    let mut p = F::new(0.0);
    if weight > F::new(0.0) {
        p = numerator / weight;
    }
    if p < floor {
        p = floor;
    }
    p
}

/// No-slip mirror velocity component: `2 v_w - <v_f>`, where `<v_f>` is the Shepard average
/// `sum v_f W / sum W` (the wall's own velocity where no fluid is in reach).
#[cube]
pub fn mirrored_velocity<F: Float>(v_w: F, sum_v_w: F, weight: F) -> F {
    let mut v = v_w;
    if weight > F::new(0.0) {
        v = F::new(2.0) * v_w - sum_v_w / weight;
    }
    v
}
