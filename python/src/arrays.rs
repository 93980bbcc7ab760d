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

use numpy::ndarray::ArrayView2;
use numpy::{
    AllowTypeChange, PyArray1, PyArrayLikeDyn, PyArrayMethods, PyUntypedArrayMethods, ToPyArray,
};
use projdyn_jit::Part;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::borrow::Cow;

/// An argument as the functions take it: any array-like numpy converts to float64.
pub(crate) type ArrayIn<'py> = PyArrayLikeDyn<'py, f64, AllowTypeChange>;

/// A state argument as Python gave it: read by [`one_state`] when it is
/// the common case, else by numpy ([`read`]).
pub(crate) type StateIn<'py> = Bound<'py, PyAny>;

/// One state given the way a control loop gives it, every argument a
/// float64 array `(dof,)` in one block of memory with finite entries: the
/// arguments' entries one after another, copied out without numpy's
/// borrow bookkeeping (which costs more than the function called, about
/// 0.2 us an argument); `None` for anything else (a batch, a list, another
/// dtype, a strided view, a non-finite entry), which [`read`] and
/// [`states`] take, with their errors.
pub(crate) fn one_state(dof: usize, given: &[(&str, &StateIn<'_>)]) -> Option<Vec<f64>> {
    let mut entries = Vec::with_capacity(dof * given.len());
    for (_, object) in given {
        let array = object.cast::<PyArray1<f64>>().ok()?;
        if array.len() != dof {
            return None;
        }
        entries.extend(array.to_vec().ok()?);
    }
    (dof > 0 && entries.iter().all(|v| v.is_finite())).then_some(entries)
}

/// `f` of the arguments `given` (name, object) read as [`States`]: one
/// state as a control loop gives it by [`one_state`], anything else by
/// numpy ([`read`], then [`states`] with its errors).
pub(crate) fn with_states<'py, R>(
    dof: usize,
    given: &[(&'static str, &StateIn<'py>)],
    f: impl FnOnce(&States<'_>) -> PyResult<R>,
) -> PyResult<R> {
    if let Some(entries) = one_state(dof, given) {
        return f(&States::one(&entries, dof));
    }
    let read = read(given)?;
    f(&states(dof, &read)?)
}

/// Each argument as numpy reads it into float64; an error keeps numpy's
/// type (TypeError, ValueError) and names the argument.
pub(crate) fn read<'py>(
    given: &[(&'static str, &StateIn<'py>)],
) -> PyResult<Vec<(&'static str, ArrayIn<'py>)>> {
    given
        .iter()
        .map(|(name, object)| {
            object
                .extract::<ArrayIn<'py>>()
                .map(|array| (*name, array))
                .map_err(|e| {
                    let py = object.py();
                    PyErr::from_type(e.get_type(py), format!("{name}: {}", e.value(py)))
                })
        })
        .collect()
}

/// The arguments of one call, checked: finite, of the robot's joint count,
/// all one state or all the same batch.
pub(crate) struct States<'a> {
    /// `Some(k)` for a batch of k states, `None` for one state.
    pub(crate) batch: Option<usize>,
    /// Per argument: the states' entries, state after state (the array's
    /// own memory when it is C-ordered, else a copy).
    pub(crate) arguments: Vec<Cow<'a, [f64]>>,
}

impl<'a> States<'a> {
    /// The number of states: k, or 1.
    pub(crate) fn count(&self) -> usize {
        self.batch.unwrap_or(1)
    }

    /// One state, its arguments' entries one after another (`one_state`'s).
    pub(crate) fn one(entries: &'a [f64], dof: usize) -> Self {
        States {
            batch: None,
            arguments: entries.chunks(dof.max(1)).map(Cow::Borrowed).collect(),
        }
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
pub(crate) fn states<'a>(dof: usize, given: &'a [(&str, ArrayIn<'_>)]) -> PyResult<States<'a>> {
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

/// Part `part` of one state's result from its `entries` (row by row),
/// copied into an array of numpy's own of the part's shape: one numpy
/// call, fewer objects than handing the memory over, no reshape.
///
/// # Errors
/// `ValueError` if `entries` is not the part's length (not expected).
pub(crate) fn one_part<'py>(
    py: Python<'py>,
    part: &Part,
    entries: &[f64],
) -> PyResult<Bound<'py, PyAny>> {
    if part.vector {
        return Ok(PyArray1::from_slice(py, entries).into_any());
    }
    let matrix = ArrayView2::from_shape((part.rows, part.cols), entries).map_err(|e| {
        PyValueError::new_err(format!("a result of shape {:?}: {e}", part_shape(part)))
    })?;
    Ok(matrix.to_pyarray(py).into_any())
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
        // A batch's entries are handed over without a copy.
        let Some(k) = batch else {
            arrays.push(one_part(py, part, &entries)?);
            continue;
        };
        let mut shape = part_shape(part);
        shape.insert(0, k);
        arrays.push(PyArray1::from_vec(py, entries).reshape(shape)?.into_any());
    }
    single_or_tuple(py, arrays)
}

/// A function's result parts as Python gets them: one array alone, several
/// as a tuple in the function's order.
///
/// # Errors
/// Python's, if the tuple cannot be made (not expected).
pub(crate) fn single_or_tuple<'py>(
    py: Python<'py>,
    mut parts: Vec<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    match parts.len() {
        1 => Ok(parts.remove(0)),
        _ => Ok(PyTuple::new(py, parts)?.into_any()),
    }
}
