//! Short, coarse validations in the default suite: the shipped Poiseuille cases run to their
//! end times against the analytic profiles (Newtonian, and Bingham with its plug), the
//! period change the narrow-channel validation makes, a coarse Rayleigh–Taylor mode,
//! coarse drops with surface tension (the Laplace pressure, an oscillation), a coarse
//! rising bubble, and a coarse lava lamp and still tank interrupted and resumed.

use lahar_sim::case::{self, Case};
use lahar_sim::particles::Kind;
use lahar_validate::poiseuille::{self, Analytic};
use lahar_validate::{
    Control, Report, Table, ValidationResult, hydrostatic, laplace_drop, lava_lamp,
    oscillating_drop, rayleigh_taylor, with_value,
};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

fn shipped(name: &str) -> Case {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
    Case::load(&root.join(format!("{name}.toml"))).expect("shipped case loads")
}

fn setup<const D: usize>(case: &Case) -> case::Setup<D> {
    case::build::<D>(case).unwrap_or_else(|e| panic!("{e}"))
}

/// A shipped case with some of its `key = value` lines changed.
fn shipped_with(name: &str, changes: &[(&str, &str)]) -> Case {
    changes.iter().fold(shipped(name), |case, (key, value)| {
        with_value(&case, key, value).unwrap()
    })
}

/// A report's value `key` as a number.
fn value_of(report: &Report, key: &str) -> f64 {
    report
        .values
        .iter()
        .find(|(k, _)| k == key)
        .unwrap_or_else(|| panic!("no {key} in {:?}", report.values))
        .1
        .parse()
        .unwrap()
}

/// A fresh temporary directory for one test.
fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lahar-validate-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn poiseuille_flow_matches_the_analytic_profile() {
    // 20 particles across (the shipped case), to the end time: within 1 % (L2) of the
    // analytic profile (the validation measures 0.66 %, falling to 0.31 % at 40 across).
    let case = shipped("poiseuille_2d");
    let dir = temp_dir("poiseuille");
    let p = poiseuille::profile_at::<2>(
        &case,
        &dir,
        &Control::cpu(&AtomicBool::new(false)),
        |_, _| {},
    )
    .unwrap();
    let (errors, peak) = (p.errors, p.analytic.peak());
    assert!(errors.l2 < 0.01, "L2 error {:.4}", errors.l2);
    assert!(errors.linf < 0.02, "Linf error {:.4}", errors.linf);
    assert!(
        p.steadiness < poiseuille::STEADY_TOLERANCE,
        "not steady: {}",
        p.steadiness
    );
    let fastest = p.points.iter().map(|q| q.1).fold(0.0, f64::max);
    assert!(
        (fastest / peak - 1.0).abs() < 0.03,
        "peak {fastest:e} vs {peak:e}"
    );
}

#[test]
fn a_coarse_bingham_poiseuille_flow_has_the_analytic_plug_and_peak() {
    // 16 particles/m in 2-D, the shipped case run to its 7 s: the validation measures
    // L2 = 2.5 % and a peak 2 % high at this resolution.
    let case = shipped("poiseuille_bingham_2d");
    let dir = temp_dir("bingham");
    let p = poiseuille::profile_at::<2>(
        &case,
        &dir,
        &Control::cpu(&AtomicBool::new(false)),
        |_, _| {},
    )
    .unwrap();
    let a: Analytic = p.analytic;
    assert!((a.plug() - 0.2).abs() < 1e-12 && (a.peak() - 0.0225).abs() < 1e-12);
    let fastest = p.points.iter().map(|q| q.1).fold(0.0, f64::max);
    assert!(
        (fastest / a.peak() - 1.0).abs() < 0.04,
        "peak {fastest} vs {}",
        a.peak()
    );
    assert!(p.errors.l2 < 0.04, "L2 {}", p.errors.l2);
    // The plug: particles sheared at less than a tenth of the analytic wall shear rate
    // (0.15 1/s), i.e. with a viscosity above K + tau0 / 0.015, reaching dp/2 beyond the
    // outermost of them. The kernel (2h = 3 dp) smears the yield surface over about dp.
    let dp = 1.0 / 16.0;
    let unsheared = 0.1 + 0.01 / (0.1 * a.shear_rate(0.5));
    let half = p
        .points
        .iter()
        .filter(|q| q.2 >= unsheared)
        .map(|q| (q.0 - 0.5).abs())
        .fold(0.0, f64::max)
        + 0.5 * dp;
    assert!(
        (half - a.plug()).abs() <= dp,
        "plug half-width {half} vs {}",
        a.plug()
    );
}

#[test]
fn a_shorter_period_moves_the_domain_and_the_shapes_on_it() {
    let case = shipped("poiseuille_bingham_2d");
    let narrow = lahar_validate::with_period(&case, 0, 0.75).unwrap();
    let model = setup::<2>(&narrow).model;
    assert_eq!(model.space.max[0], 0.75);
    // 12 x 16 fluid particles and 3 wall layers of 12 under each plate.
    assert_eq!(model.particles.count_kind(Kind::FLUID), 192);
    assert_eq!(model.particles.count_kind(Kind::WALL), 72);
}

#[test]
fn a_coarse_rayleigh_taylor_mode_grows_and_keeps_its_symmetry() {
    // The shipped case at dp 0.02 (5 000 particles) to t = 1.2 s, the perturbation doubled to
    // 0.02 so that the lattice carries it (at 0.01 no particle row lies inside it). The mode
    // grows within the validation's bar of both the approximate rate and the exact
    // linear one, and the flow keeps the start's mirror symmetry. Measured: 1.2493 /s against
    // 1.2491 (the approximation) and 1.1446 (exact: +9.1 %), the sine mode 7e-15 of the
    // cosine; at the default h = 1.3 dp instead of the case's 1.6, 0.81 /s (-35 %).
    // The run is interrupted half-way, in its fit's window, and the validation run again: it
    // resumes with the amplitudes it had sampled, and fits the rate the whole run fits.
    let coarse = coarse_rayleigh_taylor(&[]);
    let report = resumed(&temp_dir("rayleigh-taylor"), 0.6, |dir, ctl, progress| {
        rayleigh_taylor::validate(&coarse, dir, ctl, progress)
    });
    let value = |key: &str| value_of(&report, key);
    let (rate, theory) = (value("growth_rate"), value("growth_rate_theory"));
    let exact = value("growth_rate_exact");
    eprintln!("{}", report.result_line());
    for against in [theory, exact] {
        assert!(
            (rate / against - 1.0).abs() < rayleigh_taylor::TOLERANCE,
            "growth rate {rate} against {against}"
        );
    }
    assert!((exact - 1.1446).abs() < 1e-4, "exact rate {exact}");
    assert!(report.passed);
    assert!(value("asymmetry") < 1e-6, "{:?}", report.values);
    assert!(
        (rate - 1.2493).abs() < 1e-4,
        "not the whole run's rate: {rate}"
    );
    assert!(report.figures.iter().all(|f| f.is_file()));
}

#[test]
fn a_coarse_drop_holds_its_laplace_pressure() {
    // The shipped 2-D drop at 10 dp across its radius, half the validation's 20, to t = 1 s,
    // at density ratios 1 and 1000. Measured over the whole periods of the drop's breathing
    // (1 and 3): -0.38 % and +2.74 %, spurious RMS 5.2e-3 and 0.24 of the capillary speed (the
    // validation at 20 dp: -1.46 % and -1.84 %, README). The bar is the validation's 2 % at
    // 1:1, and 5 % at 1:1000, where this coarse drop in air holds 2.7 % more than its law: a
    // lost share of the tension or a gap around the drop reads tens of percent low.
    // The 1:1 run is interrupted three quarters of the way through, in its window, and the
    // validation run again: it resumes with what it had measured.
    let coarse = shipped_with("laplace_drop", &[("dp", "0.01"), ("end", "1.0")]);
    let report = resumed(&temp_dir("laplace-drop"), 0.75, |dir, ctl, progress| {
        laplace_drop::validate::<2>(&coarse, dir, ctl, progress)
    });
    eprintln!("{}", report.result_line());
    let value = |key: &str| value_of(&report, key);
    for (tag, bar, spurious) in [
        ("ratio1", laplace_drop::TOLERANCE, (2e-3, 1e-2)),
        ("ratio1000", 0.05, (0.1, 0.4)),
    ] {
        let err = value(&format!("{tag}_jump_err"));
        assert!(err.abs() < bar, "{tag}: {:?}", report.values);
        let rms = value(&format!("{tag}_spurious_rms"));
        assert!(
            rms > spurious.0 && rms < spurious.1,
            "{tag}: {:?}",
            report.values
        );
    }
    assert!(report.figures.iter().all(|f| f.is_file()));
}

#[test]
fn the_shipped_drop_oscillates_near_its_capillary_period() {
    // The shipped mode-2 drop (10 dp across its radius) over its 9 s: the validation's bars.
    // Measured: the fitted period 3.5999 s against 3.6089 (-0.25 %), the fit's residual 8.5 %
    // of its amplitude, 5 zero crossings, the period from them 3.4937 s (-3.2 %).
    let dir = temp_dir("oscillating-drop");
    let report = oscillating_drop::validate(
        &shipped("oscillating_drop"),
        &dir,
        &Control::cpu(&AtomicBool::new(false)),
        |_, _| {},
    )
    .unwrap();
    eprintln!("{}", report.result_line());
    let value = |key: &str| value_of(&report, key);
    let theory = value("theory_period_s");
    assert!(value("crossings") >= 3.0, "{:?}", report.values);
    assert!(
        (value("period_crossings_s") / theory - 1.0).abs() < 0.05,
        "{:?}",
        report.values
    );
    assert!(report.passed, "{:?}", report.values);
    assert!(report.figures.iter().all(|f| f.is_file()));
}

#[test]
fn a_coarse_bubble_rises_and_keeps_its_gas() {
    // The shipped 2-D bubble at 8 particles across its diameter, to t = 3 s. Measured: its
    // centroid rises at 0.2295 m/s between t = 1 and 3 s, nothing is removed.
    let coarse = shipped_with("rising_bubble_2d", &[("dp", "0.0625"), ("end", "3.0")]);
    let dir = temp_dir("rising-bubble");
    let stop = AtomicBool::new(false);
    lahar_validate::run_to_end::<2>(&coarse, &dir, None, &Control::cpu(&stop), |_| {}).unwrap();
    let diagnostics = Table::read_skipping(&dir.join("diagnostics.csv"), &["limit"]).unwrap();
    let at = |column: &str, t: f64| -> f64 {
        let times = diagnostics.column("t").unwrap();
        let row = (0..times.len())
            .min_by(|&a, &b| (times[a] - t).abs().total_cmp(&(times[b] - t).abs()))
            .unwrap();
        diagnostics.column(column).unwrap()[row]
    };
    let rise = (at("y_gas", 3.0) - at("y_gas", 1.0)) / 2.0;
    let volume = at("volume_gas", 3.0) / at("volume_gas", 0.0) - 1.0;
    eprintln!("rise velocity {rise:.4} m/s, gas volume {volume:+.4}");
    assert!(rise > 0.2 && rise < 0.26, "rise velocity {rise}");
    assert!(volume.abs() < 0.01, "gas volume changed by {volume}");
    assert_eq!(at("removed", 3.0), 0.0);
}

/// The shipped `rayleigh_taylor` at dp 0.02 to t = 1.2 s, its perturbation doubled to 0.02 so
/// that the lattice carries it, each (line, lines) of `more` put in place of its line.
fn coarse_rayleigh_taylor(more: &[(&str, String)]) -> Case {
    let base = shipped("rayleigh_taylor");
    let source = more.iter().fold(
        base.source.replace("0.01*cos", "0.02*cos"),
        |source, (line, lines)| source.replace(line, lines),
    );
    let wider = Case::parse(&base.path, source).unwrap();
    with_value(&with_value(&wider, "dp", "0.02").unwrap(), "end", "1.2").unwrap()
}

/// The coarse Rayleigh–Taylor mode, uninterrupted, with both fluids started `background` Pa
/// over their hydrostatic pressure and the pressure term measuring from `reference`
/// (`[boundary] reference_pressure`): its growth rate and the theory's.
fn rayleigh_taylor_rate(background: f64, reference: f64) -> (f64, f64) {
    let coarse = coarse_rayleigh_taylor(&[
        ("rho0 = 1.8", format!("rho0 = 1.8\npressure = {background}")),
        ("rho0 = 1.0", format!("rho0 = 1.0\npressure = {background}")),
        (
            "clamp_pressure = false",
            format!("clamp_pressure = false\nreference_pressure = {reference}"),
        ),
    ]);
    let dir = temp_dir(&format!("rayleigh-taylor-{background}-{reference}"));
    let stop = AtomicBool::new(false);
    let report = rayleigh_taylor::validate(&coarse, &dir, &Control::cpu(&stop), |_, _| {}).unwrap();
    (
        value_of(&report, "growth_rate"),
        value_of(&report, "growth_rate_theory"),
    )
}

#[test]
fn a_background_pressure_measured_from_the_reference_keeps_the_mode_s_rate() {
    // A box the fluid fills does not know its pressure level, but the symmetric pressure term
    // does (`interaction::force::measured_pressure`). Measured at 30 Pa over the start:
    // 1.2498 /s measured from 30 Pa (1.2493 without the background, theory 1.2491), and
    // 0.7203 /s (-42 %) measured from zero.
    let (measured, theory) = rayleigh_taylor_rate(30.0, 30.0);
    let (held, _) = rayleigh_taylor_rate(30.0, 0.0);
    eprintln!("30 Pa over: {measured} /s from 30 Pa, {held} /s from zero, theory {theory}");
    assert!((measured - 1.2493).abs() < 2e-3, "{measured}");
    assert!(held < 0.8 * theory, "{held}");
}

/// A validation run in `dir`, interrupted (as Ctrl-C interrupts it) once `t` passes `at`
/// (simulated seconds), and run again: what it then reports.
fn resumed(
    dir: &Path,
    at: f64,
    validate: impl Fn(&Path, &Control, &mut dyn FnMut(f64, f64)) -> ValidationResult,
) -> Report {
    let stop = AtomicBool::new(false);
    let interrupted = validate(dir, &Control::cpu(&stop), &mut |t, _| {
        if t > at {
            stop.store(true, Ordering::Relaxed)
        }
    });
    let e = interrupted
        .map(|r| r.result_line())
        .unwrap_err()
        .to_string();
    assert!(e.contains("interrupted"), "{e}");
    stop.store(false, Ordering::Relaxed);
    validate(dir, &Control::cpu(&stop), &mut |_, _| {}).unwrap()
}

/// What a validation reports run whole in one folder, and [`resumed`] in another, with the
/// folders.
fn whole_and_resumed(
    tag: &str,
    at: f64,
    validate: impl Fn(&Path, &Control, &mut dyn FnMut(f64, f64)) -> ValidationResult,
) -> (Report, Report, PathBuf, PathBuf) {
    let (whole, again) = (
        temp_dir(&format!("{tag}-whole")),
        temp_dir(&format!("{tag}-resumed")),
    );
    let stop = AtomicBool::new(false);
    let report = validate(&whole, &Control::cpu(&stop), &mut |_, _| {}).unwrap();
    (report, resumed(&again, at, validate), whole, again)
}

/// A report's result line without its time ratio, which is of each invocation's own wall
/// time: a resumed validation must report what the whole one does.
fn without_ratio(report: &Report) -> String {
    report
        .result_line()
        .split(' ')
        .filter(|v| !v.starts_with("time_ratio="))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn an_interrupted_lava_lamp_resumes_with_its_samples() {
    // The 2-D lamp at dp 0.07 (260 fluid particles) to t = 3 s, whole, and interrupted at
    // 1.5 s and run again: the resumed validation's series is the whole run's, sample for
    // sample, none lost or taken twice, and it reports what the whole run reports.
    let coarse = shipped_with("lava_lamp_2d", &[("dp", "0.07"), ("end", "3.0")]);
    let (report, again, whole, resumed) = whole_and_resumed("lamp", 1.5, |dir, ctl, progress| {
        lava_lamp::validate::<2>(&coarse, dir, ctl, progress)
    });
    let series = |dir: &Path| std::fs::read_to_string(dir.join("lamp.csv")).unwrap();
    let samples = series(&whole);
    eprintln!("{}\n{samples}", report.result_line());
    assert_eq!(
        samples.lines().count(),
        5,
        "a header and samples at 0, 1, 2 and 3 s"
    );
    assert_eq!(series(&resumed), samples);
    assert_eq!(without_ratio(&again), without_ratio(&report));
}

#[test]
fn an_interrupted_still_tank_resumes_with_its_windows() {
    // `hydrostatic_2d` at dp 0.04 (12 layers of water) to t = 2 s, interrupted at 1.3 s, in
    // its last window ([1, 2] s; the middle one is [0.5, 1.5] s), and run again: it reports
    // what the whole run reports, its windows' sums kept beside the checkpoint.
    let coarse = shipped_with("hydrostatic_2d", &[("dp", "0.04"), ("end", "2.0")]);
    let (report, again, _, _) = whole_and_resumed("tank", 1.3, |dir, ctl, progress| {
        hydrostatic::validate::<2>(&coarse, dir, ctl, progress)
    });
    eprintln!("{}", report.result_line());
    let p_err = value_of(&report, "p_err_max");
    assert!(p_err < hydrostatic::TOLERANCE, "{}", report.result_line());
    assert_eq!(without_ratio(&again), without_ratio(&report));
}
