//! Where the plane wall faces of a case lie, measured on its particles: half a cell beyond
//! the wall layer nearest the fluid (the no-slip plane of the wall treatment), against where
//! the case file puts them.

use super::context::AXES;
use super::pieces::{Piece, Surface};
use crate::geometry::{Region, face};
use crate::particles::Kind;

/// One plane face of a tank, an obstacle or a wall box.
#[derive(Clone, Debug, PartialEq)]
pub struct FacePlacement {
    /// `geometry[i]`.
    pub key: String,
    /// `x-`, `x+`, `y-`, ...
    pub face: String,
    /// The coordinate along the face's axis that the case gives.
    pub requested: f64,
    /// Half a cell beyond the wall layer nearest the fluid, the cell being the distance
    /// between that layer and the next.
    pub effective: f64,
    /// That distance, the lattice spacing across the face.
    pub spacing: f64,
}

impl FacePlacement {
    pub fn offset(&self) -> f64 {
        self.effective - self.requested
    }
}

/// A piece's particles and the spacing of its lattice along each axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// `geometry[i]`.
    pub key: String,
    pub kind: u32,
    pub particles: usize,
    pub spacing: Vec<f64>,
}

pub(super) fn lattices<const D: usize>(pieces: &[Piece<D>]) -> Vec<Lattice> {
    pieces
        .iter()
        .enumerate()
        .map(|(i, p)| Lattice {
            key: format!("geometry[{i}]"),
            kind: p.kind,
            particles: p.points.len(),
            spacing: p.spacing.to_vec(),
        })
        .collect()
}

/// The placements of every plane wall face that has at least two layers of particles (not
/// across periodic axes). A tank's layers along a face are its particles of that face; a
/// box's are the coordinates of all its particles along the face's axis, extreme first.
pub(super) fn placements<const D: usize>(
    pieces: &[Piece<D>],
    periodic: &[bool; D],
) -> Vec<FacePlacement> {
    let mut out = Vec::new();
    for (i, piece) in pieces.iter().enumerate() {
        if piece.kind != Kind::WALL {
            continue;
        }
        // The box whose faces the layers line, and whether the layers lie outside it.
        let (min, max, outside) = match &piece.surface {
            Surface::Tank { min, max } => (min, max, true),
            Surface::Of(Region::Box { min, max }) => (min, max, false),
            _ => continue,
        };
        for k in (0..D).filter(|&k| !periodic[k]) {
            for side in 0..2u32 {
                let code = face::of_box(k, side);
                let mut layers: Vec<f64> = piece
                    .points
                    .iter()
                    .filter(|x| !outside || piece.surface.face(x) == code)
                    .map(|x| x[k])
                    .collect();
                layers.sort_by(f64::total_cmp);
                layers.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * (1.0 + b.abs()));
                if layers.len() < 2 {
                    continue;
                }
                // Towards the fluid: up for a tank's low face and a box's high face.
                let towards_fluid_up = (side == 0) == outside;
                let (first, next) = if towards_fluid_up {
                    (layers[layers.len() - 1], layers[layers.len() - 2])
                } else {
                    (layers[0], layers[1])
                };
                let spacing = (first - next).abs();
                let effective = if towards_fluid_up {
                    first + 0.5 * spacing
                } else {
                    first - 0.5 * spacing
                };
                out.push(FacePlacement {
                    key: format!("geometry[{i}]"),
                    face: format!("{}{}", AXES[k], if side == 0 { "-" } else { "+" }),
                    requested: if side == 0 { min[k] } else { max[k] },
                    effective,
                    spacing,
                });
            }
        }
    }
    out
}
