//! Probes and gauges: Shepard interpolation of the fluid at points (pressure sensors) and the
//! water level along vertical lines (the height where the interpolated fluid fraction falls
//! below 0.5). The vertical axis is the last one (y in 2-D, z in 3-D).

use crate::backend::Backend;
use crate::model::Model;
use crate::vector::Vector;

/// Where the fluid is sampled (the kernel's centre) and the sensor that each neighbour's
/// pressure is carried to (`lahar_physics::interaction::sample`); the same point for a
/// sensor away from walls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplePoint<const D: usize> {
    pub point: Vector<D>,
    pub sensor: Vector<D>,
}

impl<const D: usize> SamplePoint<D> {
    pub fn at(point: Vector<D>) -> Self {
        SamplePoint {
            point,
            sensor: point,
        }
    }
}

/// Fluid quantities interpolated at a point from fluid particles only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const D: usize> {
    /// `sum_f V_f W`: the fluid fraction (1 inside the bulk, 0 outside the fluid).
    pub fraction: f64,
    /// Shepard averages `sum_f q_f V_f W / sum_f V_f W` (0 where no fluid is in reach).
    pub pressure: f64,
    pub velocity: Vector<D>,
}

impl<const D: usize> Sample<D> {
    /// From the sums `sum V W`, `sum p V W` and `sum v V W`.
    pub fn from_sums(weight: f64, pressure: f64, velocity: Vector<D>) -> Self {
        if weight > 0.0 {
            Sample {
                fraction: weight,
                pressure: pressure / weight,
                velocity: velocity.map(|v| v / weight),
            }
        } else {
            Sample {
                fraction: 0.0,
                pressure: 0.0,
                velocity: [0.0; D],
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Probe<const D: usize> {
    pub name: String,
    /// Where the sensor is (on a face).
    pub sensor: Vector<D>,
    /// Where the fluid is sampled: the sensor moved into the fluid along the face normal.
    pub point: Vector<D>,
    /// Below this fluid fraction at `point` the probe is dry and reads nothing.
    pub min_fraction: f64,
}

impl<const D: usize> Probe<D> {
    pub fn sample_point(&self) -> SamplePoint<D> {
        SamplePoint {
            point: self.point,
            sensor: self.sensor,
        }
    }
}

/// What the probes and gauges read at the current state, from one sampling of all their
/// points: each probe's pressure and velocity components (NaN, an empty cell, where the
/// probe is dry), then each gauge's level, in the order of the CSV columns.
pub fn readings<const D: usize, B: Backend<D> + ?Sized>(
    backend: &B,
    model: &Model<D>,
    probes: &[Probe<D>],
    gauges: &[Gauge<D>],
) -> Vec<f64> {
    let lines: Vec<Vec<Vector<D>>> = gauges.iter().map(Gauge::points).collect();
    let points: Vec<SamplePoint<D>> = probes
        .iter()
        .map(Probe::sample_point)
        .chain(lines.iter().flatten().copied().map(SamplePoint::at))
        .collect();
    let samples = backend.sample(model, &points);
    let (at_probes, mut on_lines) = samples.split_at(probes.len());
    let mut out: Vec<f64> = probes
        .iter()
        .zip(at_probes)
        .flat_map(|(p, s)| {
            let wet = s.fraction >= p.min_fraction;
            std::iter::once(s.pressure)
                .chain(s.velocity)
                .map(move |v| if wet { v } else { f64::NAN })
        })
        .collect();
    for (g, line) in gauges.iter().zip(&lines) {
        let (here, rest) = on_lines.split_at(line.len());
        on_lines = rest;
        let fractions: Vec<f64> = here.iter().map(|s| s.fraction).collect();
        out.push(g.level(line, &fractions));
    }
    out
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gauge<const D: usize> {
    pub name: String,
    /// Horizontal coordinates in the first D-1 components; the last is unused.
    pub base: Vector<D>,
    pub bottom: f64,
    pub top: f64,
    pub spacing: f64,
}

impl<const D: usize> Gauge<D> {
    /// Sample points from bottom to top.
    pub fn points(&self) -> Vec<Vector<D>> {
        let n = ((self.top - self.bottom) / self.spacing).ceil() as usize + 1;
        (0..n)
            .map(|i| {
                let mut p = self.base;
                p[D - 1] = (self.bottom + i as f64 * self.spacing).min(self.top);
                p
            })
            .collect()
    }

    /// The level: the highest sample where the fraction is at least 0.5, interpolated with
    /// the sample above it; `bottom` when no sample reaches 0.5. Scanning from the top keeps
    /// the kernel's truncation at the floor (fraction about 0.5 there) from reading as dry.
    pub fn level(&self, points: &[Vector<D>], fractions: &[f64]) -> f64 {
        let Some(i) = fractions.iter().rposition(|&f| f >= 0.5) else {
            return self.bottom;
        };
        if i + 1 == fractions.len() {
            return points[i][D - 1];
        }
        let (z0, z1) = (points[i][D - 1], points[i + 1][D - 1]);
        let (f0, f1) = (fractions[i], fractions[i + 1]);
        z0 + (f0 - 0.5) / (f0 - f1) * (z1 - z0)
    }
}
