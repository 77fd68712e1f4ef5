//! What a validation measures over its run, kept beside the run's checkpoint so that a
//! resumed run goes on with it: a measurement over a window late in a run (the Laplace drop's
//! jump, the layers' pressures) would otherwise start again empty part-way through the
//! window, or be lost once the run has ended. The measurement is written to `record.json`
//! with the checkpoint's simulated time each time the run writes a checkpoint (on its
//! schedule, when interrupted, at its end), and read back only where that time is the time
//! of the checkpoint the run resumes from.

use super::{Control, ValidationRun, open_run, reached};
use lahar_sim::case::Case;
use lahar_sim::output::atomic;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::BTreeMap;
use std::path::Path;

const FILE: &str = "record.json";

#[derive(Serialize, Deserialize)]
struct Saved<M> {
    time: f64,
    measured: M,
}

/// Runs a case to its end in `dir` as [`super::run_to_end`] does, `measure` adding each step
/// to the measurement, which starts as `fresh` and, when the run resumes, as it was at the
/// checkpoint. Returns the run and the measurement.
pub fn run_measuring<const D: usize, M: Serialize + DeserializeOwned>(
    case: &Case,
    dir: &Path,
    checkpoint_every: Option<f64>,
    ctl: &Control,
    fresh: M,
    mut measure: impl FnMut(&mut ValidationRun<D>, &mut M),
) -> Result<(ValidationRun<D>, M), Box<dyn std::error::Error>> {
    let mut run = open_run::<D>(case, dir, checkpoint_every, ctl)?;
    let path = dir.join(FILE);
    let mut measured = match run.checkpoint_time() {
        None => fresh,
        Some(t) => load(&path, t).map_err(|why| {
            format!(
                "{}: the run resumes from t = {t} s but {why}: remove {} and run again",
                path.display(),
                dir.display()
            )
        })?,
    };
    let mut failure = None;
    let ended = run.advance(run.settings.end_time, ctl.stop, |r, _| {
        measure(r, &mut measured);
        if failure.is_none() && r.checkpoint_time() == Some(r.sim.time) {
            failure = save(&path, r.sim.time, &measured).err();
        }
    });
    if let Some(e) = failure {
        return Err(format!("{}: {e}", path.display()).into());
    }
    if ended.is_ok() {
        save(&path, run.sim.time, &measured).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok((reached(run, ended)?, measured))
}

fn save<M: Serialize>(path: &Path, time: f64, measured: &M) -> std::io::Result<()> {
    let json = serde_json::to_vec(&Saved { time, measured })?;
    atomic::write(path, &json)
}

fn load<M: DeserializeOwned>(path: &Path, time: f64) -> Result<M, String> {
    let json = std::fs::read(path).map_err(|e| format!("its measurements cannot be read ({e})"))?;
    let saved: Saved<M> = serde_json::from_slice(&json)
        .map_err(|e| format!("its measurements cannot be parsed ({e})"))?;
    if saved.time != time {
        return Err(format!("its measurements are of t = {} s", saved.time));
    }
    Ok(saved.measured)
}

/// For `#[serde(with = "as_pairs")]` on a map whose keys JSON cannot name (tuples, arrays):
/// kept as a list of `[key, value]` pairs.
pub mod as_pairs {
    use super::*;

    pub fn serialize<K: Serialize, V: Serialize, S: Serializer>(
        map: &BTreeMap<K, V>,
        s: S,
    ) -> Result<S::Ok, S::Error> {
        s.collect_seq(map.iter())
    }

    pub fn deserialize<'de, K, V, D>(d: D) -> Result<BTreeMap<K, V>, D::Error>
    where
        K: Deserialize<'de> + Ord,
        V: Deserialize<'de>,
        D: Deserializer<'de>,
    {
        Vec::<(K, V)>::deserialize(d).map(|pairs| pairs.into_iter().collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::with_value;
    use lahar_sim::particles::Kind;
    use std::panic::{AssertUnwindSafe, catch_unwind};
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicBool, Ordering};

    const END: f64 = 0.2;

    /// The shipped 2-D drop, coarse (5 dp across its radius) and short (about 50 steps).
    fn drop_case() -> Case {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/laplace_drop.toml");
        let case = Case::load(&path).unwrap();
        let case = with_value(&case, "particles.dp", "0.02").unwrap();
        with_value(&case, "time.end", &END.to_string()).unwrap()
    }

    fn fresh_dir(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("lahar-record-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    /// At each step the time and the sum of the fluid's pressures, which any difference in
    /// the state shows; the run stops (as Ctrl-C stops it) or dies (as a killed process does,
    /// without writing anything more) after `halt` when given.
    fn pressures(
        case: &Case,
        dir: &Path,
        stop: &AtomicBool,
        halt: Option<(f64, bool)>,
    ) -> Result<Vec<(f64, f64)>, String> {
        let ctl = Control::cpu(stop);
        let every = Some(0.25 * END);
        run_measuring::<2, Vec<(f64, f64)>>(case, dir, every, &ctl, Vec::new(), |r, m| {
            let f = &r.sim.model.particles.fields;
            let c = r.sim.model.particles.core;
            let (p, kind) = (f.scalar(c.p), f.ints(c.kind));
            let sum = (0..f.len())
                .filter(|&i| kind[i] == Kind::FLUID)
                .map(|i| p[i])
                .sum();
            m.push((r.sim.time, sum));
            match halt {
                Some((t, true)) if r.sim.time > t => panic!("killed at t = {}", r.sim.time),
                Some((t, false)) if r.sim.time > t => stop.store(true, Ordering::Relaxed),
                _ => {}
            }
        })
        .map(|(_, m)| m)
        .map_err(|e| e.to_string())
    }

    #[test]
    fn a_resumed_measurement_is_the_uninterrupted_one() {
        let case = drop_case();
        let go = AtomicBool::new(false);
        let whole_dir = fresh_dir("whole");
        let whole = pressures(&case, &whole_dir, &go, None).unwrap();
        assert!(whole.len() > 20, "{} steps", whole.len());

        // Interrupted between checkpoints, where it writes its own, then resumed.
        let dir = fresh_dir("interrupted");
        let stop = AtomicBool::new(false);
        let e = pressures(&case, &dir, &stop, Some((0.6 * END, false))).unwrap_err();
        assert!(e.contains("interrupted"), "{e}");
        stop.store(false, Ordering::Relaxed);
        assert_eq!(pressures(&case, &dir, &stop, None).unwrap(), whole);
        // Run again once ended: the same measurement, nothing run.
        assert_eq!(pressures(&case, &dir, &stop, None).unwrap(), whole);

        // Killed after a scheduled checkpoint: resumed from it with the record saved there.
        let killed = fresh_dir("killed");
        let died = catch_unwind(AssertUnwindSafe(|| {
            pressures(&case, &killed, &go, Some((0.6 * END, true)))
        }));
        assert!(died.is_err());
        assert_eq!(pressures(&case, &killed, &go, None).unwrap(), whole);

        // A record that is not of the checkpoint's time is refused, by name.
        let record = whole_dir.join(FILE);
        let text = std::fs::read_to_string(&record).unwrap();
        let saved: Saved<Vec<(f64, f64)>> = serde_json::from_str(&text).unwrap();
        save(&record, 0.5 * saved.time, &saved.measured).unwrap();
        let e = pressures(&case, &whole_dir, &go, None).unwrap_err();
        assert!(e.contains("record.json") && e.contains("remove"), "{e}");
        for d in [whole_dir, dir, killed] {
            let _ = std::fs::remove_dir_all(d);
        }
    }
}
