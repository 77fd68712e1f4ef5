//! The launches of the passes and the integrator stages, their buffers bound by name.

use super::*;
use lahar_physics::codes::OWN_PRESSURE;

impl<R: Runtime> Gpu<R> {
    /// `to = from` on the device, every particle (same shape and element size).
    pub(super) fn copy(&self, from: RealId, to: RealId) {
        let (src, dst) = (&self.real[from.0], &self.real[to.0]);
        let len = src.buf.len;
        if src.wide {
            integrate::copy::launch::<f64, R>(
                &self.client,
                Self::blocks(len),
                Self::dim(),
                src.buf.arg(),
                dst.buf.arg(),
            );
        } else {
            integrate::copy::launch::<u32, R>(
                &self.client,
                Self::blocks(len),
                Self::dim(),
                src.buf.arg(),
                dst.buf.arg(),
            );
        }
    }

    pub(super) fn eos(&self) {
        eos::eos::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            eos::State::<f32, f64>::bind(self),
            eos::Pressure::<f32>::bind(self),
        );
    }

    pub(super) fn wall<const D: usize>(&self, model: &Model<D>) {
        // A case without wall schedules binds the zeros it never reads.
        let scheduled = (!model.scheduled_temperatures.is_empty())
            .then(|| self.f32_buf(&f32s(&model.scheduled_temperatures)));
        wall::wall::launch::<f64, f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            wall::Particles::<f32>::bind(self),
            self.named("density_wide"),
            self.named("temperature_wide"),
            self.grid(&self.cell_start),
            self.named("external"),
            model.h() as f32,
            model.kernel.w_norm as f32,
            u32::from(model.physics.clamp_wall_pressure),
            model.physics.min_density_ratio() as f32,
            u32::from(model.particles.fluid_walls.is_some()),
            scheduled.as_ref().unwrap_or(&self.scratch).arg(),
            D as u32,
        );
    }

    pub(super) fn viscosity<const D: usize>(&self, model: &Model<D>) {
        viscosity::viscosity::launch::<f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            viscosity::State::<f32>::bind(self),
            self.grid(&self.cell_start),
            viscosity::Rheology::<f32>::bind(self),
            model.h() as f32,
            model.kernel.f_norm as f32,
            std::f32::consts::LN_10,
            f32::MAX,
            viscosity::Viscous::<f32>::bind(self),
            model.particles.heat.is_some(),
            D as u32,
        );
    }

    pub(super) fn correction<const D: usize>(&self, model: &Model<D>) {
        if !model.physics.kernel_correction {
            return;
        }
        correction::correction::launch::<f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            correction::State::<f32>::bind(self),
            self.grid(&self.cell_start),
            model.h() as f32,
            model.kernel.f_norm as f32,
            correction::Matrices::<f32>::bind(self),
            D as u32,
        );
    }

    /// The surface pass; nothing where the case has no surface tension.
    pub(super) fn surface<const D: usize>(&self, model: &Model<D>) {
        if model.physics.interfaces.is_empty() {
            return;
        }
        surface::surface::launch::<f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            surface::State::<f32>::bind(self),
            self.grid(&self.cell_start),
            model.h() as f32,
            model.kernel.f_norm as f32,
            surface::Gradients::<f32>::bind(self),
            D as u32,
        );
    }

    /// The force pass; where the kernel gradient is measured, renormalises the kernel by its
    /// mean moment, summed on the device.
    pub(super) fn force<const D: usize>(&self, model: &mut Model<D>) {
        let (dd, av) = (
            model.physics.density_diffusion,
            model.physics.artificial_viscosity,
        );
        let measure = model.physics.measured_gradient;
        let packed = self.empty(if measure { 2 * self.n } else { 2 }, 4);
        force::force::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            force::State::<f32, f64>::bind(self),
            self.grid(&self.cell_start),
            force::Terms::<f32>::bind(self),
            model.h() as f32,
            model.kernel.f_norm as f32,
            av.map_or(0.0, |av| av.alpha) as f32,
            av.map_or(0.0, |av| av.alpha * av.wall_factor) as f32,
            u32::from(dd.is_some()),
            u32::from(dd.is_some_and(|d| d.hydrostatic_correction)),
            u32::from(av.is_some()),
            u32::from(av.is_some_and(|av| av.wall_normal_only)),
            u32::from(model.physics.kernel_correction),
            u32::from(measure),
            u32::from(model.physics.number_density.is_some()),
            model
                .physics
                .number_density
                .map_or(0.0, |n| n.interface_repulsion) as f32,
            model
                .physics
                .number_density
                .map_or(OWN_PRESSURE, |n| n.interface_pressure.code()),
            u32::from(model.particles.fluid_walls.is_some()),
            u32::from(!model.physics.interfaces.is_empty()),
            force::Rates::<f32>::bind(self),
            packed.arg(),
            model.several_rest_densities(),
            model.particles.heat.is_some(),
            D as u32,
        );
        if measure {
            let total = self.sum_rows::<f32>(packed, self.n, 2, 4);
            let s = self.read::<f32>(&[&total]).remove(0);
            model.renormalise_gradient(s[0] as f64, s[1] as f64);
        }
    }

    /// The shifting pass; nothing where the case does not shift.
    pub(super) fn shifting<const D: usize>(&self, model: &Model<D>) {
        if model.particles.shift.is_none() {
            return;
        }
        let k = lahar_sim::passes::shifting::consts(model);
        shifting::shifting::launch::<f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            shifting::State::<f32>::bind(self),
            self.grid(&self.cell_start),
            k.h as f32,
            k.w_norm as f32,
            k.f_norm as f32,
            k.w_dp as f32,
            shifting::Shifts::<f32>::bind(self),
            D as u32,
        );
    }

    /// Moves the fluid particles by `step = U dt` times their shifts.
    pub(super) fn apply_shift<const D: usize>(&self, step: f64) {
        let k = self.consts();
        shifting::apply_shift::launch::<f64, f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            shifting::Shifted::<f64, f32>::bind(self),
            integrate::AxesLaunch::new(k.lo64.arg(), k.period64.arg(), k.periodic.arg()),
            step,
            D as u32,
        );
    }

    /// A sealed box's pressure shift (`lahar_physics::sealed`): the fluid's volume,
    /// compliance and rest volume summed on the device, and applied there, without a read.
    /// The device sums with its f32 masses: it holds the case's volume as summed with them.
    pub(super) fn seal<const D: usize>(
        &self,
        model: &Model<D>,
        sealed: lahar_sim::model::SealedVolume,
    ) {
        let c = model.particles.core;
        let threads = self.n.div_ceil(REDUCE_SPAN).max(1);
        let columns = reduce::SEALED_COLUMNS as usize;
        let partial = self.empty(columns * threads, 8);
        reduce::sealed_stage::launch::<f32, f64, R>(
            &self.client,
            Self::blocks(threads),
            Self::dim(),
            reduce::Sealed::<f32, f64>::bind(self),
            threads as u32,
            partial.arg(),
            sealed.rest.is_some(),
        );
        let sums = self.sum_rows::<f64>(partial, threads, columns, 8);
        let copy = self.copy_of(c.rho).expect("densities are kept wide");
        integrate::seal::launch::<f64, f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            self.field(c.rho).arg(),
            copy.arg(),
            self.named("sound_speed"),
            self.int[c.kind.0].arg(),
            sums.arg(),
            sealed.volume.device,
            sealed.rest.map_or(0.0, |r| r.device),
            sealed.rest.is_some(),
        );
    }

    /// `field = saved + step * rate` for each integrated pair, fluid particles only; a field
    /// kept wide in f64, with its f32 copy.
    pub(super) fn advance_pairs<const D: usize>(&self, model: &Model<D>, step: f64) {
        let c = model.particles.core;
        for pair in &model.particles.integrated {
            if let Some(copy) = self.copy_of(pair.field) {
                integrate::advance_wide::launch::<f64, f32, R>(
                    &self.client,
                    Self::blocks(self.n),
                    Self::dim(),
                    self.field(pair.field).arg(),
                    copy.arg(),
                    self.field(pair.saved).arg(),
                    self.field(pair.rate).arg(),
                    self.int[c.kind.0].arg(),
                    step,
                    self.real[pair.field.0].comps as u32,
                );
                continue;
            }
            integrate::advance::launch::<f32, R>(
                &self.client,
                Self::blocks(self.n),
                Self::dim(),
                self.field(pair.field).arg(),
                self.field(pair.saved).arg(),
                self.field(pair.rate).arg(),
                self.int[c.kind.0].arg(),
                step as f32,
                self.real[pair.field.0].comps as u32,
            );
        }
    }

    pub(super) fn advance_positions<const D: usize>(&self, model: &Model<D>, step: f64) {
        let c = model.particles.core;
        let k = self.consts();
        integrate::advance_positions::launch::<f64, f32, R>(
            &self.client,
            Self::blocks(self.n),
            Self::dim(),
            self.field(c.x).arg(),
            self.x32.arg(),
            self.field(c.x_n).arg(),
            self.field(c.v_n).arg(),
            self.field(c.v).arg(),
            self.int[c.kind.0].arg(),
            integrate::AxesLaunch::new(k.lo64.arg(), k.period64.arg(), k.periodic.arg()),
            step,
            D as u32,
        );
    }

    pub(super) fn copy_state<const D: usize>(&self, model: &Model<D>, to_saved: bool) {
        let c = model.particles.core;
        for pair in &model.particles.integrated {
            if to_saved {
                self.copy(pair.field, pair.saved);
            } else {
                self.copy(pair.saved, pair.field);
            }
        }
        if to_saved {
            self.copy(c.x, c.x_n);
        } else {
            // x = x^n (+ 0 v), which also refreshes the f32 copy.
            self.advance_positions(model, 0.0);
            for (i, copy) in &self.copies {
                integrate::narrow::launch::<f64, f32, R>(
                    &self.client,
                    Self::blocks(copy.len),
                    Self::dim(),
                    self.real[*i].buf.arg(),
                    copy.arg(),
                );
            }
        }
    }
}
