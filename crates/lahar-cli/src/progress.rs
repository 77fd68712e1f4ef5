//! The progress bar of `lahar run`: simulated time against the end, dt and the term that
//! limits it, the time ratio (simulated/wall) and the estimated time left.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use lahar_sim::simulation::StepInfo;
use std::time::Instant;

pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    t0: f64,
    end: f64,
    last_draw: Instant,
}

/// `0.05 (1:20)` or `2.5 (2.5:1)`.
pub fn ratio_text(ratio: f64) -> String {
    if ratio <= 0.0 || !ratio.is_finite() {
        "-".into()
    } else if ratio < 1.0 {
        format!("{ratio:.3} (1:{:.0})", 1.0 / ratio)
    } else {
        format!("{ratio:.3} ({ratio:.1}:1)")
    }
}

fn duration_text(s: f64) -> String {
    if !s.is_finite() {
        return "-".into();
    }
    let s = s.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

impl Progress {
    pub fn new(t0: f64, end: f64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
        bar.set_style(ProgressStyle::with_template("{bar:30} {msg}").expect("static template"));
        let now = Instant::now();
        Progress {
            bar,
            start: now,
            t0,
            end,
            last_draw: now,
        }
    }

    fn ratio(&self, t: f64) -> f64 {
        (t - self.t0) / self.start.elapsed().as_secs_f64().max(1e-9)
    }

    pub fn update(&mut self, t: f64, step: u64, info: &StepInfo) {
        if self.last_draw.elapsed().as_millis() < 100 {
            return;
        }
        self.last_draw = Instant::now();
        let ratio = self.ratio(t);
        let (term, _) = info.limit();
        self.bar.set_position(((t / self.end) * 1000.0) as u64);
        self.bar.set_message(format!(
            "t = {t:.4}/{} s  step {step}  dt = {:.3e} ({term})  ratio {}  ETA {}",
            self.end,
            info.dt,
            ratio_text(ratio),
            duration_text((self.end - t) / ratio)
        ));
    }

    /// Position only (validations), at most every 100 ms.
    pub fn tick(&mut self, t: f64) {
        if self.last_draw.elapsed().as_millis() < 100 {
            return;
        }
        self.last_draw = Instant::now();
        let ratio = self.ratio(t);
        self.bar.set_position(((t / self.end) * 1000.0) as u64);
        self.bar.set_message(format!(
            "t = {t:.4}/{} s  ratio {}  ETA {}",
            self.end,
            ratio_text(ratio),
            duration_text((self.end - t) / ratio)
        ));
    }

    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }

    /// The end-of-run line: time, steps, speed, and where the fluid went (`fluid`).
    pub fn summary(&self, t: f64, steps: u64, fluid: &str) -> String {
        let wall = self.start.elapsed().as_secs_f64();
        format!(
            "done: t = {t:.4} s, {steps} steps, wall {}, time ratio {}; {fluid} (removed.csv lists each particle removed)",
            duration_text(wall),
            ratio_text(self.ratio(t))
        )
    }
}
