//! `lahar regress`: the regression series of the shipped cases against the stored ones.

use crate::CliResult;
use crate::resolve;
use lahar_sim::regression::{self, Series};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Cases (default: every case in cases/).
    pub cases: Vec<String>,
    /// Where the stored series are.
    #[arg(long, default_value = "crates/lahar-sim/tests/regression")]
    pub dir: PathBuf,
    /// Write the series as they come out now (say why in the commit).
    #[arg(long)]
    pub update: bool,
}

pub fn run(args: &Args) -> CliResult {
    let names = if args.cases.is_empty() {
        resolve::shipped_names()
    } else {
        args.cases.clone()
    };
    std::fs::create_dir_all(&args.dir)?;
    let scratch = std::env::temp_dir().join(format!("lahar-regress-{}", std::process::id()));
    let mut drifted = Vec::new();
    for name in &names {
        let case = resolve::case(name)?;
        let now = regression::series(&case, &scratch.join(name))?;
        let path = args.dir.join(format!("{name}.csv"));
        let stored = std::fs::read_to_string(&path)
            .ok()
            .map(|t| Series::from_csv(&t))
            .transpose()?;
        let drifts = stored.as_ref().map(|s| s.drifts(&now));
        match &drifts {
            None => println!("{name}: no stored series"),
            Some(d) if d.is_empty() => println!("{name}: unchanged"),
            Some(d) => {
                println!("{name}: {} values differ", d.len());
                for x in d {
                    let rel = (x.now - x.stored).abs() / x.stored.abs().max(f64::MIN_POSITIVE);
                    println!(
                        "  step {} {}: stored {:e}, now {:e} (relative {rel:.2e})",
                        x.step, x.column, x.stored, x.now
                    );
                }
            }
        }
        if args.update {
            std::fs::write(&path, now.to_csv())?;
        } else if drifts.is_none_or(|d| !d.is_empty()) {
            drifted.push(name.clone());
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    println!(
        "result: regress cases={} drifted={} updated={}",
        names.len(),
        drifted.len(),
        args.update
    );
    if drifted.is_empty() {
        Ok(())
    } else {
        Err(format!("drifted: {}", drifted.join(", ")).into())
    }
}
