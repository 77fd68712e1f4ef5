//! `lahar validate`: runs a shipped validation, prints its figures and ends with a
//! machine-readable `result:` line.

use crate::CliResult;
use crate::progress::Progress;
use crate::resolve;
use lahar_validate::{Control, Report, hydrostatic, poiseuille, spheric};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// hydrostatic_2d, hydrostatic_3d, spheric_test2, or a Poiseuille case: poiseuille_2d,
    /// poiseuille_bingham (2-D, or its narrow 3-D box with --dim 3), poiseuille_power_law_2d,
    /// poiseuille_shear_thickening_2d, poiseuille_herschel_bulkley_2d (or a case file of one).
    case: String,
    /// Particle spacing (overrides the case's; not for Poiseuille cases: use --resolutions).
    #[arg(long)]
    dp: Option<f64>,
    /// Poiseuille cases: particles across the gap (per metre for the 1 m gap of the
    /// non-Newtonian cases); default 20,40,80 for poiseuille_2d, else 16,32.
    #[arg(long, alias = "ppm", value_delimiter = ',')]
    resolutions: Vec<u32>,
    /// poiseuille_bingham: 2 (default) or 3 (the narrow periodic box).
    #[arg(long, default_value_t = 2)]
    dim: u32,
    /// Directory holding spheric_test2_marin_exp.csv (default ../shared/validation/spheric_test2).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Output directory (default runs/validate_<case>[_dp<dp>]); an interrupted validation
    /// resumes from its checkpoint there.
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    device: crate::DeviceArgs,
}

fn default_reference() -> PathBuf {
    let candidates = [
        PathBuf::from("../shared/validation/spheric_test2"),
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/validation/spheric_test2"),
    ];
    candidates
        .iter()
        .find(|p| p.join(spheric::REFERENCE_FILE).is_file())
        .cloned()
        .unwrap_or_else(|| candidates[0].clone())
}

pub fn run(args: &Args) -> CliResult {
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()?;
    }
    let chosen = match (args.case.as_str(), args.dim) {
        ("poiseuille_bingham", 2) => "poiseuille_bingham_2d",
        ("poiseuille_bingham", 3) => "poiseuille_bingham_narrow",
        ("poiseuille_bingham", d) => return Err(format!("--dim must be 2 or 3, found {d}").into()),
        (other, _) => other,
    };
    let mut case = resolve::case(chosen)?;
    let name = case.name();
    let poiseuille = name.starts_with("poiseuille");
    if let Some(dp) = args.dp {
        if poiseuille {
            return Err(
                "Poiseuille validations take --resolutions (particles across the gap), not --dp"
                    .into(),
            );
        }
        case = lahar_validate::with_replaced(&case, "dp", dp)?;
    }
    let dir = args.out.clone().unwrap_or_else(|| {
        let suffix = args.dp.map(|d| format!("_dp{d}")).unwrap_or_default();
        PathBuf::from("runs").join(format!("validate_{name}{suffix}"))
    });
    let stop = crate::stop_flag();
    let selection = args.device.selection();
    let on = selection.open::<3>()?.1;
    eprintln!("{name}: runs on {on}");
    let ctl = Control {
        stop: &stop,
        backends: &selection,
    };
    let mut bar: Option<Progress> = None;
    let mut last = f64::NEG_INFINITY;
    let mut progress = |t: f64, end: f64| {
        // A validation of several resolutions starts again from t = 0 for each.
        if t < last {
            bar = None;
        }
        last = t;
        let b = bar.get_or_insert_with(|| Progress::new(t, end));
        b.tick(t);
    };
    let report: Report = match name.as_str() {
        "hydrostatic_2d" => hydrostatic::validate::<2>(&case, &dir, &ctl, &mut progress)?,
        "hydrostatic_3d" => hydrostatic::validate::<3>(&case, &dir, &ctl, &mut progress)?,
        _ if poiseuille => {
            let resolutions = match (args.resolutions.is_empty(), name.as_str()) {
                (false, _) => args.resolutions.clone(),
                (true, "poiseuille_2d") => vec![20, 40, 80],
                (true, _) => vec![16, 32],
            };
            match case.dimension() {
                2 => poiseuille::validate::<2>(&case, &resolutions, &dir, &ctl, &mut progress)?,
                _ => poiseuille::validate::<3>(&case, &resolutions, &dir, &ctl, &mut progress)?,
            }
        }
        "spheric_test2" => {
            let reference = args.reference.clone().unwrap_or_else(default_reference);
            spheric::validate(&case, &reference, &dir, &ctl, &mut progress)?
        }
        other => return Err(format!("no validation for `{other}` (hydrostatic_2d, hydrostatic_3d, spheric_test2, poiseuille_*)").into()),
    };
    for (k, v) in &report.values {
        println!("{k:>24} = {v}");
    }
    for n in &report.notes {
        println!("note: {n}");
    }
    for f in &report.figures {
        println!("figure: {}", f.display());
    }
    println!("{}", report.result_line());
    Ok(())
}
