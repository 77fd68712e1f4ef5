//! Honest accounting of the fluid: where each particle that left the domain went out, and
//! how far fluid has got into the walls. A fluid particle removed outside the domain either
//! left through an open side (over the top of an open tank's walls, or where no wall bounds
//! the domain) or leaked through a wall; one still inside the domain may lie behind a wall's
//! no-slip plane (inside the wall's solid region), which the wall treatment should prevent.

use crate::backend::Departure;
use crate::geometry::Region;
use crate::model::Model;
use crate::particles::Kind;
use crate::space::Space;
use crate::vector::{Vector, norm};

/// How a removed particle left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    OpenSide,
    ThroughWall,
}

impl Exit {
    pub fn name(self) -> &'static str {
        match self {
            Exit::OpenSide => "open_side",
            Exit::ThroughWall => "through_wall",
        }
    }
}

/// How `d` left: through a wall when the line back from where it was removed, against its
/// velocity, crosses a wall's solid within `reach`. A particle in free flight moves on a
/// parabola, which lies below the tangent line at any of its points: a splash that cleared the
/// top of a wall keeps the line back clear of the wall too.
pub fn exit<const D: usize>(walls: &[Region<D>], d: &Departure<D>, reach: f64, step: f64) -> Exit {
    let speed = norm(&d.velocity);
    if speed == 0.0 {
        return Exit::OpenSide;
    }
    let back: Vector<D> = d.velocity.map(|v| -v / speed);
    let samples = (reach / step).ceil() as usize;
    let crosses = (0..=samples).any(|j| {
        let s = j as f64 * step;
        let x: Vector<D> = std::array::from_fn(|k| d.position[k] + s * back[k]);
        walls.iter().any(|w| w.contains(&x))
    });
    if crosses {
        Exit::ThroughWall
    } else {
        Exit::OpenSide
    }
}

/// How far a particle that leaked through a wall may travel before it is outside the domain:
/// the widest gap between the walls and the domain's bounds.
pub fn exit_reach<const D: usize>(walls: &[Region<D>], space: &Space<D>) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; D], [f64::NEG_INFINITY; D]);
    for w in walls {
        let (a, b) = w.bounds();
        for k in 0..D {
            lo[k] = lo[k].min(a[k]);
            hi[k] = hi[k].max(b[k]);
        }
    }
    (0..D)
        .filter(|&k| !space.periodic[k] && lo[k] <= hi[k])
        .map(|k| (lo[k] - space.min[k]).max(space.max[k] - hi[k]))
        .fold(0.0, f64::max)
}

/// Fluid particles inside a wall's solid region (behind its no-slip plane): how many, and
/// how deep the deepest lies (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BehindWalls {
    pub count: usize,
    pub depth: f64,
}

pub fn behind_walls<const D: usize>(walls: &[Region<D>], model: &Model<D>) -> BehindWalls {
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (x, kind) = (f.vector::<D>(c.x), f.ints(c.kind));
    let mut out = BehindWalls::default();
    for i in (0..f.len()).filter(|&i| kind[i] == Kind::FLUID) {
        let depth = walls.iter().map(|w| w.depth(&x[i])).fold(0.0, f64::max);
        if depth > 0.0 {
            out.count += 1;
            out.depth = out.depth.max(depth);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_particle_is_judged_by_the_line_back_along_its_velocity() {
        // A wall slab below z = 0 and x in [0, 1].
        let walls = [Region::Box {
            min: [0.0, -0.1],
            max: [1.0, 0.0],
        }];
        let left = |position, velocity| {
            exit(
                &walls,
                &Departure {
                    id: 0,
                    position,
                    velocity,
                },
                0.25,
                0.01,
            )
        };
        // Through the slab, downwards, and slantwise.
        assert_eq!(left([0.5, -0.2], [0.0, -1.0]), Exit::ThroughWall);
        assert_eq!(left([0.5, -0.2], [0.5, -1.0]), Exit::ThroughWall);
        // Falling past its end, beside it.
        assert_eq!(left([1.1, -0.2], [0.0, -1.0]), Exit::OpenSide);
        // Up and away over the top: the line back stops short of the slab.
        assert_eq!(left([0.5, 0.3], [0.0, 1.0]), Exit::OpenSide);
        // A splash that cleared the slab's end and fell beside it.
        assert_eq!(left([1.1, -0.2], [0.3, -1.0]), Exit::OpenSide);
        assert_eq!(left([0.5, 0.3], [0.0, 0.0]), Exit::OpenSide);
    }
}
