//! Passes beyond those of `passes::declare`, as the device runs them: a model-registered term
//! brings its kernel through [`GpuPass`] and [`Gpu::with`], binds its arrays by name
//! ([`crate::bind::Named`]) and launches with the primitives here (one thread per particle,
//! the cell grid of the last build, a minimum by particle id for its dt limits).

use super::*;

/// What a further pass's launch needs of the model, in the device's precision.
#[derive(Clone, Copy, Debug)]
pub struct Launch {
    pub h: f32,
    /// The Wendland kernel's normalisations: of `W` and of `F = -(1/r) dW/dr`.
    pub w_norm: f32,
    pub f_norm: f32,
    pub dim: u32,
}

impl Launch {
    pub fn of<const D: usize>(model: &Model<D>) -> Launch {
        Launch {
            h: model.h() as f32,
            w_norm: model.kernel.w_norm as f32,
            f_norm: model.kernel.f_norm as f32,
            dim: D as u32,
        }
    }
}

/// A further pass on the device: the GPU counterpart of `lahar_sim::backend::CpuPass`.
pub trait GpuPass<R: Runtime> {
    fn declaration(&self) -> Pass;
    fn run(&self, gpu: &Gpu<R>, at: &Launch);
    /// The dt limits it sets at the current state, in the order its declaration names them.
    fn limits(&self, _gpu: &Gpu<R>, _at: &Launch) -> Vec<Limit> {
        Vec::new()
    }
}

impl<R: Runtime> Gpu<R> {
    /// This backend, also running `pass` at each evaluation.
    pub fn with(mut self, pass: impl GpuPass<R> + 'static) -> Self {
        self.further.push(Box::new(pass));
        self
    }

    pub fn client(&self) -> &ComputeClient<R> {
        &self.client
    }

    /// Particles on the device.
    pub fn count(&self) -> usize {
        self.n
    }

    /// The launch shape of one thread per particle.
    pub fn per_particle(&self) -> (CubeCount, CubeDim) {
        (Self::blocks(self.n), Self::dim())
    }

    /// The cells of the last neighbour build, for [`crate::kernels::cells::walk`].
    pub fn cells(&self) -> cells::GridLaunch<f32, R> {
        self.grid(&self.cell_start)
    }

    /// The minimum of the per-particle f32 array `name` (`f32::MAX` where a particle sets
    /// no bound) and the id of the particle that sets it (the smaller id of equal ones).
    pub fn min_by_id(&self, name: &str) -> Limit {
        let values = self.real_names.iter().position(|n| *n == name);
        let values = self.real[values.unwrap_or_else(|| panic!("no field `{name}`"))]
            .buf
            .clone();
        let ids = self.int[self.id_field()].clone();
        let (v, key) = self.min_with_key::<f32>(values, ids, f32::MAX, 4);
        let words = self.read::<u32>(&[&v, &key]);
        device_limit(words[0][0], words[1][0])
    }

    fn id_field(&self) -> usize {
        self.int_names
            .iter()
            .position(|n| *n == "id")
            .expect("the id field")
    }
}

/// A reduced minimum (f32 bits, `f32::MAX` for none) and its id, as a host limit.
pub(super) fn device_limit(bits: u32, id: u32) -> Limit {
    let dt = f32::from_bits(bits);
    Limit {
        dt: if dt == f32::MAX {
            f64::INFINITY
        } else {
            dt as f64
        },
        id,
    }
}
