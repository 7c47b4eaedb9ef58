//! Runtime AVX2 dispatch for the DEM's hot chunk kernels.
//!
//! The kernels are plain Rust (`#[inline(always)]` bodies). Compiled once more with AVX2 enabled,
//! the three-operand instructions save register copies; FMA stays off, so both builds give the
//! same bits and a run does not depend on the CPU that runs it.

/// Defines the method `$name`, which calls the `#[inline(always)]` body `$body` compiled with
/// AVX2 (as the method `$avx2`) when the CPU has it, and the baseline `$body` otherwise.
macro_rules! avx2_dispatch {
    (
        $(#[$attr:meta])*
        fn $name:ident / $avx2:ident => $body:ident(&self $(, $arg:ident: $ty:ty)* $(,)?) -> $ret:ty;
    ) => {
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        #[inline(never)]
        fn $name(&self $(, $arg: $ty)*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2 (checked just above).
                return unsafe { self.$avx2($($arg),*) };
            }
            self.$body($($arg),*)
        }

        #[cfg(target_arch = "x86_64")]
        #[allow(clippy::too_many_arguments)]
        #[target_feature(enable = "avx2")]
        unsafe fn $avx2(&self $(, $arg: $ty)*) -> $ret {
            self.$body($($arg),*)
        }
    };
}
