//! Validations on the GPU backend (lavapipe) at small sizes: the hydrostatic tank and the
//! Newtonian Poiseuille flow meet the bars the CPU meets, with the same figures to f32.
#![cfg(feature = "wgpu")]

use crate::common::*;
use lahar_validate::{Control, hydrostatic, poiseuille, with_replaced};
use std::sync::atomic::AtomicBool;

#[test]
fn hydrostatic_2d_passes_on_the_gpu_backend() {
    // dp 0.04 (12 layers of water), 2 s: the layer pressures of the second second against
    // rho g (H - z), and nothing lost. The CPU measures p_err_max 0.0040; the bar is the
    // still-water bar, 1 % (the flow bar needs the case's 10 s for the start-up waves to decay).
    let case = with_replaced(&shipped("hydrostatic_2d"), "dp", 0.04).unwrap();
    let case = with_replaced(&case, "end", 2.0).unwrap();
    let stop = AtomicBool::new(false);
    let ctl = Control {
        stop: &stop,
        backends: &lavapipe_selection(),
    };
    let report =
        hydrostatic::validate::<2>(&case, &fresh_dir("hydrostatic"), &ctl, |_, _| {}).unwrap();
    let value = |k: &str| -> f64 {
        let v = &report.values.iter().find(|(key, _)| key == k).unwrap().1;
        v.parse().unwrap()
    };
    eprintln!("{}", report.result_line());
    assert!(value("p_err_max") < 0.01, "{}", report.result_line());
    assert_eq!(value("removed"), 0.0);
    assert_eq!(value("leaked_through_walls"), 0.0);
}

#[test]
fn poiseuille_2d_matches_the_analytic_profile_on_the_gpu_backend() {
    // 20 particles across: the CPU measures L2 0.66 % of the peak velocity.
    let case = shipped("poiseuille_2d");
    let stop = AtomicBool::new(false);
    let ctl = Control {
        stop: &stop,
        backends: &lavapipe_selection(),
    };
    let p = poiseuille::profile_at::<2>(&case, &fresh_dir("poiseuille"), &ctl, |_, _| {}).unwrap();
    eprintln!(
        "poiseuille_2d on lavapipe: L2 {:.4e}, Linf {:.4e}, steadiness {:.2e}",
        p.errors.l2, p.errors.linf, p.steadiness
    );
    assert!(p.errors.l2 < 0.01, "L2 error {:.4}", p.errors.l2);
    assert!(p.errors.linf < 0.02, "Linf error {:.4}", p.errors.linf);
    assert!(p.steadiness < poiseuille::STEADY_TOLERANCE);
}
