//! `lahar validate`: runs a shipped validation, prints its figures and ends with a
//! machine-readable `result:` line.

use crate::CliResult;
use crate::progress::Progress;
use crate::resolve;
use lahar_sim::validation::{self, Report, hydrostatic, poiseuille, spheric};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// hydrostatic_2d, hydrostatic_3d, poiseuille_2d or spheric_test2 (or a case file of one).
    case: String,
    /// Particle spacing (overrides the case's; for poiseuille_2d, the one resolution to run).
    #[arg(long)]
    dp: Option<f64>,
    /// poiseuille_2d: particles across the gap, e.g. 20,40,80.
    #[arg(long, value_delimiter = ',', default_value = "20,40,80")]
    resolutions: Vec<u32>,
    /// Directory holding spheric_test2_marin_exp.csv (default ../shared/validation/spheric_test2).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Output directory (default runs/validate_<case>[_dp<dp>]); an interrupted validation
    /// resumes from its checkpoint there.
    #[arg(long)]
    out: Option<PathBuf>,
    #[arg(long)]
    threads: Option<usize>,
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
    let mut case = resolve::case(&args.case)?;
    let name = case.name();
    if let (Some(dp), false) = (args.dp, name == "poiseuille_2d") {
        case = validation::with_replaced(&case, "dp", dp)?;
    }
    let dir = args.out.clone().unwrap_or_else(|| {
        let suffix = args.dp.map(|d| format!("_dp{d}")).unwrap_or_default();
        PathBuf::from("runs").join(format!("validate_{name}{suffix}"))
    });
    let stop = crate::stop_flag();
    let mut bar: Option<Progress> = None;
    let mut progress = |t: f64, end: f64| {
        let b = bar.get_or_insert_with(|| Progress::new(t, end));
        b.tick(t);
    };
    let report: Report = match name.as_str() {
        "hydrostatic_2d" => hydrostatic::validate::<2>(&case, &dir, &stop, &mut progress)?,
        "hydrostatic_3d" => hydrostatic::validate::<3>(&case, &dir, &stop, &mut progress)?,
        "poiseuille_2d" => {
            let gap = case.file.domain.max[1] - case.file.domain.min[1];
            let dps: Vec<f64> = match args.dp {
                Some(dp) => vec![dp],
                None => args.resolutions.iter().map(|&n| gap / n as f64).collect(),
            };
            poiseuille::validate(&case, &dps, &dir)?
        }
        "spheric_test2" => {
            let reference = args.reference.clone().unwrap_or_else(default_reference);
            spheric::validate(&case, &reference, &dir, &stop, &mut progress)?
        }
        other => return Err(format!("no validation for `{other}` (hydrostatic_2d, hydrostatic_3d, poiseuille_2d, spheric_test2)").into()),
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
