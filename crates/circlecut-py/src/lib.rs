//! `circlecut._native`: the Python bindings. Arrays in, arrays out; every core error becomes
//! `circlecut.InputError`; native work runs with the interpreter released. The Python package checks
//! shapes and types before calling here, so these functions take only C-contiguous float64 arrays.

use std::panic::{catch_unwind, AssertUnwindSafe};

use circlecut::{Error, LinearScheme, Options, Padding, Phantom, Point, Scheme, SchemeInfo, Threads, Topology};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(circlecut, InputError, PyValueError, "Bad input: the message names the problem and the index.");

fn input_error(err: Error) -> PyErr {
    InputError::new_err(err.to_string())
}

/// Runs native work without the interpreter, turning a panic (a bug) into a RuntimeError.
fn run_native<T: Send>(py: Python<'_>, work: impl FnOnce() -> Result<T, Error> + Send) -> PyResult<T> {
    match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(result) => result.map_err(input_error),
        Err(_) => Err(PyRuntimeError::new_err("circlecut internal error (a bug: please report it with the input)")),
    }
}

fn topology(closed: bool, keep_ends: bool) -> Topology {
    if closed {
        Topology::Closed
    } else {
        Topology::Open { keep_ends }
    }
}

fn points_of<'a>(array: &'a PyReadonlyArray2<'_, f64>) -> PyResult<&'a [Point]> {
    let flat = array.as_slice().map_err(|_| InputError::new_err("points must be a C-contiguous array"))?;
    match (array.shape()[1], circlecut::as_points(flat)) {
        (2, Some(points)) => Ok(points),
        _ => Err(InputError::new_err(format!("points must have shape (n, 2), got {:?}", array.shape()))),
    }
}

fn to_array(py: Python<'_>, points: Vec<Point>) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let n = points.len();
    circlecut::into_flat(points).into_pyarray(py).reshape([n, 2])
}

/// Curves and their offsets, as `subdivide_many` returns them.
type Batch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// A subdivision scheme (immutable).
#[pyclass(frozen, name = "Scheme", module = "circlecut._native")]
struct PyScheme {
    inner: Scheme,
}

#[pymethods]
impl PyScheme {
    /// The built-in scheme with its default parameters.
    #[staticmethod]
    fn named(name: &str) -> PyResult<Self> {
        Scheme::by_name(name).map(|inner| PyScheme { inner }).map_err(input_error)
    }

    /// A user-defined linear scheme: per slot a list of (offset, weight).
    #[staticmethod]
    #[pyo3(signature = (name, arity, rules, vertex_slots=None))]
    fn from_rules(name: &str, arity: usize, rules: Vec<Vec<(i32, f64)>>, vertex_slots: Option<usize>) -> PyResult<Self> {
        let rule = LinearScheme::new(arity, rules, vertex_slots).map_err(input_error)?;
        Ok(PyScheme { inner: Scheme::linear(name, rule) })
    }

    fn with_param(&self, name: &str, value: f64) -> PyResult<Self> {
        self.inner.with_param(name, value).map(|inner| PyScheme { inner }).map_err(input_error)
    }

    #[getter]
    fn name(&self) -> &str {
        self.inner.name()
    }

    #[getter]
    fn arity(&self) -> usize {
        self.inner.arity()
    }

    #[getter]
    fn vertex_slots(&self) -> usize {
        self.inner.vertex_slots()
    }

    #[getter(linear)]
    fn is_linear(&self) -> bool {
        self.inner.is_linear()
    }

    #[getter]
    fn interpolating(&self) -> bool {
        self.inner.is_interpolating()
    }

    #[getter]
    fn preserves(&self) -> &'static str {
        self.inner.preserves().as_str()
    }

    #[getter(builtin)]
    fn is_builtin(&self) -> bool {
        self.inner.info().is_some()
    }

    /// Parameter values as a list of (name, value).
    #[getter]
    fn params(&self) -> Vec<(&'static str, f64)> {
        self.inner.params().to_vec()
    }

    /// The masks of a linear scheme, `None` for a nonlinear one.
    #[getter]
    fn rules(&self) -> Option<Vec<Vec<(i32, f64)>>> {
        self.inner.linear_rule().map(|r| r.rules().to_vec())
    }

    /// Point counts of levels 0..=levels; InputError over the budget.
    fn level_sizes(&self, n: usize, levels: usize, closed: bool, keep_ends: bool, max_points: usize) -> PyResult<Vec<usize>> {
        circlecut::level_sizes(&self.inner, n, levels, topology(closed, keep_ends), max_points).map_err(input_error)
    }

    #[pyo3(signature = (points, levels, closed, keep_ends, max_points, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn subdivide<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        levels: usize,
        closed: bool,
        keep_ends: bool,
        max_points: usize,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let points = points_of(&points)?;
        let (scheme, topology) = (&self.inner, topology(closed, keep_ends));
        let options = Options { max_points, threads: threads.map_or(Threads::Auto, Threads::Fixed) };
        let sizes = circlecut::level_sizes(scheme, points.len(), levels, topology, max_points).map_err(input_error)?;
        // numpy's own allocation: memory it reuses between calls, instead of fresh pages every time.
        // SAFETY: the core writes every element of the buffer before anything reads it, or fails,
        // in which case the array is dropped unread.
        let array = unsafe { PyArray2::<f64>::new(py, [sizes[levels], 2], false) };
        let flat = unsafe { array.as_slice_mut() }.map_err(|_| InputError::new_err("output array is not contiguous"))?;
        let out = circlecut::as_points_mut(flat).ok_or_else(|| InputError::new_err("output array has an odd length"))?;
        run_native(py, || circlecut::subdivide_into(points, scheme, levels, topology, &options, out))?;
        Ok(array)
    }

    /// Many curves at once: ragged `coords` cut by `offsets`, `closed` one entry or one per curve.
    #[pyo3(signature = (coords, offsets, closed, keep_ends, levels, max_points, threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn subdivide_many<'py>(
        &self,
        py: Python<'py>,
        coords: PyReadonlyArray2<'py, f64>,
        offsets: PyReadonlyArray1<'py, i64>,
        closed: PyReadonlyArray1<'py, bool>,
        keep_ends: bool,
        levels: usize,
        max_points: usize,
        threads: Option<usize>,
    ) -> PyResult<Batch<'py>> {
        let coords = points_of(&coords)?;
        let offsets = offsets.as_slice().map_err(|_| InputError::new_err("offsets must be a contiguous array"))?;
        let offsets: Vec<usize> = offsets
            .iter()
            .enumerate()
            .map(|(i, &o)| usize::try_from(o).map_err(|_| InputError::new_err(format!("offsets[{i}]: {o} is negative"))))
            .collect::<PyResult<_>>()?;
        let closed = closed.as_slice().map_err(|_| InputError::new_err("closed must be a contiguous array"))?;
        let scheme = &self.inner;
        let options = Options { max_points, threads: threads.map_or(Threads::Auto, Threads::Fixed) };
        let (out, out_offsets) =
            run_native(py, || circlecut::subdivide_many(coords, &offsets, closed, keep_ends, scheme, levels, &options))?;
        let out_offsets: Vec<i64> = out_offsets.into_iter().map(|o| o as i64).collect();
        Ok((to_array(py, out)?, out_offsets.into_pyarray(py)))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyScheme>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        self.inner.name().hash(&mut hasher);
        for (name, value) in self.inner.params() {
            name.hash(&mut hasher);
            value.to_bits().hash(&mut hasher);
        }
        hasher.finish()
    }
}

fn info_dict<'py>(py: Python<'py>, info: &SchemeInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("name", info.name)?;
    d.set_item("summary", info.summary)?;
    d.set_item("arity", info.arity)?;
    d.set_item("linear", info.linear)?;
    d.set_item("interpolating", info.interpolating)?;
    d.set_item("preserves", info.preserves.as_str())?;
    d.set_item("equations", info.equations)?;
    let params = PyList::empty(py);
    for p in info.params {
        let pd = PyDict::new(py);
        pd.set_item("name", p.name)?;
        pd.set_item("default", p.default)?;
        pd.set_item("range", p.range.as_str())?;
        pd.set_item("doc", p.doc)?;
        params.append(pd)?;
    }
    d.set_item("params", params)?;
    Ok(d)
}

/// The registry: one dict per built-in scheme.
#[pyfunction]
fn registry(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    circlecut::registry().iter().map(|info| info_dict(py, info)).collect()
}

/// The polygon with `before`/`after` neighbours: wrapped when closed, phantoms when open.
#[pyfunction]
fn padded<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    closed: bool,
    before: usize,
    after: usize,
    mirror: bool,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let points = points_of(&points)?;
    let phantom = if mirror { Phantom::Mirror } else { Phantom::Straight };
    let out = run_native(py, || circlecut::padded(points, topology(closed, true), Padding { before, after }, phantom))?;
    to_array(py, out)
}

/// The library's tolerances and limits, by name.
#[pyfunction]
fn tolerances(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use circlecut::tolerance::*;
    let d = PyDict::new(py);
    d.set_item("TURN_SINE", TURN_SINE)?;
    d.set_item("WEIGHT_SUM", WEIGHT_SUM)?;
    d.set_item("VERTEX_SLOT_CENTROID", VERTEX_SLOT_CENTROID)?;
    d.set_item("DEFAULT_MAX_POINTS", DEFAULT_MAX_POINTS)?;
    d.set_item("MAX_LEVELS", MAX_LEVELS)?;
    d.set_item("INCIRCLE_RESIDUAL", INCIRCLE_RESIDUAL)?;
    d.set_item("ZERO_LENGTH", ZERO_LENGTH)?;
    Ok(d)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add_class::<PyScheme>()?;
    m.add_function(wrap_pyfunction!(registry, m)?)?;
    m.add_function(wrap_pyfunction!(padded, m)?)?;
    m.add_function(wrap_pyfunction!(tolerances, m)?)?;
    Ok(())
}
