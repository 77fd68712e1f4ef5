//! Every CUDA kernel compiled by NVRTC without a GPU or a driver (issue 11, first part: the
//! physics passes). CubeCL's own CUDA compiler turns each kernel, built as the backend
//! launches it (its arguments registered from a lavapipe backend's buffers), into CUDA C++,
//! and NVRTC, from the `nvidia-cuda-nvrtc-cu12` wheel that `scripts/test.sh` installs under
//! `target/nvrtc`, compiles it for sm_80, sm_89 and sm_90a. `cargo test --release -p lahar-gpu
//! nvrtc` runs this file; `LAHAR_NVRTC` names another install of the wheels.
#![cfg(all(feature = "cuda", feature = "wgpu"))]

use cubecl::CubeTask;
use cubecl::cuda::CudaCompiler;
use cubecl::prelude::*;
use cubecl::wgpu::WgpuRuntime;
use lahar_gpu::backend::Gpu;
use lahar_gpu::bind::Named;
use lahar_gpu::kernels::cells::Grid;
use lahar_gpu::kernels::{
    correction, eos, force, integrate, probes, reduce, shifting, sort, step, surface, viscosity,
    wall,
};
use lahar_sim::backend::Backend;
use std::path::PathBuf;
use std::sync::OnceLock;

const ARCHITECTURES: [&str; 3] = ["sm_80", "sm_89", "sm_90a"];

/// Where the wheels are installed: the NVRTC library and the CUDA runtime headers.
fn wheels() -> PathBuf {
    std::env::var_os("LAHAR_NVRTC").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/nvrtc"),
        PathBuf::from,
    )
}

/// Loads NVRTC from the wheel once. cudarc opens it by its soname, which then resolves to the
/// library already loaded, so no `LD_LIBRARY_PATH` is needed.
fn nvrtc_loaded() {
    static LOADED: OnceLock<libloading::Library> = OnceLock::new();
    LOADED.get_or_init(|| {
        let lib = wheels().join("nvidia/cuda_nvrtc/lib/libnvrtc.so.12");
        // SAFETY: loading NVRTC runs only its initialisers, which have no preconditions; the
        // library stays loaded for the life of the process (held in the static).
        unsafe { libloading::Library::new(&lib) }.unwrap_or_else(|e| {
            panic!(
                "NVRTC not found at {} ({e}); install it with scripts/test.sh or `pip install \
                 --target target/nvrtc nvidia-cuda-nvrtc-cu12 nvidia-cuda-runtime-cu12`",
                lib.display()
            )
        })
    });
}

/// NVRTC's PTX of `source` for `arch`, or its log.
fn nvrtc(source: &str, arch: &str) -> Result<String, String> {
    nvrtc_loaded();
    let include = wheels().join("nvidia/cuda_runtime/include");
    let options = cudarc::nvrtc::CompileOptions {
        include_paths: vec![include.display().to_string()],
        options: vec![format!("--gpu-architecture={arch}")],
        ..Default::default()
    };
    cudarc::nvrtc::compile_ptx_with_opts(source, options)
        .map(|ptx| ptx.to_src())
        .map_err(|e| format!("{e:?}"))
}

/// The CUDA C++ of a kernel, from CubeCL's CUDA compiler.
fn cuda_source<K: CubeKernel + 'static>(kernel: K) -> String {
    let task = KernelTask::<CudaCompiler, K>::new(kernel);
    task.compile(
        &mut CudaCompiler::default(),
        &Default::default(),
        ExecutionMode::Checked,
        task.address_type(),
    )
    .unwrap_or_else(|e| panic!("CubeCL's CUDA compiler: {e}"))
    .source
}

/// Compiles `source` for every architecture; the generated source is kept under
/// `target/nvrtc/sources` for inspection.
fn compiles(name: &str, source: &str) {
    let dir = wheels().join("sources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(format!("{name}.cu")), source).unwrap();
    for arch in ARCHITECTURES {
        if let Err(log) = nvrtc(source, arch) {
            panic!("{name} for {arch}: NVRTC failed:\n{log}");
        }
    }
    eprintln!("{name}: compiled for {}", ARCHITECTURES.join(", "));
}

/// A lavapipe backend holding a shipped case, shifting on so that its fields exist, whose
/// buffers give the launch arguments (a scalar argument's compilation argument is `()`: its
/// value does not shape the kernel).
fn backend<const D: usize>(case: &str) -> Gpu<WgpuRuntime> {
    let mut model =
        lahar_sim::case::build::<D>(&crate::common::shifted(&crate::common::shipped(case)))
            .unwrap()
            .model;
    let mut gpu = crate::common::lavapipe();
    Backend::<D>::restore_neighbours(&mut gpu, &mut model);
    gpu
}

fn launcher() -> (KernelSettings, KernelLauncher<WgpuRuntime>) {
    let settings = KernelSettings::default()
        .cube_dim(CubeDim::new_1d(256))
        .address_type(AddressType::U32);
    (settings.clone(), KernelLauncher::new(settings))
}

fn eos_source(gpu: &Gpu<WgpuRuntime>) -> String {
    let (settings, mut l) = launcher();
    let state = eos::State::<f32, f64>::register(eos::State::<f32, f64>::bind(gpu), &mut l);
    let out = eos::Pressure::<f32>::register(eos::Pressure::<f32>::bind(gpu), &mut l);
    cuda_source(eos::eos::Eos::<f32, f64, WgpuRuntime>::new(
        settings,
        gpu.client().clone(),
        state,
        out,
    ))
}

fn wall_source(gpu: &Gpu<WgpuRuntime>, dim: u32) -> String {
    let (settings, mut l) = launcher();
    let particles = wall::Particles::<f32>::register(wall::Particles::<f32>::bind(gpu), &mut l);
    let rho_wide = Array::<f64>::register(gpu.named("density_wide"), &mut l);
    let t_wide = Array::<f64>::register(gpu.named("temperature_wide"), &mut l);
    let grid = Grid::<f32>::register(gpu.cells(), &mut l);
    let external = Array::<f32>::register(gpu.named("external"), &mut l);
    // Any f32 array stands for the schedules' temperatures: only its type is compiled.
    let scheduled = Array::<f32>::register(gpu.named("external"), &mut l);
    cuda_source(wall::wall::Wall::<f64, f32, WgpuRuntime>::new(
        settings,
        gpu.client().clone(),
        particles,
        rho_wide,
        t_wide,
        grid,
        external,
        (),
        (),
        (),
        (),
        (),
        scheduled,
        dim,
    ))
}

fn force_source(
    gpu: &Gpu<WgpuRuntime>,
    several_rest_densities: bool,
    thermal: bool,
    dim: u32,
) -> String {
    let (settings, mut l) = launcher();
    let state = force::State::<f32, f64>::register(force::State::<f32, f64>::bind(gpu), &mut l);
    let grid = Grid::<f32>::register(gpu.cells(), &mut l);
    let terms = force::Terms::<f32>::register(force::Terms::<f32>::bind(gpu), &mut l);
    let out = force::Rates::<f32>::register(force::Rates::<f32>::bind(gpu), &mut l);
    let packed = array::<f32>(gpu, &mut l);
    cuda_source(force::force::Force::<f32, f64, WgpuRuntime>::new(
        settings,
        gpu.client().clone(),
        state,
        grid,
        terms,
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        (),
        out,
        packed,
        several_rest_densities,
        thermal,
        dim,
    ))
}

type L = KernelLauncher<WgpuRuntime>;

/// Every other kernel the backend launches, in each instantiation it uses, by name.
fn other_sources(gpu: &Gpu<WgpuRuntime>, dim: u32) -> Vec<(String, String)> {
    let c = || gpu.client().clone();
    let mut out = Vec::new();
    let (st, mut l) = launcher();
    let (state, grid, rheology, viscous) = (
        viscosity::State::<f32>::register(viscosity::State::<f32>::bind(gpu), &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        viscosity::Rheology::<f32>::register(viscosity::Rheology::<f32>::bind(gpu), &mut l),
        viscosity::Viscous::<f32>::register(viscosity::Viscous::<f32>::bind(gpu), &mut l),
    );
    for thermal in [false, true] {
        out.push((
            format!(
                "viscosity_{dim}d_{}",
                if thermal { "thermal" } else { "plain" }
            ),
            cuda_source(viscosity::viscosity::Viscosity::<f32, WgpuRuntime>::new(
                st.clone(),
                c(),
                state.clone(),
                grid.clone(),
                rheology.clone(),
                (),
                (),
                (),
                (),
                viscous.clone(),
                thermal,
                dim,
            )),
        ));
    }
    let (st, mut l) = launcher();
    let (state, grid, matrices) = (
        correction::State::<f32>::register(correction::State::<f32>::bind(gpu), &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        correction::Matrices::<f32>::register(correction::Matrices::<f32>::bind(gpu), &mut l),
    );
    out.push((
        format!("correction_{dim}d"),
        cuda_source(correction::correction::Correction::<f32, WgpuRuntime>::new(
            st,
            c(),
            state,
            grid,
            (),
            (),
            matrices,
            dim,
        )),
    ));
    let (st, mut l) = launcher();
    let (state, grid, gradients) = (
        surface::State::<f32>::register(surface::State::<f32>::bind(gpu), &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        surface::Gradients::<f32>::register(surface::Gradients::<f32>::bind(gpu), &mut l),
    );
    out.push((
        format!("surface_{dim}d"),
        cuda_source(surface::surface::Surface::<f32, WgpuRuntime>::new(
            st,
            c(),
            state,
            grid,
            (),
            (),
            gradients,
            dim,
        )),
    ));
    let (st, mut l) = launcher();
    let (state, grid, shifts) = (
        shifting::State::<f32>::register(shifting::State::<f32>::bind(gpu), &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        shifting::Shifts::<f32>::register(shifting::Shifts::<f32>::bind(gpu), &mut l),
    );
    out.push((
        format!("shifting_{dim}d"),
        cuda_source(shifting::shifting::Shifting::<f32, WgpuRuntime>::new(
            st,
            c(),
            state,
            grid,
            (),
            (),
            (),
            (),
            shifts,
            dim,
        )),
    ));
    for (which, name) in lahar_physics::timestep::LIMITS.iter().enumerate() {
        let (st, mut l) = launcher();
        let s = step::Limited::<f32>::register(step::Limited::<f32>::bind(gpu), &mut l);
        let dt = array::<f32>(gpu, &mut l);
        out.push((
            format!("limit_{name}_{dim}d"),
            cuda_source(step::limit::Limit::<f32, WgpuRuntime>::new(
                st,
                c(),
                s,
                (),
                (),
                (),
                dt,
                which as u32,
                dim,
            )),
        ));
    }
    let (st, mut l) = launcher();
    let (s, ok) = (
        step::Checked::<f64, f32>::register(step::Checked::<f64, f32>::bind(gpu), &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("stable_{dim}d"),
        cuda_source(step::stable::Stable::<f64, f32, WgpuRuntime>::new(
            st,
            c(),
            s,
            (),
            (),
            (),
            ok,
            dim,
        )),
    ));
    let (st, mut l) = launcher();
    let (s, lo, hi, periodic, ok) = (
        step::Moved::<f64>::register(step::Moved::<f64>::bind(gpu), &mut l),
        array::<f64>(gpu, &mut l),
        array::<f64>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("lists_valid_{dim}d"),
        cuda_source(step::lists_valid::ListsValid::<f64, WgpuRuntime>::new(
            st,
            c(),
            s,
            lo,
            hi,
            periodic,
            (),
            ok,
            dim,
        )),
    ));
    let (st, mut l) = launcher();
    let (s, partial) = (
        reduce::Summed::<f32>::register(reduce::Summed::<f32>::bind(gpu), &mut l),
        array::<f64>(gpu, &mut l),
    );
    out.push((
        format!("summary_stage_{dim}d"),
        cuda_source(
            reduce::summary_stage::SummaryStage::<f32, f64, WgpuRuntime>::new(
                st,
                c(),
                s,
                (),
                partial,
                dim,
            ),
        ),
    ));
    let (st, mut l) = launcher();
    let (s, partial) = (
        reduce::Shared::<f32, f64>::register(reduce::Shared::<f32, f64>::bind(gpu), &mut l),
        array::<f64>(gpu, &mut l),
    );
    out.push((
        format!("shares_stage_{dim}d"),
        cuda_source(
            reduce::shares_stage::SharesStage::<f32, f64, WgpuRuntime>::new(
                st,
                c(),
                s,
                (),
                partial,
                2,
                dim,
            ),
        ),
    ));
    let (st, mut l) = launcher();
    let (s, grid, points, sensors, sums) = (
        probes::Fluid::<f32, f64>::register(probes::Fluid::<f32, f64>::bind(gpu), &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        array::<f32>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
    );
    out.push((
        format!("sample_{dim}d"),
        cuda_source(probes::sample::Sample::<f32, f64, WgpuRuntime>::new(
            st,
            c(),
            s,
            grid,
            points,
            sensors,
            (),
            (),
            sums,
            dim,
        )),
    ));
    for comps in [1, dim] {
        let (st, mut l) = launcher();
        let (field, saved, rate, kind) = (
            array::<f32>(gpu, &mut l),
            array::<f32>(gpu, &mut l),
            array::<f32>(gpu, &mut l),
            array::<u32>(gpu, &mut l),
        );
        out.push((
            format!("advance_{comps}"),
            cuda_source(integrate::advance::Advance::<f32, WgpuRuntime>::new(
                st,
                c(),
                field,
                saved,
                rate,
                kind,
                (),
                comps,
            )),
        ));
    }
    let (st, mut l) = launcher();
    let (field, field32, saved, rate, kind) = (
        array::<f64>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<f64>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        "advance_wide".into(),
        cuda_source(
            integrate::advance_wide::AdvanceWide::<f64, f32, WgpuRuntime>::new(
                st,
                c(),
                field,
                field32,
                saved,
                rate,
                kind,
                (),
                1,
            ),
        ),
    ));
    let (st, mut l) = launcher();
    let (wide, narrow) = (array::<f64>(gpu, &mut l), array::<f32>(gpu, &mut l));
    out.push((
        "narrow".into(),
        cuda_source(integrate::narrow::Narrow::<f64, f32, WgpuRuntime>::new(
            st,
            c(),
            wide,
            narrow,
        )),
    ));
    let (st, mut l) = launcher();
    let (x, x32, xn, vn, v, kind) = (
        array::<f64>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<f64>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    let axes = integrate::Axes::<f64>::register(
        integrate::AxesLaunch::new(
            gpu.named("position"),
            gpu.named("position"),
            gpu.named("kind"),
        ),
        &mut l,
    );
    out.push((
        format!("advance_positions_{dim}d"),
        cuda_source(integrate::advance_positions::AdvancePositions::<
            f64,
            f32,
            WgpuRuntime,
        >::new(
            st, c(), x, x32, xn, vn, v, kind, axes, (), dim
        )),
    ));
    let (st, mut l) = launcher();
    let shifted =
        shifting::Shifted::<f64, f32>::register(shifting::Shifted::<f64, f32>::bind(gpu), &mut l);
    let axes = integrate::Axes::<f64>::register(
        integrate::AxesLaunch::new(
            gpu.named("position"),
            gpu.named("position"),
            gpu.named("kind"),
        ),
        &mut l,
    );
    out.push((
        format!("apply_shift_{dim}d"),
        cuda_source(
            shifting::apply_shift::ApplyShift::<f64, f32, WgpuRuntime>::new(
                st,
                c(),
                shifted,
                axes,
                (),
                dim,
            ),
        ),
    ));
    let (st, mut l) = launcher();
    let (x, kind, old_cell, grid, lo, hi, new_cell, moved) = (
        array::<f32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        array::<f32>(gpu, &mut l),
        array::<f32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("assign_cells_{dim}d"),
        cuda_source(sort::assign_cells::AssignCells::<f32, WgpuRuntime>::new(
            st,
            c(),
            x,
            kind,
            old_cell,
            grid,
            lo,
            hi,
            new_cell,
            moved,
            dim,
        )),
    ));
    let moving = |l: &mut L| {
        sort::Moving::register(
            sort::MovingLaunch::new(gpu.named("kind"), gpu.named("id")),
            l,
        )
    };
    let (st, mut l) = launcher();
    let (m, x, grid, counts) = (
        moving(&mut l),
        array::<f32>(gpu, &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("count_cells_{dim}d"),
        cuda_source(sort::count_cells::CountCells::<f32, WgpuRuntime>::new(
            st,
            c(),
            m,
            x,
            grid,
            counts,
            dim,
        )),
    ));
    let (st, mut l) = launcher();
    let (m, x, grid, start, source) = (
        moving(&mut l),
        array::<f32>(gpu, &mut l),
        Grid::<f32>::register(gpu.cells(), &mut l),
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("destinations_{dim}d"),
        cuda_source(sort::destinations::Destinations::<f32, WgpuRuntime>::new(
            st,
            c(),
            m,
            x,
            grid,
            start,
            source,
            dim,
        )),
    ));
    out
}

/// Any device array of element type `T` (only the type shapes the kernel).
fn array<T: CubePrimitive>(gpu: &Gpu<WgpuRuntime>, l: &mut L) -> ArrayCompilationArg {
    let name = match std::any::type_name::<T>() {
        "f64" => "position",
        "f32" => "density",
        _ => "kind",
    };
    Array::<T>::register(gpu.named(name), l)
}

/// The kernels generic over their element type, for `T`: the sort's gather (1 to 3
/// components), the copy of state n, and the minimum with its key.
fn typed_sources<T: Numeric + CubeElement>(
    gpu: &Gpu<WgpuRuntime>,
    tag: &str,
) -> Vec<(String, String)> {
    let c = || gpu.client().clone();
    let mut out = Vec::new();
    for comps in [1u32, 2, 3] {
        let (st, mut l) = launcher();
        let (input, source, output) = (
            array::<T>(gpu, &mut l),
            array::<u32>(gpu, &mut l),
            array::<T>(gpu, &mut l),
        );
        out.push((
            format!("gather_{tag}_{comps}"),
            cuda_source(sort::gather::Gather::<T, WgpuRuntime>::new(
                st,
                c(),
                input,
                source,
                output,
                comps,
            )),
        ));
    }
    let (st, mut l) = launcher();
    let (from, to) = (array::<T>(gpu, &mut l), array::<T>(gpu, &mut l));
    out.push((
        format!("copy_{tag}"),
        cuda_source(integrate::copy::Copy::<T, WgpuRuntime>::new(
            st,
            c(),
            from,
            to,
        )),
    ));
    let (st, mut l) = launcher();
    let (values, keys, out_v, out_k) = (
        array::<T>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        array::<T>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        format!("min_stage_{tag}"),
        cuda_source(reduce::min_stage::MinStage::<T, WgpuRuntime>::new(
            st,
            c(),
            values,
            keys,
            (),
            (),
            (),
            out_v,
            out_k,
        )),
    ));
    out
}

/// The kernels whose shape does not depend on the dimension.
fn shared_sources(gpu: &Gpu<WgpuRuntime>) -> Vec<(String, String)> {
    let c = || gpu.client().clone();
    let mut out = Vec::new();
    let (st, mut l) = launcher();
    let (counts, sums) = (array::<u32>(gpu, &mut l), array::<u32>(gpu, &mut l));
    out.push((
        "chunk_sums".into(),
        cuda_source(sort::chunk_sums::ChunkSums::<WgpuRuntime>::new(
            st,
            c(),
            counts,
            (),
            sums,
        )),
    ));
    let (st, mut l) = launcher();
    let sums = array::<u32>(gpu, &mut l);
    out.push((
        "scan_chunk_sums".into(),
        cuda_source(sort::scan_chunk_sums::ScanChunkSums::<WgpuRuntime>::new(
            st,
            c(),
            sums,
        )),
    ));
    let (st, mut l) = launcher();
    let (counts, offsets, starts) = (
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
        array::<u32>(gpu, &mut l),
    );
    out.push((
        "chunk_starts".into(),
        cuda_source(sort::chunk_starts::ChunkStarts::<WgpuRuntime>::new(
            st,
            c(),
            counts,
            offsets,
            (),
            starts,
        )),
    ));
    out.extend(typed_sources::<f64>(gpu, "f64"));
    out.extend(typed_sources::<f32>(gpu, "f32"));
    out.extend(typed_sources::<u32>(gpu, "u32"));
    for follows_rest in [false, true] {
        let suffix = if follows_rest { "_rest" } else { "" };
        let (st, mut l) = launcher();
        let (s, partial) = (
            reduce::Sealed::<f32, f64>::register(reduce::Sealed::<f32, f64>::bind(gpu), &mut l),
            array::<f64>(gpu, &mut l),
        );
        out.push((
            format!("sealed_stage{suffix}"),
            cuda_source(
                reduce::sealed_stage::SealedStage::<f32, f64, WgpuRuntime>::new(
                    st,
                    c(),
                    s,
                    (),
                    partial,
                    follows_rest,
                ),
            ),
        ));
        let (st, mut l) = launcher();
        let (rho, rho32, cs, kind, sums) = (
            array::<f64>(gpu, &mut l),
            array::<f32>(gpu, &mut l),
            array::<f32>(gpu, &mut l),
            array::<u32>(gpu, &mut l),
            array::<f64>(gpu, &mut l),
        );
        out.push((
            format!("seal{suffix}"),
            cuda_source(integrate::seal::Seal::<f64, f32, WgpuRuntime>::new(
                st,
                c(),
                rho,
                rho32,
                cs,
                kind,
                sums,
                (),
                (),
                follows_rest,
            )),
        ));
    }
    // The column sums as launched: the diagnostics' (f64), a sealed box's volume,
    // compliance and rest volume (f64), two fluids' shares (f64) and the kernel moment's
    // (f32, 2).
    for comps in [
        reduce::SUMMARY_ROWS,
        reduce::SEALED_COLUMNS,
        2 * reduce::SHARE_ROWS,
    ] {
        out.push((
            format!("sum_stage_f64_{comps}"),
            sum_stage_source::<f64>(gpu, comps),
        ));
    }
    out.push(("sum_stage_f32".into(), sum_stage_source::<f32>(gpu, 2)));
    out
}

fn sum_stage_source<P: Float + CubeElement>(gpu: &Gpu<WgpuRuntime>, comps: u32) -> String {
    let (st, mut l) = launcher();
    let (input, output) = (array::<P>(gpu, &mut l), array::<P>(gpu, &mut l));
    cuda_source(reduce::sum_stage::SumStage::<P, WgpuRuntime>::new(
        st,
        gpu.client().clone(),
        input,
        (),
        output,
        comps,
    ))
}

#[test]
fn nvrtc_compiles_the_physics_pass_kernels() {
    let gpu2 = backend::<2>("dam_break_2d");
    let gpu3 = backend::<3>("hydrostatic_3d");
    compiles("eos", &eos_source(&gpu2));
    for (gpu, dim) in [(&gpu2, 2), (&gpu3, 3)] {
        compiles(&format!("wall_{dim}d"), &wall_source(gpu, dim));
        for several in [false, true] {
            for thermal in [false, true] {
                let name = format!(
                    "force_{dim}d_{}{}",
                    if several {
                        "several_rest_densities"
                    } else {
                        "one_rest_density"
                    },
                    if thermal { "_thermal" } else { "" }
                );
                compiles(&name, &force_source(gpu, several, thermal, dim));
            }
        }
    }
}

#[test]
fn nvrtc_compiles_the_sort_integrator_check_and_reduction_kernels() {
    let gpu2 = backend::<2>("dam_break_2d");
    let gpu3 = backend::<3>("hydrostatic_3d");
    let mut all = shared_sources(&gpu2);
    all.extend(other_sources(&gpu2, 2));
    all.extend(other_sources(&gpu3, 3));
    for (name, source) in &all {
        compiles(name, source);
    }
    eprintln!("{} kernel instantiations", all.len());
}

#[test]
fn nvrtc_reports_a_broken_kernel_with_its_log() {
    let gpu = backend::<2>("dam_break_2d");
    let broken = eos_source(&gpu).replacen("const bool l_1 =", "const bool l_1 = undeclared +", 1);
    let log = nvrtc(&broken, "sm_90a").expect_err("a broken kernel compiles");
    assert!(log.contains("undeclared"), "{log}");
}
