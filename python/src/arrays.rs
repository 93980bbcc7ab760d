//! numpy in and out: each argument one state `(dof,)` or a batch `(k, dof)`
//! (anything numpy turns into float64), checked before any call; each
//! result part shaped as the function's `Part` says, a batch stacked on a
//! leading axis.
//!
//! ```text
//! in    q (dof,)      -> one state        every argument alike: all one
//!       q (k, dof)    -> k states         state, or all the same k states
//! out   vector part   (n,)    | (k, n)
//!       matrix part   (r, c)  | (k, r, c)     C order (row by row)
//!       several parts a tuple of those, in the function's order
//! ```

use numpy::{AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods};
use projdyn_jit::Part;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::borrow::Cow;

/// An argument as the functions take it: any array-like numpy converts to float64.
pub(crate) type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// The arguments of one call, checked: finite, of the robot's joint count,
/// all one state or all the same batch.
pub(crate) struct States<'a> {
    /// `Some(k)` for a batch of k states, `None` for one state.
    pub(crate) batch: Option<usize>,
    /// Per argument: the states' entries, state after state (the array's
    /// own memory when it is C-ordered, else a copy).
    pub(crate) arguments: Vec<Cow<'a, [f64]>>,
}

impl States<'_> {
    /// The number of states: k, or 1.
    pub(crate) fn count(&self) -> usize {
        self.batch.unwrap_or(1)
    }
}

/// A shape as numpy prints it: `(7,)`, `(5, 7)`.
pub(crate) fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => {
            let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", dims.join(", "))
        }
    }
}

/// The arguments `given` (name, array) for a robot of `dof` joints.
///
/// # Errors
/// `ValueError` naming the argument: a shape other than `(dof,)` or
/// `(k, dof)`, a batch size other than the first argument's, or an entry
/// that is not finite (named by its index).
pub(crate) fn states<'a>(dof: usize, given: &[(&str, &'a ArrayIn<'_>)]) -> PyResult<States<'a>> {
    let mut first: Option<(&str, Vec<usize>, Option<usize>)> = None;
    let mut arguments = Vec::with_capacity(given.len());
    for (name, array) in given {
        let view = array.as_array();
        let shape = view.shape().to_vec();
        let batch = match shape[..] {
            [n] if n == dof => None,
            [k, n] if n == dof => Some(k),
            _ => {
                return Err(PyValueError::new_err(format!(
                "{name} has shape {}; expected ({dof},) for one state or (k, {dof}) for k states",
                shape_text(&shape)
            )))
            }
        };
        match &first {
            None => first = Some((name, shape.clone(), batch)),
            Some((other, other_shape, other_batch)) if *other_batch != batch => {
                return Err(PyValueError::new_err(format!(
                    "{name} has shape {} but {other} has {}; give every argument as one state ({dof},) or all as the same (k, {dof})",
                    shape_text(&shape),
                    shape_text(other_shape)
                )))
            }
            Some(_) => {}
        }
        // A C-ordered array is read in place; any other layout is copied in C order.
        // (`as_slice` also takes a Fortran-ordered array, in its memory order.)
        let entries: Cow<'a, [f64]> = match array.as_slice() {
            Ok(contiguous) if array.is_c_contiguous() => Cow::Borrowed(contiguous),
            _ => Cow::Owned(view.iter().copied().collect()),
        };
        if let Some(i) = entries.iter().position(|v| !v.is_finite()) {
            let at = match batch {
                Some(_) => format!("{name}[{}, {}]", i / dof, i % dof),
                None => format!("{name}[{i}]"),
            };
            return Err(PyValueError::new_err(format!(
                "{at} is {}; every entry must be finite",
                entries[i]
            )));
        }
        arguments.push(entries);
    }
    Ok(States {
        batch: first.and_then(|(_, _, batch)| batch),
        arguments,
    })
}

/// A part's shape for one state: `(n,)` for a vector, `(r, c)` else.
fn part_shape(part: &Part) -> Vec<usize> {
    if part.vector {
        vec![part.rows]
    } else {
        vec![part.rows, part.cols]
    }
}

/// The result of a call: `values[p]` holds part `p` of every state, row by
/// row, state after state.
///
/// # Errors
/// numpy's, if it cannot shape an array (not expected: the lengths are the parts').
pub(crate) fn results<'py>(
    py: Python<'py>,
    parts: &[Part],
    batch: Option<usize>,
    values: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut arrays = Vec::with_capacity(parts.len());
    for (part, entries) in parts.iter().zip(values) {
        // A batch's entries are handed over without a copy; one state's are
        // copied into numpy's own memory (fewer objects than a hand-over),
        // and a vector is that flat array itself, without a reshape.
        let flat = match batch {
            Some(_) => PyArray1::from_vec(py, entries),
            None => PyArray1::from_slice(py, &entries),
        };
        if part.vector && batch.is_none() {
            arrays.push(flat.into_any());
            continue;
        }
        let mut shape = part_shape(part);
        if let Some(k) = batch {
            shape.insert(0, k);
        }
        arrays.push(flat.reshape(shape)?.into_any());
    }
    match arrays.len() {
        1 => Ok(arrays.remove(0)),
        _ => Ok(PyTuple::new(py, arrays)?.into_any()),
    }
}
