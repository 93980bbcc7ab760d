//! projdyn-input: what every projdyn tool does with its files before and
//! after the work. Robot files (projdyn-codegen), scenarios
//! (projdyn-scenario) and measured samples (projdyn-ident) are all read
//! through here, so each is bounded in size and nesting, and every problem
//! names the file, the line and column and the field in one form.
//!
//! | module | what |
//! |---|---|
//! | [`location`] | where a problem sits: file, line:col, joint, element, field |
//! | [`error`] | a located problem with a file that is not a robot file |
//! | [`source`] | bounded reading; YAML with its nesting checked first |
//! | [`expr`] | number expressions (`pi/2`, `l1 + 0.01`) |
//! | [`scalar`] | a number field as written: a number or an expression |
//! | [`number`] | numbers as messages show them (no 300-digit decimals) |
//! | [`table`] | CSV tables of samples, columns by name |
//! | [`signal`] | derivatives of sampled signals |
//! | [`atomic`] | outputs that appear whole or not at all |

pub mod atomic;
pub mod error;
pub mod expr;
pub mod location;
pub mod number;
pub mod scalar;
#[cfg(test)]
mod scratch;
pub mod signal;
pub mod source;
pub mod table;

pub use atomic::{write_atomically, AtomicFile};
pub use error::{Error, ErrorKind};
pub use location::{one_line, shortened, Location};
pub use scalar::Scalar;
pub use table::Table;
