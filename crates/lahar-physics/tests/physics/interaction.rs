//! The interaction layer's host calls: vectors of a 2-D case keep a zero third component,
//! the velocity gradient's correction inverts its matrix, the kernel-gradient correction
//! makes a lattice gradient exact, and the rules of what a neighbour is.

use lahar_physics::codes::{ADIABATIC, FLUID, HEAT_FLUX, ISOTHERMAL, WALL};
use lahar_physics::interaction::correction::{corrected, correction_matrix, correction_pair};
use lahar_physics::interaction::gradient::{GradientSums, shear_rate_of, velocity_gradient};
use lahar_physics::interaction::{OTHER_FLUID, SAME_FLUID, WALL_NEIGHBOUR, relation};
use lahar_physics::kernel::{KernelConsts, wendland_f};
use lahar_physics::matrix::{M3, zero_matrix};
use lahar_physics::vector::{V3, add_scaled, dot, sub};

#[test]
fn a_2d_vector_never_touches_its_third_component() {
    let a = V3 {
        x: 1.0,
        y: 2.0,
        z: 7.0,
    };
    let b = V3 {
        x: 0.5,
        y: 0.25,
        z: 9.0,
    };
    assert_eq!(
        sub(a, b, 2),
        V3 {
            x: 0.5,
            y: 1.75,
            z: 0.0
        }
    );
    assert_eq!(dot(a, b, 2), 1.0);
    assert_eq!(dot(a, b, 3), 64.0);
    let mut acc = V3 {
        x: 0.0,
        y: 0.0,
        z: 0.0,
    };
    add_scaled(&mut acc, 2.0, a, 2);
    assert_eq!(
        acc,
        V3 {
            x: 2.0,
            y: 4.0,
            z: 0.0
        }
    );
}

/// The corrected gradient is `G M^-1`: with `G = A M` it returns `A`, in 2-D and 3-D.
#[test]
fn the_correction_recovers_a_gradient_through_its_matrix() {
    let m3 = [[2.0, 0.3, -0.4], [0.3, 1.5, 0.2], [-0.4, 0.2, 1.1]];
    let a3 = [[0.3, -1.2, 0.4], [0.7, 0.05, -0.9], [0.2, 1.1, -0.35]];
    check(&m3, &a3);
    check(&[[1.2, -0.25], [-0.25, 0.8]], &[[0.3, -1.2], [0.7, 0.05]]);
}

fn check<const D: usize>(m: &[[f64; D]; D], a: &[[f64; D]; D]) {
    let g: [[f64; D]; D] =
        std::array::from_fn(|i| std::array::from_fn(|j| (0..D).map(|l| a[i][l] * m[l][j]).sum()));
    // The sums hold the upper triangle only.
    let upper: [[f64; D]; D] =
        std::array::from_fn(|i| std::array::from_fn(|j| if j >= i { m[i][j] } else { 0.0 }));
    let sums = GradientSums {
        gradient: M3::of(&g),
        moment: M3::of(&upper),
    };
    let got = velocity_gradient(&sums, D as u32).to::<D>();
    for i in 0..D {
        for j in 0..D {
            assert!(
                (got[i][j] - a[i][j]).abs() < 1e-12,
                "{D}-D ({i}, {j}): {got:?}"
            );
        }
    }
    // Simple shear v_x = 2 y has shear rate 2 whatever the dimension.
    let mut shear = [[0.0; D]; D];
    shear[0][1] = 2.0;
    assert!((shear_rate_of(&M3::of(&shear), D as u32) - 2.0).abs() < 1e-15);
}

#[test]
fn a_neighbour_is_of_the_same_fluid_of_another_or_a_wall() {
    assert_eq!(relation(0, FLUID, 0), SAME_FLUID);
    assert_eq!(relation(0, FLUID, 1), OTHER_FLUID);
    // A wall is a wall whatever fluid it was built with.
    assert_eq!(relation(1, WALL, 1), WALL_NEIGHBOUR);
}

/// A wall's pressure with one fluid neighbour in tension: clamped, that neighbour counts as 0
/// (its contribution is clamped before the average, not after); unclamped, the average goes
/// negative but never below the suction floor, the pressure at the least density allowed.
#[test]
fn a_wall_clamps_each_contribution_and_keeps_above_the_suction_floor() {
    use lahar_physics::eos::{Eos, cole_pressure};
    use lahar_physics::interaction::wall::{
        ANY_FLUID, suction_floor, wall_pair, wall_pressure, wall_sums,
    };
    let eos = Eos::<f64> {
        rho0: 1000.0,
        stiffness: 2.0e5,
        gamma: 7.0,
        expansion: 0.0,
        reference_temperature: 0.0,
    };
    let wall = |clamp: u32, tension: f64| {
        let mut s = wall_sums();
        let none = V3::of(&[0.0, 0.0]);
        for (p, x) in [(1000.0, 0.01), (tension, -0.01)] {
            let r = V3::of(&[x, 0.0]);
            wall_pair(
                &mut s,
                FLUID,
                0,
                ANY_FLUID,
                p,
                1000.0,
                none,
                r,
                dot(r, r, 2),
                none,
                0.013,
                1.0,
                clamp,
                2,
            );
        }
        wall_pressure(&s, suction_floor(&eos, clamp, 0.9))
    };
    // Two neighbours at equal weight: the mean of 1000 Pa and the clamped tension.
    assert!(
        (wall(1, -3000.0) - 500.0).abs() < 1e-9,
        "{}",
        wall(1, -3000.0)
    );
    assert!(
        (wall(0, -3000.0) + 1000.0).abs() < 1e-9,
        "{}",
        wall(0, -3000.0)
    );
    let floor = cole_pressure(900.0, 1000.0, 2.0e5, 7.0);
    assert_eq!(wall(0, -1.0e7), floor);
    assert!(floor > -2.0e5);
}

/// A wall between water (fluid 0) and air (fluid 1) under gravity: the sums of each fluid
/// alone give that fluid's own pressure extrapolated with its own density, the sums over both
/// the Shepard mean that a wall shows a single fluid.
#[test]
fn a_wall_shows_each_fluid_its_own_extrapolated_pressure() {
    use lahar_physics::interaction::wall::{ANY_FLUID, wall_pair, wall_pressure, wall_sums};
    let (h, g) = (0.013, V3::of(&[0.0, -9.81]));
    // Water below the wall particle, air beside it, at the same distance.
    let neighbours = [(0, 100.0, 1000.0, [0.0, 0.01]), (1, 5.0, 1.0, [-0.01, 0.0])];
    let wall = |of_fluid: u32| {
        let mut s = wall_sums();
        for (fluid, p, rho, r) in neighbours {
            let r = V3::of(&r);
            wall_pair(
                &mut s,
                FLUID,
                fluid,
                of_fluid,
                p,
                rho,
                V3::of(&[0.0, 0.0]),
                r,
                dot(r, r, 2),
                g,
                h,
                1.0,
                0,
                2,
            );
        }
        wall_pressure(&s, f64::MIN)
    };
    // r = x_w - x_f: the wall lies 0.01 above the water, which it extrapolates to
    // 100 - 1000 * 9.81 * 0.01 Pa; the air beside it gives its own 5 Pa.
    let water = 100.0 - 1000.0 * 9.81 * 0.01;
    assert!((wall(0) - water).abs() < 1e-9, "{}", wall(0));
    assert!((wall(1) - 5.0).abs() < 1e-12, "{}", wall(1));
    assert!(
        (wall(ANY_FLUID) - 0.5 * (water + 5.0)).abs() < 1e-9,
        "{}",
        wall(ANY_FLUID)
    );
}

/// The kernel-gradient sum `sum_b V_b (f_b - f_a) grad_a W_ab` of the linear field
/// `f = 3 x - 2 y` on a square lattice at h = 1.3 dp, around a particle whose neighbours fill
/// the lattice below height `top` (all of them for `top` infinite), with and without the
/// correction matrix; and that matrix.
fn lattice_gradient(top: f64) -> ([f64; 2], [f64; 2], M3<f64>) {
    let (dp, h) = (0.1, 0.13);
    let k = KernelConsts::new(2, h);
    let field = |x: f64, y: f64| 3.0 * x - 2.0 * y;
    let neighbours: Vec<V3<f64>> = (-3i32..=3)
        .flat_map(|i| (-3i32..=3).map(move |j| (i, j)))
        .filter(|&(i, j)| (i, j) != (0, 0) && j as f64 * dp <= top)
        .map(|(i, j)| V3 {
            x: -(i as f64) * dp,
            y: -(j as f64) * dp,
            z: 0.0,
        })
        .collect();
    let vol = dp * dp;
    let mut moment = zero_matrix();
    for r in &neighbours {
        correction_pair(
            &mut moment,
            vol,
            *r,
            dot(*r, *r, 2),
            k.support2(),
            h,
            k.f_norm,
            2,
        );
    }
    let l = correction_matrix(&moment, 2);
    let (mut raw, mut fixed) = ([0.0; 2], [0.0; 2]);
    for r in &neighbours {
        let f = wendland_f(dot(*r, *r, 2).sqrt() / h, k.f_norm);
        let df = field(-r.x, -r.y) * vol * f;
        let c = corrected(&l, *r, 2);
        for (out, d) in [(&mut raw, *r), (&mut fixed, c)] {
            out[0] += df * d.x;
            out[1] += df * d.y;
        }
    }
    (raw, fixed, l)
}

/// At the paper's h = 1.3 dp the lattice gradient is 2.6 % short; corrected, it is exact. A
/// particle above the fluid's surface (a splash) has too incomplete a neighbourhood to
/// correct: its matrix is the identity. The top row is barely corrected, the next one more.
#[test]
fn the_kernel_correction_makes_the_lattice_gradient_exact_and_leaves_a_surface_alone() {
    let (raw, fixed, l) = lattice_gradient(f64::INFINITY);
    assert!((raw[0] / 3.0 - 0.974).abs() < 0.002, "raw {raw:?}");
    assert!((raw[1] / -2.0 - 0.974).abs() < 0.002, "raw {raw:?}");
    assert!(
        (fixed[0] - 3.0).abs() < 1e-12 && (fixed[1] + 2.0).abs() < 1e-12,
        "{fixed:?}"
    );
    assert!(
        (l.x.x - 1.0 / 0.974).abs() < 0.002 && l.x.y.abs() < 1e-12,
        "{l:?}"
    );
    let (_, _, above) = lattice_gradient(-0.1);
    assert_eq!(
        above.to::<2>(),
        [[1.0, 0.0], [0.0, 1.0]],
        "a row above the fluid"
    );
    let (_, _, surface) = lattice_gradient(0.0);
    assert!(
        surface.y.y > 1.0 && surface.y.y < 1.05,
        "the top row: {surface:?}"
    );
    let (_, _, below) = lattice_gradient(0.1);
    assert!(
        below.y.y > 1.05 && below.y.y < 1.5,
        "one row down: {below:?}"
    );
}

/// The force constants of water in 2-D with every optional term off.
fn water_consts(k: &KernelConsts) -> lahar_physics::interaction::force::ForceConsts<f64> {
    lahar_physics::interaction::force::ForceConsts {
        h: k.h,
        f_norm: k.f_norm,
        support2: k.support2(),
        h2: k.h * k.h,
        diffusion: 0,
        hydrostatic: 0,
        delta_h_c0: 0.0,
        rho0: 1000.0,
        c0: 20.0,
        artificial: 0,
        alpha_h: 0.0,
        wall_alpha_h: 0.0,
        wall_normal: 0,
        gravity: V3::of(&[0.0, -9.81]),
        several_rest_densities: false,
        stiffness: 1e5,
        gamma: 7.0,
        correct: 0,
        measure: 0,
        thermal: false,
        expansion: 0.0,
        rest_expansion: 0.0,
        reference_temperature: 0.0,
        number_density: 0,
        repulsion: 0.0,
        interface_pressure: lahar_physics::codes::OWN_PRESSURE,
        reference_pressure: 0.0,
        fluid_walls: 0,
        surface: 0,
        partner: lahar_physics::interaction::surface::NO_PARTNER,
        sigma: 0.0,
    }
}

/// A particle of water at rest in 2-D; a wall particle lies 0.005 behind a face of normal
/// `+y`.
fn water_point(kind: u32) -> lahar_physics::interaction::force::ForcePoint<f64> {
    let wall = kind == WALL;
    lahar_physics::interaction::force::ForcePoint {
        v: V3::of(&[0.0, 0.0]),
        v_viscous: V3::of(&[0.0, 0.0]),
        rho: 1000.0,
        p: 100.0,
        m: 0.1,
        mu: 1e-3,
        c: 20.0,
        kind,
        fluid: 0,
        rho0: 1000.0,
        normal: V3::of(&[0.0, if wall { 1.0 } else { 0.0 }]),
        depth: if wall { 0.005 } else { 0.0 },
        t: 300.0,
        k: if wall { 0.0 } else { 0.6 },
        thermal: ADIABATIC,
        q: 0.0,
        colour: V3::of(&[0.0, 0.0]),
    }
}

/// The force sums of fluid particle `a` from neighbour `b` at `r = x_a - x_b`, with water's
/// constants as `with` changes them.
fn pair_sums(
    a: &lahar_physics::interaction::force::ForcePoint<f64>,
    b: &lahar_physics::interaction::force::ForcePoint<f64>,
    r: V3<f64>,
    with: impl Fn(
        lahar_physics::interaction::force::ForceConsts<f64>,
    ) -> lahar_physics::interaction::force::ForceConsts<f64>,
) -> lahar_physics::interaction::force::ForceSums<f64> {
    use lahar_physics::interaction::force::{force_pair, force_sums};
    use lahar_physics::matrix::identity;
    let consts = with(water_consts(&KernelConsts::new(2, 0.013)));
    let mut s = force_sums(V3::of(&[0.0, 0.0]));
    force_pair(&mut s, a, b, &identity(), r, dot(r, r, 2), &consts, 2);
    s
}

/// The heat sums of fluid particle `a` from neighbour `b` at `r = x_a - x_b`.
fn heat_of(
    a: &lahar_physics::interaction::force::ForcePoint<f64>,
    b: &lahar_physics::interaction::force::ForcePoint<f64>,
    r: V3<f64>,
) -> f64 {
    pair_sums(a, b, r, |k| {
        lahar_physics::interaction::force::ForceConsts { thermal: true, ..k }
    })
    .heat
}

/// Heat flows from the hotter particle to the colder, and what one gains the other loses:
/// `m_a (cp_a dT_a/dt) + m_b (cp_b dT_b/dt) = 0`, with conductivities that differ (the
/// harmonic mean is symmetric).
#[test]
fn heat_flows_from_hot_to_cold_and_a_pair_conserves_it() {
    use lahar_physics::interaction::force::ForcePoint;
    let hot = ForcePoint::<f64> {
        t: 350.0,
        k: 0.6,
        m: 0.1,
        rho: 1001.0,
        ..water_point(FLUID)
    };
    let cold = ForcePoint::<f64> {
        t: 290.0,
        k: 2.4,
        m: 0.12,
        rho: 999.0,
        ..water_point(FLUID)
    };
    let r = V3::of(&[0.008, -0.003]);
    let to_hot = heat_of(&hot, &cold, r);
    let to_cold = heat_of(&cold, &hot, V3::of(&[-0.008, 0.003]));
    assert!(to_hot < 0.0 && to_cold > 0.0, "{to_hot} {to_cold}");
    let balance = hot.m * to_hot + cold.m * to_cold;
    assert!(
        balance.abs() < 1e-15 * (hot.m * to_hot).abs(),
        "{balance:e}"
    );
    // At equal temperatures nothing flows.
    assert_eq!(heat_of(&hot, &ForcePoint { t: 350.0, ..cold }, r), 0.0);
}

/// Each thermal wall shows a fluid particle the temperature of the linear profile it implies
/// at the wall particle: through `T_w` on the face (isothermal), with gradient `-q / k` across
/// it (heat flux), or the particle's own (adiabatic: no flux).
#[test]
fn a_thermal_wall_extends_a_linear_profile_through_its_face() {
    use lahar_physics::interaction::force::ForcePoint;
    use lahar_physics::interaction::heat::wall_temperature_difference;
    let h = 0.013;
    // The wall particle lies 0.005 behind its face (normal +y); the fluid particle 0.007
    // in front of it and 0.004 along it.
    let r = V3::of(&[0.004, 0.012]);
    let wall = |thermal: u32, t: f64, q: f64| ForcePoint::<f64> {
        thermal,
        t,
        q,
        ..water_point(WALL)
    };
    let fluid = ForcePoint::<f64> {
        t: 307.0,
        ..water_point(FLUID)
    };
    // T = 300 + 1000 y' with y' the height above the face: 307 at the fluid particle,
    // 295 at the wall particle.
    let iso = wall_temperature_difference(&fluid, &wall(ISOTHERMAL, 300.0, 0.0), r, h, 2);
    assert!((iso - 12.0).abs() < 1e-12, "{iso}");
    // A flux of 600 W/m^2 into water (k 0.6) is the gradient -1000 K/m along +y.
    let flux = wall_temperature_difference(&fluid, &wall(HEAT_FLUX, 0.0, 600.0), r, h, 2);
    assert!((flux + 12.0).abs() < 1e-12, "{flux}");
    let none = wall_temperature_difference(&fluid, &wall(ADIABATIC, 0.0, 600.0), r, h, 2);
    assert_eq!(none, 0.0);
    // A hot isothermal wall heats the particle, a flux into the fluid too; an adiabatic one
    // leaves it alone.
    assert!(heat_of(&fluid, &wall(ISOTHERMAL, 400.0, 0.0), r) > 0.0);
    assert!(heat_of(&fluid, &wall(HEAT_FLUX, 0.0, 600.0), r) > 0.0);
    assert_eq!(heat_of(&fluid, &wall(ADIABATIC, 400.0, 0.0), r), 0.0);
    // A particle pushed onto the face sees the gradient of one at h/4 in front of it.
    let on_face = V3::of(&[0.0, 0.005]);
    let held = wall_temperature_difference(&fluid, &wall(ISOTHERMAL, 300.0, 0.0), on_face, h, 2);
    assert!(
        (held - 7.0 * (1.0 + 0.005 / (0.25 * h))).abs() < 1e-12,
        "{held}"
    );
}

/// Artificial viscosity scales with `alpha_h` in fluid pairs and with `wall_alpha_h` in wall
/// pairs (the case's `wall_factor`), and nothing else in the pair depends on either.
#[test]
fn the_artificial_viscosity_of_a_wall_pair_takes_the_wall_factor() {
    use lahar_physics::interaction::force::{ForceConsts, ForcePoint, force_pair, force_sums};
    use lahar_physics::matrix::identity;
    let k = KernelConsts::new(2, 0.013);
    let point = |kind: u32, v: f64| ForcePoint::<f64> {
        v: V3::of(&[v, -0.5 * v]),
        v_viscous: V3::of(&[v, 0.0]),
        ..water_point(kind)
    };
    let consts = |alpha: f64, wall_alpha: f64| ForceConsts::<f64> {
        artificial: 1,
        alpha_h: alpha * k.h,
        wall_alpha_h: wall_alpha * k.h,
        ..water_consts(&k)
    };
    let a = point(FLUID, 1.0);
    let r = V3::of(&[-0.01, 0.004]);
    let r2 = dot(r, r, 2);
    let sums = |b: &ForcePoint<f64>, k: &ForceConsts<f64>| {
        let mut s = force_sums(V3::of(&[0.0, 0.0]));
        force_pair(&mut s, &a, b, &identity(), r, r2, k, 2);
        s
    };
    for (b, name) in [(point(FLUID, -1.0), "fluid"), (point(WALL, 0.0), "wall")] {
        let base = sums(&b, &consts(0.1, 0.1));
        let fluid_doubled = sums(&b, &consts(0.2, 0.1));
        let wall_doubled = sums(&b, &consts(0.1, 0.2));
        assert!(
            base.artificial.x.abs() > 0.0,
            "{name}: no artificial viscosity"
        );
        let (doubled, same) = if b.kind == WALL {
            (wall_doubled, fluid_doubled)
        } else {
            (fluid_doubled, wall_doubled)
        };
        assert!(
            (doubled.artificial.x - 2.0 * base.artificial.x).abs()
                < 1e-12 * base.artificial.x.abs(),
            "{name}"
        );
        assert_eq!(same.artificial, base.artificial, "{name}");
        assert_eq!(doubled.pressure, base.pressure, "{name}");
    }
}

/// With `wall_normal`, a wall pair's artificial viscosity sees only the relative velocity
/// along the wall's normal while the fluid particle is in front of the wall's face: none for a
/// particle sliding along the wall (which the whole-velocity form brakes), and for an oblique
/// approach exactly what the head-on part alone would give. Behind the face, and in fluid
/// pairs, it is the whole-velocity form.
#[test]
fn a_wall_damps_only_the_approach_along_its_normal() {
    use lahar_physics::interaction::force::{ForceConsts, ForcePoint, force_pair, force_sums};
    use lahar_physics::matrix::identity;
    let k = KernelConsts::new(2, 0.013);
    let point = |kind: u32, v: [f64; 2]| ForcePoint::<f64> {
        v: V3::of(&v),
        v_viscous: V3::of(&v),
        mu: 0.0,
        ..water_point(kind)
    };
    let consts = |normal: u32| ForceConsts::<f64> {
        artificial: 1,
        alpha_h: 0.1 * k.h,
        wall_alpha_h: 0.1 * k.h,
        wall_normal: normal,
        ..water_consts(&k)
    };
    // The wall particle lies below and ahead of the fluid particle, 0.005 behind its face:
    // the fluid particle is 0.005 in front of the face.
    let av_at = |r: V3<f64>, v: [f64; 2], kind_b: u32, normal: u32| {
        let mut s = force_sums(V3::of(&[0.0, 0.0]));
        let b = point(kind_b, [0.0, 0.0]);
        let r2 = dot(r, r, 2);
        force_pair(
            &mut s,
            &point(FLUID, v),
            &b,
            &identity(),
            r,
            r2,
            &consts(normal),
            2,
        );
        s.artificial
    };
    let av =
        |v: [f64; 2], kind_b: u32, normal: u32| av_at(V3::of(&[-0.004, 0.01]), v, kind_b, normal);
    let sliding = [1.0, 0.0];
    assert!(
        av(sliding, WALL, 0).x.abs() > 0.0,
        "the whole-velocity form brakes a slide"
    );
    assert_eq!(av(sliding, WALL, 1), V3::of(&[0.0, 0.0]));
    let oblique = av([0.7, -1.0], WALL, 1);
    let head_on = av([0.0, -1.0], WALL, 0);
    assert!(oblique.y.abs() > 0.0);
    for (o, h) in [(oblique.x, head_on.x), (oblique.y, head_on.y)] {
        assert!(
            (o - h).abs() <= 1e-12 * h.abs(),
            "{oblique:?} against {head_on:?}"
        );
    }
    // Behind the face (0.003 above a wall particle 0.005 deep) the whole velocity is damped.
    let behind = V3::of(&[-0.004, 0.003]);
    assert!(av_at(behind, sliding, WALL, 1).x.abs() > 0.0);
    assert_eq!(
        av_at(behind, sliding, WALL, 1),
        av_at(behind, sliding, WALL, 0)
    );
    assert_eq!(av(sliding, FLUID, 1), av(sliding, FLUID, 0));
}

/// The kernel moment the force interaction measures: on a complete 2-D lattice of spacing dp
/// (fluid above a wall row, as at a floor) it is the lattice moment, and the neighbourhood
/// counts as complete; with the rows above the particle empty (a free surface) it does not
/// count.
#[test]
fn the_force_interaction_measures_the_kernel_moment_where_the_neighbourhood_is_complete() {
    use lahar_physics::interaction::force::{
        ForceConsts, ForcePoint, force_pair, force_sums, packing,
    };
    use lahar_physics::matrix::identity;
    let dp = 0.01;
    let k = KernelConsts::new(2, 1.3 * dp);
    let consts = ForceConsts::<f64> {
        measure: 1,
        ..water_consts(&k)
    };
    let point = |kind: u32| ForcePoint::<f64> {
        p: 0.0,
        m: 1000.0 * dp * dp,
        ..water_point(kind)
    };
    let measure = |top: i64| {
        let mut s = force_sums(V3::of(&[0.0, -9.81]));
        for i in -3..=3i64 {
            for j in -3..=top {
                if (i, j) != (0, 0) {
                    let kind = if j <= -2 { WALL } else { FLUID };
                    let r = V3::of(&[-(i as f64) * dp, -(j as f64) * dp]);
                    let r2 = dot(r, r, 2);
                    force_pair(
                        &mut s,
                        &point(FLUID),
                        &point(kind),
                        &identity(),
                        r,
                        r2,
                        &consts,
                        2,
                    );
                }
            }
        }
        packing(&s, k.h, 2)
    };
    let (moment, complete) = measure(3);
    assert_eq!(complete, 1.0);
    assert!((moment - k.lattice_moment(2, dp)).abs() < 1e-12, "{moment}");
    assert!((moment - 0.9739).abs() < 1e-4, "{moment}");
    assert_eq!(measure(0), (0.0, 0.0), "a free surface");
}

/// Particle shifting on a square lattice at h = 1.3 dp: a particle inside the fluid moves
/// towards a gap (the neighbour at +x a little further out, or missing), one with a complete
/// lattice does not move (its density and velocity carried along a shift to first order),
/// and one in the top row of a free surface or on a wall (the rows
/// below it wall particles) stays where it is.
#[test]
fn an_inner_particle_shifts_into_a_gap_and_a_surface_particle_stays() {
    use lahar_physics::interaction::shifting::{
        SURFACE_MOMENT, ShiftConsts, carried_scalar, carried_velocity, shift, shift_pair,
        shift_sums, surface_moment,
    };
    use lahar_physics::kernel::wendland_w;
    let (dp, h) = (0.1, 0.13);
    let k = KernelConsts::new(2, h);
    let consts = ShiftConsts {
        h,
        support2: k.support2(),
        w_norm: k.w_norm,
        f_norm: k.f_norm,
        w_dp: wendland_w(dp / h, k.w_norm),
    };
    // The lattice neighbours `kind(i, j)` gives as `(kind, fluid)` (none where it gives
    // `None`; the particle is of fluid 0), the one at `moved` moved `out` of its distance
    // further out, in the density `1000 + 10 x`, the temperature `300 - 4 y` and the velocity
    // `(0.5 y, -0.2 x)`: the shift, the surface moment, and the carried density, temperature
    // and velocity.
    type Lattice<'a> = &'a dyn Fn(i32, i32) -> Option<(u32, u32)>;
    let sums = |kind: Lattice, moved: (i32, i32), out: f64| {
        let mut s = shift_sums();
        let still = V3 {
            x: 0.0,
            y: 0.0,
            z: 0.0,
        };
        for (i, j) in (-3i32..=3).flat_map(|i| (-3i32..=3).map(move |j| (i, j))) {
            let Some((kind, fluid_b)) = kind(i, j).filter(|_| (i, j) != (0, 0)) else {
                continue;
            };
            let stretch = if (i, j) == moved { 1.0 + out } else { 1.0 };
            let r = V3 {
                x: -(i as f64) * dp * stretch,
                y: -(j as f64) * dp * stretch,
                z: 0.0,
            };
            let (x, y) = (-r.x, -r.y);
            let v = V3 {
                x: 0.5 * y,
                y: -0.2 * x,
                z: 0.0,
            };
            shift_pair(
                &mut s,
                0,
                1000.0,
                300.0,
                still,
                kind,
                fluid_b,
                1000.0 + 10.0 * x,
                300.0 - 4.0 * y,
                v,
                dp * dp,
                r,
                dot(r, r, 2),
                &consts,
                2,
            );
        }
        s
    };
    let shifted = |kind: Lattice, moved: (i32, i32), out: f64| -> ([f64; 2], f64) {
        let s = sums(kind, moved, out);
        (shift(&s, h, 2).to::<2>(), surface_moment(&s, 2))
    };
    let fluid = |_, _| Some((FLUID, 0u32));
    // The carried fields follow the shift to first order, short by the lattice's moment.
    let s = sums(&fluid, (1, 0), 0.0);
    let dr = V3 {
        x: 0.01,
        y: -0.02,
        z: 0.0,
    };
    let drho = carried_scalar(s.density, dr, 2) / (10.0 * dr.x);
    let dt = carried_scalar(s.temperature, dr, 2) / (-4.0 * dr.y);
    let dv = carried_velocity(&s, dr, 2);
    let (dvx, dvy) = (dv.x / (0.5 * dr.y), dv.y / (-0.2 * dr.x));
    for (what, ratio) in [
        ("density", drho),
        ("temperature", dt),
        ("velocity x", dvx),
        ("velocity y", dvy),
    ] {
        assert!(
            (ratio - 0.974).abs() < 0.002,
            "carried {what}: {ratio} of dr . grad"
        );
    }
    let (full, moment) = shifted(&fluid, (1, 0), 0.0);
    assert!(full[0].abs() < 1e-12 && full[1].abs() < 1e-12, "{full:?}");
    assert!((moment - 0.974).abs() < 0.002, "inside: moment {moment}");
    for (what, kind, out) in [
        ("a neighbour further out", &fluid as Lattice, 0.02),
        (
            "a neighbour missing",
            &|i, j| Some((FLUID, 0)).filter(|_| (i, j) != (1, 0)),
            0.0,
        ),
    ] {
        let (gap, moment) = shifted(kind, (1, 0), out);
        assert!(moment >= SURFACE_MOMENT as f64, "{what}: moment {moment}");
        assert!(
            gap[0] > 0.0 && gap[1].abs() < 1e-12,
            "{what}: not towards the gap: {gap:?}"
        );
    }
    let surface = |_, j: i32| Some((FLUID, 0u32)).filter(|_| j <= 0);
    let wall = |_, j: i32| Some(if j < 0 { (WALL, 0u32) } else { (FLUID, 0) });
    for (what, kind) in [
        ("at a free surface", &surface as Lattice),
        ("on a wall", &wall),
    ] {
        let (stays, moment) = shifted(kind, (1, 0), 0.02);
        assert!(moment < 0.6, "{what}: moment {moment}");
        assert_eq!(stays, [0.0, 0.0], "{what}");
    }
    // Under another fluid (fluid 1 above): its own fluid's moment is short, every fluid's
    // whole, so it shifts along the interface only, across its own fluid's normal; towards a
    // gap beside it, and not at all towards one in the other fluid.
    let interface = |_, j| Some((FLUID, u32::from(j > 0)));
    let s = sums(&interface, (1, 0), 0.02);
    let along = shift(&s, h, 2);
    let normal = s.first;
    assert!(surface_moment(&s, 2) < SURFACE_MOMENT as f64);
    assert!(along.x > 0.0, "not towards the gap beside it: {along:?}");
    assert!(
        dot(along, normal, 2).abs()
            < 1e-12 * dot(along, along, 2).sqrt() * dot(normal, normal, 2).sqrt(),
        "across the interface: {along:?}, normal {normal:?}"
    );
    let (across, _) = shifted(&interface, (0, 1), 0.02);
    assert!(
        across[0].hypot(across[1]) < 1e-12,
        "into the other fluid: {across:?}"
    );
}

/// The pressure work of a pair of water and air particles is the change of their internal
/// energies, `sum m (P / rho^2) d rho/dt`, with each side's own pressure (Grenier's form) and
/// with the shared pressure, whose continuity moves each side's volume by its velocity
/// relative to the pair's contact velocity (`pair::interface_weight`): water's volume then
/// follows the water, not the air beside it.
#[test]
fn a_pair_of_water_and_air_turns_pressure_work_into_internal_energy() {
    use lahar_physics::interaction::force::{ForceConsts, ForcePoint, force_pair, force_sums};
    use lahar_physics::matrix::identity;
    let k = KernelConsts::new(2, 1.6 * 0.02);
    let water = ForcePoint::<f64> {
        v: V3::of(&[0.01, 0.02]),
        rho: 1000.3,
        p: 150.0,
        m: 0.4,
        ..water_point(FLUID)
    };
    let air = ForcePoint::<f64> {
        v: V3::of(&[-0.1, 0.3]),
        rho: 1.0002,
        p: 5.0,
        m: 4.0e-4,
        fluid: 1,
        rho0: 1.0,
        ..water_point(FLUID)
    };
    let r = V3::of(&[0.012, -0.017]);
    let continuity = |pressure: u32| {
        let consts = ForceConsts::<f64> {
            number_density: 1,
            interface_pressure: pressure,
            ..water_consts(&k)
        };
        let of = |a: &ForcePoint<f64>, b: &ForcePoint<f64>, r: V3<f64>| {
            let mut s = force_sums(V3::of(&[0.0, 0.0]));
            force_pair(&mut s, a, b, &identity(), r, dot(r, r, 2), &consts, 2);
            s
        };
        let (sw, sa) = (of(&water, &air, r), of(&air, &water, V3::of(&[-r.x, -r.y])));
        let work = water.m * dot(water.v, sw.pressure, 2) + air.m * dot(air.v, sa.pressure, 2);
        let internal = water.m * water.p / (water.rho * water.rho) * sw.continuity
            + air.m * air.p / (air.rho * air.rho) * sa.continuity;
        assert!(
            (work + internal).abs() < 1e-12 * work.abs(),
            "pressure {pressure}: work {work:e}, internal {internal:e}"
        );
        (sw.continuity, sa.continuity)
    };
    let (own, shared) = (
        continuity(lahar_physics::codes::OWN_PRESSURE),
        continuity(lahar_physics::codes::SHARED_PRESSURE),
    );
    let w = 2.0 * air.rho / (water.rho + air.rho);
    assert!(
        (shared.0 / own.0 - w).abs() < 1e-12 * w,
        "{own:?} {shared:?}"
    );
    assert!(
        (shared.1 / own.1 - (2.0 - w)).abs() < 1e-12,
        "{own:?} {shared:?}"
    );
}

/// The Riemann interface pressure on a pair of water and air (of different sound speeds, so
/// that impedance weights differ from density weights): the pair's forces are equal and
/// opposite; its energy, kinetic plus internal, falls by the dissipation of an approach,
/// `2 Delta P F_ab u |r_ab| / (sigma_a sigma_b)`; and a pair moving apart keeps its energy, as
/// with the shared pressure, but with impedance weights.
#[test]
fn a_riemann_pair_of_water_and_air_conserves_momentum_and_only_dissipates() {
    use lahar_physics::codes::RIEMANN_PRESSURE;
    use lahar_physics::interaction::force::{ForceConsts, ForcePoint, force_pair, force_sums};
    use lahar_physics::matrix::identity;
    use lahar_physics::pair::riemann_dissipation;
    let k = KernelConsts::new(2, 1.6 * 0.02);
    let (c_water, c_air): (f64, f64) = (30.0, 45.0);
    let consts = ForceConsts::<f64> {
        number_density: 1,
        interface_pressure: RIEMANN_PRESSURE,
        ..water_consts(&k)
    };
    let water = |v: [f64; 2], p: f64| ForcePoint::<f64> {
        v: V3::of(&v),
        rho: 1000.3,
        p,
        m: 0.4,
        c: c_water,
        ..water_point(FLUID)
    };
    let air = |v: [f64; 2], p: f64| ForcePoint::<f64> {
        v: V3::of(&v),
        rho: 1.0002,
        p,
        m: 4.0e-4,
        c: c_air,
        fluid: 1,
        rho0: 1.0,
        ..water_point(FLUID)
    };
    let r = V3::of(&[0.012, -0.017]);
    let of = |a: &ForcePoint<f64>, b: &ForcePoint<f64>, r: V3<f64>| {
        let mut s = force_sums(V3::of(&[0.0, 0.0]));
        force_pair(&mut s, a, b, &identity(), r, dot(r, r, 2), &consts, 2);
        s
    };
    // Rates of the pair: its momentum, and its energy, kinetic plus internal.
    let rates = |w: &ForcePoint<f64>, a: &ForcePoint<f64>| {
        let (sw, sa) = (of(w, a, r), of(a, w, V3::of(&[-r.x, -r.y])));
        let momentum = [
            w.m * sw.pressure.x + a.m * sa.pressure.x,
            w.m * sw.pressure.y + a.m * sa.pressure.y,
        ];
        let energy = w.m * dot(w.v, sw.pressure, 2)
            + a.m * dot(a.v, sa.pressure, 2)
            + w.m * w.p / (w.rho * w.rho) * sw.continuity
            + a.m * a.p / (a.rho * a.rho) * sa.continuity;
        let scale = w.m * dot(w.v, sw.pressure, 2).abs();
        (momentum, energy, scale, sw)
    };
    let fab = lahar_physics::kernel::wendland_f(dot(r, r, 2).sqrt() / k.h, k.f_norm);
    let distance = dot(r, r, 2).sqrt();
    let (zw, za) = (1000.3 * c_water, 1.0002 * c_air);
    // Approaching at 0.5 m/s along r, with 150 Pa against 5.
    let (w, a) = (
        water([-0.2, 0.1], 150.0),
        air([0.2 * 0.012 / distance, -0.3], 5.0),
    );
    let (momentum, energy, scale, sw) = rates(&w, &a);
    for m in momentum {
        assert!(m.abs() < 1e-12 * scale, "momentum {momentum:?}");
    }
    let approach = -dot(lahar_physics::vector::sub(w.v, a.v, 2), r, 2) / distance;
    assert!(approach > 0.0);
    let (sigma_w, sigma_a) = (w.rho / w.m, a.rho / a.m);
    let mean_c = (zw + za) / (w.rho + a.rho);
    let d = zw * za / (zw + za) * approach * (3.0 * approach / mean_c).min(1.0);
    assert!((riemann_dissipation(zw, za, w.rho, a.rho, approach) / d - 1.0).abs() < 1e-12);
    let expected = 2.0 * d * fab * approach * distance / (sigma_w * sigma_a);
    assert!(energy < 0.0, "energy rate {energy:e}");
    assert!(
        (energy / expected - 1.0).abs() < 1e-9,
        "energy rate {energy:e}, expected {expected:e}"
    );
    // The water's continuity: the impedance-weighted velocity term, not the density-weighted.
    let wz = 2.0 * za / (zw + za);
    assert!(
        (wz / (2.0 * a.rho / (w.rho + a.rho)) - 1.5).abs() < 1e-3,
        "{wz}"
    );
    let continuity = wz * w.m * dot(lahar_physics::vector::sub(w.v, a.v, 2), r, 2) * fab;
    assert!(
        (sw.continuity / continuity - 1.0).abs() < 1e-12,
        "{} {continuity}",
        sw.continuity
    );
    // Moving apart: nothing dissipates.
    let (w, a) = (water([0.2, -0.1], 150.0), air([-0.2, 0.3], 5.0));
    let (_, energy, scale, _) = rates(&w, &a);
    assert!(energy.abs() < 1e-12 * scale, "energy rate {energy:e}");
}

/// The density diffusion of fluid particle `a` from neighbour `b` at `r = x_a - x_b`, with a
/// unit `delta h c0`, between rest densities (the rest-density form of thermal expansion) and
/// without the hydrostatic correction.
fn diffusion_of(
    a: &lahar_physics::interaction::force::ForcePoint<f64>,
    b: &lahar_physics::interaction::force::ForcePoint<f64>,
    r: V3<f64>,
) -> f64 {
    pair_sums(a, b, r, |k| {
        lahar_physics::interaction::force::ForceConsts {
            diffusion: 1,
            delta_h_c0: 1.0,
            several_rest_densities: true,
            ..k
        }
    })
    .diffusion
}

/// Between two rest densities of one fluid the density diffusion smooths what the pressure
/// follows, the density over the rest density: two particles at one pressure exchange
/// nothing, however far over their rest densities a background pressure holds them (the
/// excess `rho - rho0` differs between them by `(rho0_a - rho0_b)(rho / rho0 - 1)`, and
/// smoothing it pulled the lava lamp's lava 1.65 Pa below its oil within 10 s). Where the
/// ratios differ, the particle of the larger ratio loses density and the other gains it, by
/// one difference `(rho0_a + rho0_b) / 2 (rho_a / rho0_a - rho_b / rho0_b)` that changes sign
/// with the pair, each side weighing it by the other's volume.
#[test]
fn between_rest_densities_the_density_diffusion_smooths_the_density_over_the_rest_density() {
    use lahar_physics::interaction::force::ForcePoint;
    let at = |rest: f64, ratio: f64| ForcePoint::<f64> {
        rho0: rest,
        rho: rest * ratio,
        m: rest * 1e-4,
        ..water_point(FLUID)
    };
    let r = V3::of(&[0.008, -0.003]);
    let back = V3::of(&[-0.008, 0.003]);
    let (over, under) = (at(820.0, 1.0090), at(860.0, 1.0080));
    let (to_over, to_under) = (
        diffusion_of(&over, &under, r),
        diffusion_of(&under, &over, back),
    );
    assert!(to_over < 0.0 && to_under > 0.0, "{to_over} {to_under}");
    let still = diffusion_of(&at(820.0, 1.0086), &at(860.0, 1.0086), r);
    assert!(
        still.abs() < 1e-9 * to_over.abs(),
        "one pressure: {still:e} against {to_over:e} for ratios 1e-3 apart"
    );
    let (v_over, v_under) = (over.m / over.rho, under.m / under.rho);
    let balance = to_over / v_under + to_under / v_over;
    assert!(
        balance.abs() < 1e-12 * (to_over / v_under).abs(),
        "{balance:e}"
    );
}
