//! Small dense linear algebra on static sizes: a rank-revealing SVD, the
//! pseudo-inverse and the projectors built from it. Nothing here allocates.

mod svd;

pub use svd::{Svd, Tolerance};
