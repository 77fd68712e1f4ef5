//! Kernel buffers bound by name. A kernel's buffer struct is declared with [`bound!`]: each
//! field names the device array it binds (a particle field by its registry name, the f32
//! copy of the positions as `position32`, or a per-fluid constant table), and the macro
//! writes the `CubeLaunch` struct, the list of names and the binder, so that no launch
//! lists its arrays by position.

use cubecl::prelude::*;

/// A source of device arrays by name (the GPU backend).
pub trait Named<R: Runtime> {
    fn named(&self, name: &str) -> ArrayArg<R>;
}

/// Declares a kernel buffer struct bound by name:
/// `bound! { pub struct State<F> => StateLaunch { v: F = "velocity", kind: u32 = "kind" } }`
/// gives `State<F>` (the kernel argument), `State::<F>::NAMES` and `State::<F>::bind(gpu)`.
/// `F` binds f32 arrays; a struct `<P, F>` or `<P>` binds f64 arrays (the positions) as `P`.
#[macro_export]
macro_rules! bound {
    ($(#[$meta:meta])* pub struct $name:ident<$($g:ident),+> => $launch:ident {
        $($(#[$fmeta:meta])* $field:ident : $ty:ty = $key:literal),* $(,)?
    }) => {
        $(#[$meta])*
        #[derive(CubeLaunch, CubeType)]
        pub struct $name<$($g: Float),+> {
            $($(#[$fmeta])* pub $field: Array<$ty>),*
        }

        impl<$($g: Float),+> $name<$($g),+> {
            /// The names of the arrays it binds, in field order.
            pub const NAMES: &'static [&'static str] = &[$($key),*];

            pub fn bind<R: Runtime>(
                source: &impl $crate::bind::Named<R>,
            ) -> $launch<$($crate::bound_element!($g)),+, R> {
                $launch::new($(source.named($key)),*)
            }
        }
    };
}

/// The element type a [`bound!`] parameter binds: `F` f32, `P` f64.
#[doc(hidden)]
#[macro_export]
macro_rules! bound_element {
    (F) => {
        f32
    };
    (P) => {
        f64
    };
}
