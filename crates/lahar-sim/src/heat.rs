//! The heat through each thermal wall: the walls of a case that exchange heat with the
//! fluid (isothermal or heat-flux faces), and the power each gives the fluid, summed over
//! the fluid's pairs with its particles by the force interaction itself (so that it is the
//! very heat the temperature rates took in).

use crate::model::Model;
use crate::neighbours::NeighbourList;
use crate::particles::Kind;
use crate::passes::gather::{HostParticles, Walker, force_consts};
use lahar_physics::interaction::force::{ForceConsts, force_pair, force_sums};
use lahar_physics::interaction::in_support;
use lahar_physics::vector::V3;
use rayon::prelude::*;

/// A wall that exchanges heat: the particles of `[[geometry]]` entry `piece`, on its face
/// `face` (`geometry::face`) where the condition is a tank face's.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatWall {
    pub name: String,
    pub piece: u32,
    pub face: Option<u32>,
    /// The power of conduction alone, `k dT A / L` (W), where the case defines a Nusselt
    /// reference (`[heat.nusselt]`) and the wall's area is known: `Nu = Q / reference`.
    pub reference: Option<f64>,
}

impl HeatWall {
    fn holds(&self, piece: u32, face: u32) -> bool {
        self.piece == piece && self.face.is_none_or(|f| f == face)
    }
}

/// An isothermal wall's temperature in time: piecewise linear through `(time, value)`,
/// held at the end values outside.
#[derive(Clone, Debug, PartialEq)]
pub struct WallSchedule {
    pub time: Vec<f64>,
    pub value: Vec<f64>,
}

impl WallSchedule {
    pub fn at(&self, t: f64) -> f64 {
        let (ts, vs) = (&self.time, &self.value);
        match ts.partition_point(|&x| x <= t) {
            0 => vs[0],
            i if i == ts.len() => vs[i - 1],
            i => vs[i - 1] + (vs[i] - vs[i - 1]) * (t - ts[i - 1]) / (ts[i] - ts[i - 1]),
        }
    }
}

/// The power (W; per metre of depth in 2-D) each of `walls` gives the fluid at the current
/// state, positive into it.
pub fn wall_heat_flows<const D: usize>(
    model: &Model<D>,
    nl: &NeighbourList,
    walls: &[HeatWall],
) -> Vec<f64> {
    if walls.is_empty() || model.particles.heat.is_none() {
        return vec![0.0; walls.len()];
    }
    let c = model.particles.core;
    let f = &model.particles.fields;
    let (kind, piece, face, m) = (
        f.ints(c.kind),
        f.ints(c.piece),
        f.ints(c.face),
        f.scalar(c.m),
    );
    let group: Vec<Option<usize>> = (0..f.len())
        .map(|b| {
            (kind[b] == Kind::WALL)
                .then(|| walls.iter().position(|w| w.holds(piece[b], face[b])))
                .flatten()
        })
        .collect();
    let particles = HostParticles::of(model);
    let walker = Walker::of(model);
    let consts: Vec<ForceConsts<f64>> = (0..model.fluids.len())
        .map(|fl| force_consts(model, fl))
        .collect();
    let per_particle: Vec<Vec<f64>> = (0..f.len())
        .into_par_iter()
        .filter(|&a| kind[a] == Kind::FLUID)
        .map(|a| {
            let k = &consts[particles.fluid[a] as usize];
            let home = particles.force_point::<true, true>(a);
            let l_a = particles.correction(a, k.correct == 1);
            let mut flows = vec![0.0; walls.len()];
            for (b, r, r2) in walker.listed(nl, a) {
                if let Some(g) = group[b]
                    && in_support(r2, k.support2)
                {
                    let mut s = force_sums(V3::of(&[0.0; D]));
                    let pb = particles.force_point::<true, true>(b);
                    force_pair(&mut s, &home, &pb, &l_a, r, r2, k, D as u32);
                    flows[g] += m[a] * s.heat;
                }
            }
            flows
        })
        .collect();
    // Summed in particle order, so that the result does not depend on the thread count.
    per_particle
        .iter()
        .fold(vec![0.0; walls.len()], |total, flows| {
            total.iter().zip(flows).map(|(t, q)| t + q).collect()
        })
}
