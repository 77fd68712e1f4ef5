//! `lahar validate`: runs a shipped validation and prints its figures.

use crate::CliResult;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// hydrostatic_2d, hydrostatic_3d, poiseuille_2d or spheric_test2 (or a case file of one).
    case: String,
    /// Particle spacing (overrides the case's dp).
    #[arg(long)]
    dp: Option<f64>,
    /// Directory of the experimental reference (spheric_test2).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// Output directory (default runs/validate_<case>).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: &Args) -> CliResult {
    Err(format!("no validation for `{}` yet", args.case).into())
}
