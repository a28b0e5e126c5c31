//! # skylum-render: pixels and plots for skylum
//!
//! Colour scales, image files and charts over the fields that the `skylum` crate computes.
//! A picture never recomputes science: it draws a [`skylum::field::SkyField`].
