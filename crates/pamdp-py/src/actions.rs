//! Actions from Python: the one place that reads the action layouts of both kinds of
//! environment, Gymnasium's and this package's, with errors that say what is wrong.
//!
//! One environment takes a pair `(index, params)`: `params` is the chosen action's parameter
//! vector, or (the `Tuple` space's layout) one vector per action of which the chosen one is read.
//! A vector environment takes `(indices, params)` — `params` one `(n, d_a)` array per action (the
//! batched `Tuple` layout) or one `(n, max_d)` array — or `n` pairs `(index, params)` (the
//! batched `OneOf` layout).

use numpy::ndarray::{Array2, ArrayView1};
use numpy::{AllowTypeChange, PyArrayDescrMethods, PyArrayLikeDyn, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyList, PyTuple};

use pamdp_core::{ParamAction, ParamActionSpace, unknown_action};

/// A short description of a Python value for error messages: its type and (cut) repr.
fn describe(value: &Bound<'_, PyAny>) -> String {
    let type_name = value.get_type().name().map_or_else(|_| "?".to_owned(), |n| n.to_string());
    let text = value.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string());
    let text = if text.chars().count() <= 60 { text } else { text.chars().take(57).collect::<String>() + "..." };
    format!("{type_name} {text}")
}

/// A shape as Python writes it: `()`, `(2,)`, `(2, 1)`.
pub fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!("({})", shape.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")),
    }
}

/// The items of a Python tuple or list, if `value` is one.
fn sequence<'py>(value: &Bound<'py, PyAny>) -> Option<Vec<Bound<'py, PyAny>>> {
    if let Ok(tuple) = value.cast::<PyTuple>() {
        return Some(tuple.iter().collect());
    }
    value.cast::<PyList>().ok().map(|list| list.iter().collect())
}

/// numpy's `ndim` of `value` without calling into numpy: an array's; for a tuple or list, one
/// more than its first item's; 0 for anything else.
fn ndim(value: &Bound<'_, PyAny>) -> usize {
    match value.cast::<PyUntypedArray>() {
        Ok(array) => array.ndim(),
        Err(_) => sequence(value).map_or(0, |items| 1 + items.first().map_or(0, ndim)),
    }
}

/// An integer action index (a Python or numpy integer, or a 0-d integer array; not a bool).
fn index(value: &Bound<'_, PyAny>, what: &str) -> PyResult<i64> {
    let is_bool =
        value.is_instance_of::<PyBool>() || value.get_type().name().is_ok_and(|n| n == "bool" || n == "bool_");
    match value.extract::<i64>() {
        Ok(index) if !is_bool => Ok(index),
        _ => Err(PyTypeError::new_err(format!("{what} must be an integer, got {}", describe(value)))),
    }
}

/// `index` as one of `count` actions, or the core's message for an unknown index.
fn checked(index: i64, count: usize, copy: Option<usize>) -> PyResult<usize> {
    usize::try_from(index).ok().filter(|&a| a < count).ok_or_else(|| {
        let message = unknown_action(&index, count);
        PyValueError::new_err(match copy {
            Some(copy) => format!("environment {copy}: {message}"),
            None => message,
        })
    })
}

/// A float64 vector of length `dim` (the parameters of action `a`) from any array-like.
fn vector(value: &Bound<'_, PyAny>, a: usize, dim: usize, out: &mut Vec<f64>) -> PyResult<()> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = value.extract().map_err(|_| {
        PyTypeError::new_err(format!("the parameters of action {a} must be numbers, got {}", describe(value)))
    })?;
    let view = array.as_array();
    if view.shape() != [dim] {
        return Err(PyValueError::new_err(format!(
            "action {a} takes a parameter vector of shape ({dim},), got shape {}",
            shape_text(view.shape())
        )));
    }
    out.clear();
    out.extend(view.iter().copied());
    Ok(())
}

/// Reads the pair `(index, params)` for an environment with the action space `space` into
/// `action` (its buffer reused). Whether the values are finite is the environment's to check.
pub fn read_action(value: &Bound<'_, PyAny>, space: &ParamActionSpace, action: &mut ParamAction) -> PyResult<()> {
    let pair = sequence(value).filter(|items| items.len() == 2).ok_or_else(|| {
        PyTypeError::new_err(format!("an action is a pair (index, parameters), got {}", describe(value)))
    })?;
    let a = checked(index(&pair[0], "the action index")?, space.num_actions(), None)?;
    let per_action =
        sequence(&pair[1]).filter(|items| items.len() == space.num_actions() && items.iter().all(|p| ndim(p) >= 1));
    let params = per_action.as_ref().map_or(&pair[1], |items| &items[a]);
    action.index = a;
    vector(params, a, space.actions()[a].params.dim(), &mut action.params)
}

/// A vector environment's actions, read: one index per copy and the parameter arrays.
pub struct BatchActions {
    /// One action index per copy.
    pub indices: Vec<i64>,
    /// One `(n, d_a)` array per action, or one `(n, max_d)` array.
    pub params: Vec<Array2<f64>>,
}

/// Whether `value` is the batched `OneOf` layout: `n` pairs `(index, params)`.
fn is_pair_sequence(value: &Bound<'_, PyAny>, n: usize) -> bool {
    let Some(items) = sequence(value).filter(|items| items.len() == n) else { return false };
    let Some(first) = items.first().and_then(sequence) else { return false };
    first.len() == 2 && ndim(&first[0]) == 0 && ndim(&first[1]) == 1
}

/// Reads the actions of `n` copies of an environment with the action space `space`.
pub fn read_batch(value: &Bound<'_, PyAny>, n: usize, space: &ParamActionSpace) -> PyResult<BatchActions> {
    if is_pair_sequence(value, n) {
        return read_pairs(value, n, space);
    }
    let pair = sequence(value).filter(|items| items.len() == 2).ok_or_else(|| {
        PyTypeError::new_err(format!(
            "actions must be (indices, params) or {n} (index, params) pairs, got {}",
            describe(value)
        ))
    })?;
    let indices: PyArrayLikeDyn<'_, f64, AllowTypeChange> = pair[0].extract()?;
    let kind = pair[0].cast::<PyUntypedArray>().map(|a| a.dtype().kind()).ok();
    let all_integral = indices.as_array().iter().all(|v| v.fract() == 0.0);
    if kind.is_some_and(|k| k != b'i' && k != b'u') || !all_integral {
        return Err(PyTypeError::new_err("the action indices must be integers"));
    }
    let indices: Vec<i64> = indices.as_array().iter().map(|&v| v as i64).collect();
    let per_action =
        sequence(&pair[1]).filter(|items| items.len() == space.num_actions() && items.iter().all(|p| ndim(p) == 2));
    let params = match per_action {
        Some(items) => items
            .iter()
            .enumerate()
            .map(|(a, item)| {
                matrix(item, &|shape| {
                    format!("the parameters of action {a} must be 2-D, got shape {}", shape_text(shape))
                })
            })
            .collect::<PyResult<_>>()?,
        None => vec![matrix(&pair[1], &|shape| {
            format!(
                "the parameters must be one ({n}, d_a) array per action or one ({n}, {}) array, got an array of shape {}",
                space.max_param_dim(),
                shape_text(shape)
            )
        })?],
    };
    Ok(BatchActions { indices, params })
}

/// `value` as a 2-D float64 array; `bad_shape` words the error for another shape.
fn matrix(value: &Bound<'_, PyAny>, bad_shape: &dyn Fn(&[usize]) -> String) -> PyResult<Array2<f64>> {
    let array: PyArrayLikeDyn<'_, f64, AllowTypeChange> = value.extract()?;
    let view = array.as_array();
    match *view.shape() {
        [rows, cols] => Ok(Array2::from_shape_fn((rows, cols), |(i, j)| view[[i, j]])),
        ref shape => Err(PyValueError::new_err(bad_shape(shape))),
    }
}

fn read_pairs(value: &Bound<'_, PyAny>, n: usize, space: &ParamActionSpace) -> PyResult<BatchActions> {
    let mut indices = vec![0i64; n];
    let mut params = Array2::zeros((n, space.max_param_dim()));
    let mut buffer = Vec::new();
    for (i, pair) in sequence(value).unwrap_or_default().iter().enumerate() {
        let pair = sequence(pair).filter(|p| p.len() == 2).ok_or_else(|| {
            PyTypeError::new_err(format!(
                "environment {i}: an action is a pair (index, parameters), got {}",
                describe(pair)
            ))
        })?;
        let raw = index(&pair[0], &format!("environment {i}: the action index"))?;
        indices[i] = raw;
        let Ok(a) = checked(raw, space.num_actions(), Some(i)) else { continue };
        vector(&pair[1], a, space.actions()[a].params.dim(), &mut buffer).map_err(|e| {
            PyErr::from_type(e.get_type(value.py()), format!("environment {i}: {}", e.value(value.py())))
        })?;
        params.row_mut(i).iter_mut().zip(ArrayView1::from(&buffer)).for_each(|(p, v)| *p = *v);
    }
    Ok(BatchActions { indices, params: vec![params] })
}
