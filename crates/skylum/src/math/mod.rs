//! Vector-friendly maths below the models: branch-free elementary functions ([`fastmath`]) and
//! the run-time choice of vector unit ([`simd`]). Models' bulk kernels, the field's driver and
//! the sky matrix use them; they use nothing of those.

pub(crate) mod fastmath;
pub(crate) mod simd;
