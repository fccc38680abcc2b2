//! Actions from Python: the one place that reads the action layouts of both kinds of
//! environment, Gymnasium's and this package's, with errors that say what is wrong.
//!
//! One environment takes a pair `(index, params)`: `params` is the chosen action's parameter
//! vector, or (the `Tuple` space's layout) one vector per action of which the chosen one is read.
//! A vector environment takes `(indices, params)` — `params` one `(n, d_a)` array per action (the
//! batched `Tuple` layout) or one `(n, max_d)` array — or `n` pairs `(index, params)` (the
//! batched `OneOf` layout).

use numpy::ndarray::{Array2, ArrayView1};
use numpy::{AllowTypeChange, PyArrayDescrMethods, PyArrayDyn, PyArrayLikeDyn, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyOverflowError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyComplex, PyInt, PyList, PyTuple};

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

/// A Python tuple or list, read in place (no copy of its items).
enum Sequence<'py> {
    Tuple(Bound<'py, PyTuple>),
    List(Bound<'py, PyList>),
}

impl<'py> Sequence<'py> {
    /// `value` as a sequence, if it is a tuple or a list.
    fn of(value: &Bound<'py, PyAny>) -> Option<Self> {
        if let Ok(tuple) = value.cast::<PyTuple>() {
            return Some(Self::Tuple(tuple.clone()));
        }
        value.cast::<PyList>().ok().map(|list| Self::List(list.clone()))
    }

    /// `value` as a sequence of `len` items.
    fn of_len(value: &Bound<'py, PyAny>, len: usize) -> Option<Self> {
        Self::of(value).filter(|items| items.len() == len)
    }

    fn len(&self) -> usize {
        match self {
            Self::Tuple(t) => t.len(),
            Self::List(l) => l.len(),
        }
    }

    /// Item `i` (`i < len()`).
    fn get(&self, i: usize) -> PyResult<Bound<'py, PyAny>> {
        match self {
            Self::Tuple(t) => t.get_item(i),
            Self::List(l) => l.get_item(i),
        }
    }
}

/// numpy's `ndim` of `value` without calling into numpy: an array's; for a tuple or list, one
/// more than its first item's; 0 for anything else.
fn ndim(value: &Bound<'_, PyAny>) -> usize {
    match value.cast::<PyUntypedArray>() {
        Ok(array) => array.ndim(),
        Err(_) => Sequence::of(value).map_or(0, |items| 1 + items.get(0).map_or(0, |first| ndim(&first))),
    }
}

/// An integer action index (a Python or numpy integer, or a 0-d integer array; not a bool) of
/// an action space with `count` actions. An integer beyond 64 bits is an unknown action
/// (`ValueError`), as any other index out of range.
fn index(value: &Bound<'_, PyAny>, what: &str, count: usize) -> PyResult<i64> {
    let too_large = |err: &PyErr| {
        err.is_instance_of::<PyOverflowError>(value.py()).then(|| {
            let text = value.str().map_or_else(|_| "?".to_owned(), |s| s.to_string());
            PyValueError::new_err(unknown_action(&text, count))
        })
    };
    if value.is_exact_instance_of::<PyInt>() {
        return value.extract().map_err(|err: PyErr| too_large(&err).unwrap_or(err));
    }
    let is_bool =
        value.is_instance_of::<PyBool>() || value.get_type().name().is_ok_and(|n| n == "bool" || n == "bool_");
    match value.extract::<i64>() {
        Ok(index) if !is_bool => Ok(index),
        Err(err) if !is_bool && too_large(&err).is_some() => Err(too_large(&err).unwrap_or(err)),
        _ => Err(PyTypeError::new_err(format!("{what} must be an integer, got {}", describe(value)))),
    }
}

/// `err` with `environment {copy}: ` before its message (same exception type).
fn in_copy(py: Python<'_>, copy: usize, err: PyErr) -> PyErr {
    PyErr::from_type(err.get_type(py), format!("environment {copy}: {}", err.value(py)))
}

/// The action indices of a vector environment of `count` actions: a 1-D integer array, or a
/// sequence of integers.
fn indices(value: &Bound<'_, PyAny>, count: usize) -> PyResult<Vec<i64>> {
    let py = value.py();
    if let Ok(array) = value.cast::<PyUntypedArray>() {
        let kind = array.dtype().kind();
        if kind != b'i' && kind != b'u' {
            return Err(PyTypeError::new_err(format!(
                "the action indices must be integers, got an array of dtype {}",
                array.dtype()
            )));
        }
        if array.ndim() != 1 {
            return Err(PyValueError::new_err(format!(
                "the action indices must be a 1-D array, one per environment, got shape {}",
                shape_text(array.shape())
            )));
        }
        if kind == b'u' {
            // Unsigned indices above `i64::MAX` must not wrap round to negative ones.
            let array: PyArrayLikeDyn<'_, u64, AllowTypeChange> = value.extract()?;
            return array
                .as_array()
                .iter()
                .enumerate()
                .map(|(i, &raw)| {
                    i64::try_from(raw).map_err(|_| in_copy(py, i, PyValueError::new_err(unknown_action(&raw, count))))
                })
                .collect();
        }
        let array: PyArrayLikeDyn<'_, i64, AllowTypeChange> = value.extract()?;
        return Ok(array.as_array().iter().copied().collect());
    }
    let items = Sequence::of(value)
        .ok_or_else(|| PyTypeError::new_err(format!("the action indices must be integers, got {}", describe(value))))?;
    (0..items.len()).map(|i| index(&items.get(i)?, "the action index", count).map_err(|e| in_copy(py, i, e))).collect()
}

/// Why [`real_array`] refused a value.
pub enum NotReal {
    /// An integer too large for a float64 (numpy's `OverflowError`), with numpy's message.
    TooLarge(String),
    /// Anything else: numpy's error, or a `TypeError` for complex numbers, records or dates.
    Other(PyErr),
}

impl From<PyErr> for NotReal {
    fn from(err: PyErr) -> Self {
        NotReal::Other(err)
    }
}

impl NotReal {
    /// The Python exception: a `ValueError` for a number too large, else the error itself.
    pub fn into_py(self) -> PyErr {
        match self {
            NotReal::TooLarge(message) => {
                PyValueError::new_err(format!("a number is too large for a float64: {message}"))
            }
            NotReal::Other(err) => err,
        }
    }
}

/// `value` as a float64 array, if it holds real numbers: numpy's conversion (`numpy.asarray(value,
/// float64)`), except that complex numbers (whose imaginary part numpy would drop with a mere
/// warning), structured records and dates are refused with a `TypeError`, and an integer too
/// large for a float64 is [`NotReal::TooLarge`] rather than numpy's `OverflowError`.
pub fn real_array<'py>(value: &Bound<'py, PyAny>) -> Result<PyArrayLikeDyn<'py, f64, AllowTypeChange>, NotReal> {
    if value.cast::<PyArrayDyn<f64>>().is_ok() {
        return Ok(value.extract()?);
    }
    let py = value.py();
    let discovered;
    let array = match value.cast::<PyUntypedArray>() {
        Ok(array) => array,
        Err(_) => {
            discovered = numpy::get_array_module(py)?.getattr("asarray")?.call1((value,))?;
            discovered.cast::<PyUntypedArray>().map_err(|_| PyTypeError::new_err("numpy.asarray gave no array"))?
        }
    };
    let dtype = array.dtype();
    let refused = match dtype.kind() {
        b'c' | b'V' | b'M' | b'm' => true,
        b'O' => has_complex_item(array)?,
        _ => false,
    };
    if refused {
        return Err(PyTypeError::new_err(format!("expected real numbers, got an array of dtype {dtype}")).into());
    }
    array.extract().map_err(|err: PyErr| {
        if err.is_instance_of::<PyOverflowError>(py) {
            NotReal::TooLarge(err.value(py).to_string())
        } else {
            NotReal::Other(err)
        }
    })
}

/// Whether the object array `array` holds a complex number (a Python or numpy one, or an array
/// of them), which numpy would turn into a real one by dropping its imaginary part.
fn has_complex_item(array: &Bound<'_, PyUntypedArray>) -> PyResult<bool> {
    for item in array.call_method0("ravel")?.try_iter()? {
        let item = item?;
        if item.is_instance_of::<PyComplex>() {
            return Ok(true);
        }
        if let Ok(dtype) = item.getattr("dtype")
            && dtype.getattr("kind").is_ok_and(|kind| kind.eq("c").unwrap_or(false))
        {
            return Ok(true);
        }
    }
    Ok(false)
}

/// `index` as one of `count` actions, or the core's message for an unknown index.
fn checked(index: i64, count: usize) -> PyResult<usize> {
    usize::try_from(index)
        .ok()
        .filter(|&a| a < count)
        .ok_or_else(|| PyValueError::new_err(unknown_action(&index, count)))
}

/// A float64 vector of length `dim` (the parameters of action `a`) from any array-like.
fn vector(value: &Bound<'_, PyAny>, a: usize, dim: usize, out: &mut Vec<f64>) -> PyResult<()> {
    let array = real_array(value).map_err(|err| match err {
        NotReal::TooLarge(_) => PyValueError::new_err(format!(
            "the parameters of action {a} hold a number too large for a float64: {}",
            describe(value)
        )),
        NotReal::Other(_) => {
            PyTypeError::new_err(format!("the parameters of action {a} must be numbers, got {}", describe(value)))
        }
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
    let pair = Sequence::of_len(value, 2).ok_or_else(|| {
        PyTypeError::new_err(format!("an action is a pair (index, parameters), got {}", describe(value)))
    })?;
    let a = checked(index(&pair.get(0)?, "the action index", space.num_actions())?, space.num_actions())?;
    let params = pair.get(1)?;
    let params = match Sequence::of_len(&params, space.num_actions()) {
        Some(per_action) if all_items(&per_action, |p| ndim(p) >= 1)? => per_action.get(a)?,
        _ => params,
    };
    action.index = a;
    vector(&params, a, space.actions()[a].params.dim(), &mut action.params)
}

/// A vector environment's actions, read: one index per copy and the parameter arrays.
pub struct BatchActions {
    /// One action index per copy.
    pub indices: Vec<i64>,
    /// One `(n, d_a)` array per action, or one `(n, max_d)` array.
    pub params: Vec<Array2<f64>>,
}

/// Whether every item of `items` has the property `test`.
fn all_items(items: &Sequence<'_>, test: impl Fn(&Bound<'_, PyAny>) -> bool) -> PyResult<bool> {
    for i in 0..items.len() {
        if !test(&items.get(i)?) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// Whether `value` is the batched `OneOf` layout: `n` pairs `(index, params)`.
fn is_pair_sequence(value: &Bound<'_, PyAny>, n: usize) -> PyResult<bool> {
    let Some(items) = Sequence::of_len(value, n) else { return Ok(false) };
    if n == 0 {
        return Ok(false);
    }
    let Some(first) = Sequence::of_len(&items.get(0)?, 2) else { return Ok(false) };
    Ok(ndim(&first.get(0)?) == 0 && ndim(&first.get(1)?) == 1)
}

/// Reads the actions of `n` copies of an environment with the action space `space`.
pub fn read_batch(value: &Bound<'_, PyAny>, n: usize, space: &ParamActionSpace) -> PyResult<BatchActions> {
    if is_pair_sequence(value, n)? {
        return read_pairs(value, n, space);
    }
    let pair = Sequence::of_len(value, 2).ok_or_else(|| {
        PyTypeError::new_err(format!(
            "actions must be (indices, params) or {n} (index, params) pairs, got {}",
            describe(value)
        ))
    })?;
    let indices = indices(&pair.get(0)?, space.num_actions())?;
    let params = pair.get(1)?;
    let per_action = match Sequence::of_len(&params, space.num_actions()) {
        Some(items) if all_items(&items, |p| ndim(p) == 2)? => Some(items),
        _ => None,
    };
    let params = match per_action {
        Some(items) => (0..items.len())
            .map(|a| {
                matrix(&items.get(a)?, &|shape| {
                    format!("the parameters of action {a} must be 2-D, got shape {}", shape_text(shape))
                })
            })
            .collect::<PyResult<_>>()?,
        None => vec![matrix(&params, &|shape| {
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
    let array = real_array(value).map_err(NotReal::into_py)?;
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
    let py = value.py();
    let pairs = Sequence::of_len(value, n).ok_or_else(|| PyTypeError::new_err(format!("expected {n} action pairs")))?;
    for (i, slot) in indices.iter_mut().enumerate() {
        let item = pairs.get(i)?;
        let pair = Sequence::of_len(&item, 2).ok_or_else(|| {
            PyTypeError::new_err(format!(
                "environment {i}: an action is a pair (index, parameters), got {}",
                describe(&item)
            ))
        })?;
        let raw = index(&pair.get(0)?, "the action index", space.num_actions()).map_err(|e| in_copy(py, i, e))?;
        *slot = raw;
        let Some(a) = usize::try_from(raw).ok().filter(|&a| a < space.num_actions()) else {
            continue; // the environment reports the unknown index, naming the copy
        };
        vector(&pair.get(1)?, a, space.actions()[a].params.dim(), &mut buffer).map_err(|e| in_copy(py, i, e))?;
        params.row_mut(i).iter_mut().zip(ArrayView1::from(&buffer)).for_each(|(p, v)| *p = *v);
    }
    Ok(BatchActions { indices, params: vec![params] })
}
