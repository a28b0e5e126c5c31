//! The widest vector unit of this CPU, detected at run time (the standard library caches the answer): the one SIMD dispatch of the
//! bulk kernels (the field's row loops, the physical sky's rows, the sky matrix's Perez nodes),
//! so the crate itself stays portable.

/// The widest vector unit available.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Level {
    /// AVX-512F (with FMA): 8 lanes of f64.
    Avx512,
    /// AVX2 with FMA: 4 lanes.
    Avx2,
    /// What the target guarantees (SSE2 on x86_64: 2 lanes).
    Baseline,
}

/// The level of this CPU (the wide levels with FMA, which their tasks are compiled with).
pub(crate) fn level() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        let fma = std::arch::is_x86_feature_detected!("fma");
        if std::arch::is_x86_feature_detected!("avx512f") && fma {
            return Level::Avx512;
        }
        if std::arch::is_x86_feature_detected!("avx2") && fma {
            return Level::Avx2;
        }
    }
    Level::Baseline
}
