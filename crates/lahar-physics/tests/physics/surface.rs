//! The surface-tension interaction (`interaction::surface`) on a drop whose particles lie in
//! rings, a smooth interface with no lattice staircase: the curvature on both sides of the
//! interface and the pressure jump the force holds.

use lahar_physics::interaction::force::force_sums;
use lahar_physics::interaction::surface::{
    colour_pair, curvature_pair, has_normal, surface_acceleration, tension_share,
};
use lahar_physics::kernel::{KernelConsts, wendland_f};
use lahar_physics::vector::{V3, dot, sub, zero};

const DP: f64 = 0.01;

/// Rings of spacing `DP` about the origin out to `2 radius`, each ring's particles `DP` apart
/// and every other ring turned by half a spacing; whether each lies in the drop.
fn rings(radius: f64) -> Vec<(V3<f64>, bool)> {
    let mut points = Vec::new();
    for k in 0..(2.0 * radius / DP) as usize {
        let r = (k as f64 + 0.5) * DP;
        let count = (2.0 * std::f64::consts::PI * r / DP).round().max(1.0) as usize;
        for j in 0..count {
            let theta =
                (j as f64 + 0.5 * (k % 2) as f64) * 2.0 * std::f64::consts::PI / count as f64;
            let x = V3 {
                x: r * theta.cos(),
                y: r * theta.sin(),
                z: 0.0,
            };
            points.push((x, r < radius));
        }
    }
    points
}

/// What the drop's interface particles show: the colour-gradient-weighted mean curvature
/// times `radius` of the drop's side and of the ambient's, and the jump the force holds in
/// units of `sigma / radius`, `sum V f_r / (2 pi r)` over the particles.
fn drop_of(radius: f64) -> (f64, f64, f64) {
    let h = 1.3 * DP;
    let k = KernelConsts::new(2, h).normalised_on_lattice(2, DP);
    let support2 = k.support2();
    let vol = DP * DP;
    let points = rings(radius);
    let near = |a: usize, b: usize| {
        let r = sub(points[a].0, points[b].0, 2);
        let r2 = dot(r, r, 2);
        (r, r2, r2 < support2 && a != b)
    };
    let band: Vec<usize> = (0..points.len())
        .filter(|&a| {
            let x = points[a].0;
            (dot(x, x, 2).sqrt() - radius).abs() < 2.0 * support2.sqrt()
        })
        .collect();
    let mut grad = vec![zero::<f64>(); points.len()];
    for &a in &band {
        for b in 0..points.len() {
            let (r, r2, close) = near(a, b);
            if close {
                let partner = u32::from(!points[a].1);
                let fluid_b = u32::from(points[b].1);
                colour_pair(
                    &mut grad[a],
                    vol,
                    partner,
                    vol,
                    lahar_physics::codes::FLUID,
                    fluid_b,
                    r,
                    r2,
                    support2,
                    h,
                    k.f_norm,
                    2,
                );
            }
        }
    }
    let (mut sides, mut jump) = ([(0.0, 0.0); 2], 0.0);
    for &a in &band {
        if !has_normal(grad[a], h, 2) {
            continue;
        }
        let mut s = force_sums(zero::<f64>());
        for &b in &band {
            let (r, r2, close) = near(a, b);
            if close {
                let same = points[a].1 == points[b].1;
                let fab = wendland_f(r2.sqrt() / h, k.f_norm);
                curvature_pair(&mut s, grad[a], grad[b], same, !same, vol, r, r2, fab, h, 2);
            }
        }
        surface_acceleration(&mut s, grad[a], tension_share(1.0, 1.0), 1.0, h, 2);
        let g2 = dot(grad[a], grad[a], 2);
        let kappa = dot(s.surface, grad[a], 2) / g2;
        let side = &mut sides[usize::from(points[a].1)];
        side.0 += kappa * g2.sqrt();
        side.1 += g2.sqrt();
        let x = points[a].0;
        let r = dot(x, x, 2).sqrt();
        jump -= vol * dot(s.surface, x, 2) / r / (2.0 * std::f64::consts::PI * r);
    }
    let mean = |(sum, weight): (f64, f64)| sum / weight * radius;
    (mean(sides[1]), mean(sides[0]), jump * radius)
}

#[test]
fn a_smooth_drop_reads_its_curvature_on_both_sides_and_holds_its_jump() {
    // Measured at 10 and 20 dp across R: kappa R 1.058 and 1.028 on the drop's side, -0.952
    // and -0.975 on the ambient's (their mean 1.005 and 1.001), the jump 1.012 and 1.007 of
    // sigma / R. Normalised by the whole kernel moment (Adami et al.) the curvature reads
    // about 1.3 at every resolution.
    for radius in [10.0 * DP, 20.0 * DP] {
        let (inside, outside, jump) = drop_of(radius);
        eprintln!("R = {radius}: kappa R {inside:.4} inside, {outside:.4} outside; jump {jump:.4}");
        assert!((inside - 1.0).abs() < 0.08, "inside {inside}");
        assert!((outside + 1.0).abs() < 0.08, "outside {outside}");
        assert!(
            (0.5 * (inside - outside) - 1.0).abs() < 0.02,
            "{inside} and {outside}"
        );
        assert!((jump - 1.0).abs() < 0.03, "jump {jump}");
    }
}

#[test]
fn the_heavy_side_of_an_interface_takes_the_tension() {
    assert_eq!(tension_share(1000.0, 1000.0), 1.0);
    let (heavy, light) = (tension_share(1000.0, 1.0), tension_share(1.0, 1000.0));
    assert!((heavy + light - 2.0).abs() < 1e-12);
    assert!(light < 2.1e-3, "{light}");
}

#[test]
fn a_shared_interface_pressure_gives_both_sides_one_acceleration() {
    let (p_a, rho_a, p_b, rho_b): (f64, f64, f64, f64) = (250.0, 1000.0, 40.0, 1.2);
    let w_a = lahar_physics::pair::interface_weight(rho_a, rho_b);
    assert_eq!(
        w_a + lahar_physics::pair::interface_weight(rho_b, rho_a),
        2.0
    );
    let p = 0.5 * (w_a * p_a + (2.0 - w_a) * p_b);
    assert!(((p_a - p) / rho_a - (p - p_b) / rho_b).abs() < 1e-12);
    assert!(p > p_b && p - p_b < 1.0, "{p}");
}
