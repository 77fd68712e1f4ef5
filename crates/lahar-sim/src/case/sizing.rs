//! The size of a case before it is built: particle counts of the primitives and memory per
//! particle, so that a case too large for this machine fails before allocating.

use super::schema::Shape;
use crate::geometry::lattice_dims;
use crate::model::search_radius;
use crate::particles::Particles;
use crate::vector::from_slice;

/// Bytes of the neighbour list and sort keys per neighbour, beside the fields.
const BYTES_PER_NEIGHBOUR: usize = 4;

pub(super) const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

/// Particle count of a primitive, computed without generating it.
pub(super) fn estimate_count<const D: usize>(shape: &Shape, dp: f64, thickness: f64) -> usize {
    let boxed = |min: &[f64], max: &[f64]| -> usize {
        if min.len() != D || max.len() != D {
            return 0;
        }
        lattice_dims::<D>(&from_slice(min), &from_slice(max), dp)
            .iter()
            .product()
    };
    match shape {
        Shape::FluidBox { min, max, .. }
        | Shape::WallBox { min, max, .. }
        | Shape::ObstacleBox { min, max, .. } => boxed(min, max),
        Shape::Tank { min, max, .. } => {
            if min.len() != D || max.len() != D {
                return 0;
            }
            let grown: Vec<f64> = min.iter().map(|m| m - thickness).collect();
            let grown_max: Vec<f64> = max.iter().map(|m| m + thickness).collect();
            boxed(&grown, &grown_max)
        }
        Shape::Cylinder { radius, length, .. } => {
            let area = std::f64::consts::PI * (radius + dp).powi(2);
            (if D == 2 {
                area / (dp * dp)
            } else {
                area * (length.unwrap_or(0.0) + dp) / dp.powi(3)
            }) as usize
        }
        Shape::Sphere { radius, .. } => ((2.0 * (radius + dp) / dp).powi(D as i32)) as usize,
    }
}

/// Memory per particle: the registered fields plus neighbour-list entries for the expected
/// number of neighbours within the search radius.
pub(super) fn bytes_per_particle(dim: usize, h: f64, dp: f64) -> usize {
    let p = Particles::new(dim);
    let fields: usize =
        p.fields.real.iter().map(|f| f.comps * 8).sum::<usize>() + p.fields.int.len() * 4;
    let r = search_radius(h) / dp;
    let neighbours = if dim == 2 {
        std::f64::consts::PI * r * r
    } else {
        4.0 / 3.0 * std::f64::consts::PI * r.powi(3)
    };
    // Sort keys (16 bytes) and list offsets (4) besides the lists themselves.
    fields + 20 + (neighbours.ceil() as usize) * BYTES_PER_NEIGHBOUR
}

/// MemAvailable from /proc/meminfo, bytes.
pub(super) fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
