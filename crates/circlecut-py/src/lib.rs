//! `circlecut._native`: the Python bindings. Arrays in, arrays out; native work runs with the
//! interpreter released. The Python package checks shapes and types before calling here, so these
//! functions take only C-contiguous float64 arrays.
//!
//! Every entry point runs under [`guard`]: a core error becomes the exception class of its kind
//! (`circlecut.errors`, with `.kind`, `.index` and `.curve` from the error itself), a refused
//! allocation a `MemoryError`, and a panic — a bug — `circlecut.errors.InternalError`. Nothing
//! that happens here can end the interpreter.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Mutex, Once};

use circlecut::{
    Depth, Error, Goal, LinearScheme, OnInvalid, Options, Padding, Phantom, Point, Request, Scheme, SchemeInfo,
    Threads, Topology,
};
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

thread_local! {
    /// The message of the last panic on this thread, kept by the panic hook instead of printed.
    static PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// A panic is reported once, as an exception: the hook keeps its message and location for it
/// instead of printing them on the user's terminal.
fn quiet_panics() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let place = info.location().map(|l| format!(" at {}:{}", l.file(), l.line())).unwrap_or_default();
            let text = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".to_string());
            PANIC.with(|p| *p.borrow_mut() = Some(format!("{text}{place}")));
        }))
    });
}

/// The exception of `circlecut.errors` for a core error, with its structured fields.
fn core_error(py: Python<'_>, error: &Error) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let errors = py.import("circlecut.errors")?;
        let (template, values) = error.parts();
        let values = values.into_iter().collect::<std::collections::HashMap<_, _>>();
        let value = errors.call_method1("from_core", (error.kind(), template, values, error.index(), error.curve()))?;
        Ok(PyErr::from_value(value))
    })();
    made.unwrap_or_else(|e| e)
}

fn internal_error(py: Python<'_>, message: String) -> PyErr {
    let made = (|| -> PyResult<PyErr> {
        let errors = py.import("circlecut.errors")?;
        let value = errors.getattr("InternalError")?.call1((message.clone(),))?;
        Ok(PyErr::from_value(value))
    })();
    made.unwrap_or_else(|_| PyRuntimeError::new_err(message))
}

/// Why a guarded call failed.
enum Failure {
    Core(Error),
    Python(PyErr),
}

impl From<Error> for Failure {
    fn from(error: Error) -> Self {
        Failure::Core(error)
    }
}

impl From<PyErr> for Failure {
    fn from(error: PyErr) -> Self {
        Failure::Python(error)
    }
}

/// Runs `work` holding the interpreter, turning its failures and panics into exceptions.
fn guard<T>(py: Python<'_>, work: impl FnOnce() -> Result<T, Failure>) -> PyResult<T> {
    quiet_panics();
    match catch_unwind(AssertUnwindSafe(work)) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(Failure::Core(error))) => Err(core_error(py, &error)),
        Ok(Err(Failure::Python(error))) => Err(error),
        Err(_) => Err(panicked(py)),
    }
}

/// Runs native `work` without the interpreter, under the same guard.
fn detached<T: Send>(py: Python<'_>, work: impl FnOnce() -> Result<T, Error> + Send) -> PyResult<T> {
    quiet_panics();
    match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(error)) => Err(core_error(py, &error)),
        Err(_) => Err(panicked(py)),
    }
}

fn panicked(py: Python<'_>) -> PyErr {
    let what = PANIC.with(|p| p.borrow_mut().take()).unwrap_or_else(|| "a panic".to_string());
    internal_error(py, format!("circlecut internal error ({what}); please report it with the input"))
}

fn input_error(py: Python<'_>, message: String) -> Failure {
    let made = (|| -> PyResult<PyErr> {
        let value = py.import("circlecut.errors")?.getattr("InputError")?.call1((message,))?;
        Ok(PyErr::from_value(value))
    })();
    Failure::Python(made.unwrap_or_else(|e| e))
}

fn topology(closed: bool, keep_ends: bool) -> Topology {
    if closed {
        Topology::Closed
    } else {
        Topology::Open { keep_ends }
    }
}

fn points_of<'a>(py: Python<'_>, array: &'a PyReadonlyArray2<'_, f64>) -> Result<&'a [Point], Failure> {
    let flat = array.as_slice().map_err(|_| input_error(py, "points must be a C-contiguous, aligned array".into()))?;
    match (array.shape()[1], circlecut::as_points(flat)) {
        (2, Some(points)) => Ok(points),
        _ => Err(input_error(py, format!("points must have shape (n, 2), got {:?}", array.shape()))),
    }
}

/// An uninitialised `(n, 2)` float64 array from numpy's own allocator (memory it reuses between
/// calls, instead of fresh pages every time). Through `numpy.empty`, so that a refused allocation
/// is numpy's `MemoryError`, not a null pointer; a size no address space holds is refused first.
fn empty_points(py: Python<'_>, n: usize) -> Result<Bound<'_, PyArray2<f64>>, Failure> {
    if std::alloc::Layout::array::<Point>(n).is_err() {
        return Err(Error::Allocation { points: n }.into());
    }
    let array = py.import("numpy")?.getattr("empty")?.call1(((n, 2),))?;
    Ok(array.cast_into::<PyArray2<f64>>().map_err(PyErr::from)?)
}

/// The caller's `out=` array, if it can take `rows` points as it is: writeable, C-contiguous,
/// `(rows, 2)` float64, and not borrowed (the input array itself, say).
fn caller_buffer<'py>(
    py: Python<'py>,
    array: Bound<'py, PyArray2<f64>>,
    rows: usize,
) -> Result<Bound<'py, PyArray2<f64>>, Failure> {
    if array.shape()[1] != 2 {
        return Err(input_error(py, format!("out must have shape (n, 2), got {:?}", array.shape())));
    }
    if !array.is_c_contiguous() {
        return Err(input_error(py, "out must be a C-contiguous array".into()));
    }
    if array.shape()[0] != rows {
        return Err(Error::BufferLength { expected: rows, got: array.shape()[0] }.into());
    }
    if array.try_readwrite().is_err() {
        return Err(input_error(py, "out must be a writeable array other than the input".into()));
    }
    Ok(array)
}

fn to_array(py: Python<'_>, points: Vec<Point>) -> PyResult<Bound<'_, PyArray2<f64>>> {
    let n = points.len();
    circlecut::into_flat(points).into_pyarray(py).reshape([n, 2])
}

/// Curves, their offsets, levels and bounds, as `smooth_many` returns them.
type Smoothed<'py> =
    (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<f64>>, usize);

/// A smoothing request (`circlecut::Request`), built once by the Python layer's `Options`: the
/// point budget, the threads (None: every core), whether open curves keep their ends, and how deep:
/// `levels`, or the fewest levels that reach `tolerance` and/or `max_segment` (thinned to the points
/// a tolerance needs unless `thin` is false).
#[pyclass(frozen, name = "Request", module = "circlecut._native")]
#[derive(Clone)]
struct PyRequest {
    #[pyo3(get)]
    max_points: usize,
    #[pyo3(get)]
    threads: Option<usize>,
    #[pyo3(get)]
    keep_ends: bool,
    #[pyo3(get)]
    levels: Option<usize>,
    #[pyo3(get)]
    tolerance: Option<f64>,
    #[pyo3(get)]
    max_segment: Option<f64>,
    #[pyo3(get)]
    thin: bool,
    #[pyo3(get)]
    keep_corners: Option<f64>,
    #[pyo3(get)]
    on_invalid: &'static str,
}

#[pymethods]
impl PyRequest {
    #[new]
    #[pyo3(signature = (max_points, threads=None, keep_ends=true, levels=None, tolerance=None, max_segment=None, thin=true))]
    fn new(
        max_points: usize,
        threads: Option<usize>,
        keep_ends: bool,
        levels: Option<usize>,
        tolerance: Option<f64>,
        max_segment: Option<f64>,
        thin: bool,
    ) -> Self {
        PyRequest {
            max_points,
            threads,
            keep_ends,
            levels,
            tolerance,
            max_segment,
            thin,
            keep_corners: None,
            on_invalid: "keep",
        }
    }

    /// The request with these corners kept (`keep_corners`, degrees) and `on_invalid` policy
    /// (`keep`, `reduce` or `raise`) for a whole collection.
    #[pyo3(signature = (keep_corners=None, on_invalid="keep"))]
    fn with_plan(&self, keep_corners: Option<f64>, on_invalid: &str) -> PyResult<Self> {
        let on_invalid = match on_invalid {
            "keep" => "keep",
            "reduce" => "reduce",
            "raise" => "raise",
            other => {
                return Err(PyRuntimeError::new_err(format!("on_invalid must be keep, reduce or raise, got {other:?}")))
            }
        };
        Ok(PyRequest { keep_corners, on_invalid, ..self.clone() })
    }

    /// Pickled by its fields (for worker processes, e.g. Dask's), made again by
    /// `circlecut.options.native_request`.
    #[allow(clippy::type_complexity)] // the request's fields, as `native_request` takes them
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        (usize, Option<usize>, bool, Option<usize>, Option<f64>, Option<f64>, bool, Option<f64>, &'static str),
    )> {
        let make = py.import("circlecut.options")?.getattr("native_request")?;
        Ok((
            make,
            (
                self.max_points,
                self.threads,
                self.keep_ends,
                self.levels,
                self.tolerance,
                self.max_segment,
                self.thin,
                self.keep_corners,
                self.on_invalid,
            ),
        ))
    }

    /// The same request with open curves keeping their ends or not.
    fn with_keep_ends(&self, keep_ends: bool) -> Self {
        PyRequest { keep_ends, ..self.clone() }
    }
}

impl PyRequest {
    fn options(&self) -> Options {
        Options { max_points: self.max_points, threads: self.threads() }
    }

    fn threads(&self) -> Threads {
        self.threads.map_or(Threads::Auto, Threads::Fixed)
    }

    fn request(&self) -> Request {
        let depth = match (self.tolerance, self.max_segment) {
            (None, None) => Depth::Levels(self.levels.unwrap_or(1)),
            (tolerance, max_segment) => Depth::Accuracy(Goal { tolerance, max_segment }),
        };
        Request {
            depth,
            keep_ends: self.keep_ends,
            thin: self.thin,
            max_points: self.max_points,
            threads: self.threads(),
            keep_corners: self.keep_corners,
            on_invalid: match self.on_invalid {
                "reduce" => OnInvalid::Reduce,
                "raise" => OnInvalid::Raise,
                _ => OnInvalid::Keep,
            },
        }
    }
}

/// A collection as `smooth_collection` takes it: the curves (ragged `coords` cut by `offsets`, one
/// `closed` flag or one per curve), which may not cross one another (`groups`, one per curve), and
/// the corners kept by index (one list for all, or with `corner_offsets` one per curve).
#[pyclass(frozen, name = "Collection", module = "circlecut._native")]
struct PyCollection {
    coords: Py<PyArray2<f64>>,
    offsets: Py<PyArray1<i64>>,
    closed: Py<PyArray1<bool>>,
    groups: Option<Py<PyArray1<i64>>>,
    corners: Option<Py<PyArray1<i64>>>,
    corner_offsets: Option<Py<PyArray1<i64>>>,
}

#[pymethods]
impl PyCollection {
    #[new]
    #[pyo3(signature = (coords, offsets, closed, groups=None, corners=None, corner_offsets=None))]
    fn new(
        coords: Py<PyArray2<f64>>,
        offsets: Py<PyArray1<i64>>,
        closed: Py<PyArray1<bool>>,
        groups: Option<Py<PyArray1<i64>>>,
        corners: Option<Py<PyArray1<i64>>>,
        corner_offsets: Option<Py<PyArray1<i64>>>,
    ) -> Self {
        PyCollection { coords, offsets, closed, groups, corners, corner_offsets }
    }

    /// How many curves it holds.
    #[getter]
    fn curves(&self, py: Python<'_>) -> usize {
        self.offsets.bind(py).len().saturating_sub(1)
    }
}

/// A collection smoothed: curves, offsets, levels, bounds, jobs and the curves held back.
type CollectionSmoothed<'py> = (
    Bound<'py, PyArray2<f64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<f64>>,
    usize,
    Bound<'py, PyArray1<i64>>,
);

/// A caller's runner in Python (`smooth(coords, offsets, closed, request, ceilings)`, as
/// `Scheme.smooth_many`): its exception is kept in `raised`, and the core told to stop.
struct PythonRunner<'a> {
    smooth: &'a Py<PyAny>,
    chunk: usize,
    request: &'a PyRequest,
    raised: &'a Mutex<Option<PyErr>>,
}

impl circlecut::Runner for PythonRunner<'_> {
    fn smooth_many(
        &self,
        coords: &[Point],
        offsets: &[usize],
        closed: &[bool],
        request: &Request,
        ceilings: &[usize],
    ) -> Result<circlecut::Smoothed, Error> {
        let made = Python::attach(|py| -> PyResult<circlecut::Smoothed> {
            let points = to_array(py, coords.to_vec())?;
            let asked = Py::new(py, self.request.with_keep_ends(request.keep_ends))?;
            let done = self.smooth.call1(
                py,
                (
                    points,
                    wide(offsets.iter().copied()).into_pyarray(py),
                    closed.to_vec().into_pyarray(py),
                    asked,
                    wide(ceilings.iter().copied()).into_pyarray(py),
                ),
            )?;
            #[allow(clippy::type_complexity)] // the tuple `smooth_many` returns
            let (out, out_offsets, levels, bounds, counted): (
                PyReadonlyArray2<'_, f64>,
                PyReadonlyArray1<'_, i64>,
                PyReadonlyArray1<'_, i64>,
                PyReadonlyArray1<'_, f64>,
                usize,
            ) = done.extract(py)?;
            let unsigned = |a: &PyReadonlyArray1<'_, i64>| -> PyResult<Vec<usize>> {
                a.as_array()
                    .iter()
                    .map(|&v| usize::try_from(v).map_err(|_| PyRuntimeError::new_err("a runner gave a negative count")))
                    .collect()
            };
            let flat = out.as_array();
            let coords = flat.rows().into_iter().map(|r| Point::new(r[0], r[1])).collect();
            Ok(circlecut::Smoothed {
                coords,
                offsets: unsigned(&out_offsets)?,
                levels: unsigned(&levels)?,
                bounds: bounds.as_array().to_vec(),
                counted,
            })
        });
        made.map_err(|error| {
            let curve =
                Python::attach(|py| error.value(py).getattr("curve").ok().and_then(|c| c.extract::<usize>().ok()));
            *self.raised.lock().unwrap_or_else(|e| e.into_inner()) = Some(error);
            let stopped = Error::Interrupted { levels: 0 };
            match curve {
                Some(index) => Error::Curve { index, error: Box::new(stopped) },
                None => stopped,
            }
        })
    }

    fn chunk_points(&self) -> usize {
        self.chunk
    }
}

/// A subdivision scheme (immutable).
#[pyclass(frozen, name = "Scheme", module = "circlecut._native")]
struct PyScheme {
    inner: Scheme,
}

#[pymethods]
impl PyScheme {
    /// The built-in scheme with its default parameters.
    #[staticmethod]
    fn named(py: Python<'_>, name: &str) -> PyResult<Self> {
        guard(py, || Ok(PyScheme { inner: Scheme::by_name(name)? }))
    }

    /// A user-defined linear scheme: per slot a list of (offset, weight).
    #[staticmethod]
    #[pyo3(signature = (name, arity, rules, vertex_slots=None))]
    fn from_rules(
        py: Python<'_>,
        name: &str,
        arity: usize,
        rules: Vec<Vec<(i32, f64)>>,
        vertex_slots: Option<usize>,
    ) -> PyResult<Self> {
        guard(py, || Ok(PyScheme { inner: Scheme::linear(name, LinearScheme::new(arity, rules, vertex_slots)?) }))
    }

    fn with_param(&self, py: Python<'_>, name: &str, value: f64) -> PyResult<Self> {
        guard(py, || Ok(PyScheme { inner: self.inner.with_param(name, value)? }))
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

    /// Parameter values as a list of (name, value): an `int` where the range holds whole numbers only.
    #[getter]
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Vec<(&'static str, Bound<'py, PyAny>)>> {
        let info = self.inner.info();
        self.inner
            .params()
            .iter()
            .map(|&(name, value)| {
                let whole =
                    info.and_then(|i| i.params.iter().find(|p| p.name == name)).is_some_and(|p| p.range.integer);
                // A whole-number range holds only values that an i64 holds exactly (2 ... 7).
                let object = if whole {
                    (value as i64).into_pyobject(py)?.into_any()
                } else {
                    value.into_pyobject(py)?.into_any()
                };
                Ok((name, object))
            })
            .collect()
    }

    /// The fewest points a polygon of this topology needs (more than 2 open for a point-normal scheme
    /// of high degree).
    fn min_points(&self, closed: bool, keep_ends: bool) -> usize {
        self.inner.min_points(topology(closed, keep_ends))
    }

    /// Whether a level's state is more than its points: the next level comes from the input again.
    #[getter]
    fn carries_normals(&self) -> bool {
        self.inner.carries_normals()
    }

    /// The masks of a linear scheme, `None` for a nonlinear one.
    #[getter]
    fn rules(&self) -> Option<Vec<Vec<(i32, f64)>>> {
        self.inner.linear_rule().map(|r| r.rules().to_vec())
    }

    /// Point counts of levels 0..=levels; the budget's error over it.
    fn level_sizes(
        &self,
        py: Python<'_>,
        n: usize,
        levels: usize,
        closed: bool,
        request: &PyRequest,
    ) -> PyResult<Vec<usize>> {
        guard(py, || {
            Ok(circlecut::level_sizes(&self.inner, n, levels, topology(closed, request.keep_ends), request.max_points)?)
        })
    }

    /// `levels` levels of one curve, into an array numpy allocates, or into `out` (a writeable,
    /// C-contiguous `(N, 2)` float64 array of exactly the result's rows, not the input itself).
    /// `progress(done, levels)`, if given, is called after each level; an exception it raises stops
    /// the call between levels and is raised again.
    #[pyo3(signature = (points, levels, closed, request, progress=None, out=None))]
    #[allow(clippy::too_many_arguments)] // the Python signature: numpy's `out=` beside the call's own
    fn subdivide<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
        levels: usize,
        closed: bool,
        request: &PyRequest,
        progress: Option<Py<PyAny>>,
        out: Option<Bound<'py, PyArray2<f64>>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (scheme, topology, options) = (&self.inner, topology(closed, request.keep_ends), request.options());
        let (points, array) = guard(py, || {
            let points = points_of(py, &points)?;
            let sizes = circlecut::level_sizes(scheme, points.len(), levels, topology, options.max_points)?;
            let array = match out {
                None => empty_points(py, sizes[levels])?,
                Some(array) => caller_buffer(py, array, sizes[levels])?,
            };
            Ok((points, array))
        })?;
        // SAFETY: the array is new, or the caller's buffer checked to be writeable, contiguous and
        // not borrowed elsewhere (so not the input); no Python code runs while the core fills it.
        let flat =
            unsafe { array.as_slice_mut() }.map_err(|_| PyRuntimeError::new_err("output array is not contiguous"))?;
        let out =
            circlecut::as_points_mut(flat).ok_or_else(|| PyRuntimeError::new_err("output array has an odd length"))?;
        let raised: Mutex<Option<PyErr>> = Mutex::new(None);
        let report = |done: usize, total: usize| -> bool {
            let Some(callback) = &progress else { return true };
            Python::attach(|py| match callback.call1(py, (done, total)) {
                Ok(_) => true,
                Err(error) => {
                    *raised.lock().unwrap_or_else(|e| e.into_inner()) = Some(error);
                    false
                }
            })
        };
        let result =
            detached(py, || circlecut::subdivide_reporting(points, scheme, levels, topology, &options, out, &report));
        if let Some(error) = raised.lock().unwrap_or_else(|e| e.into_inner()).take() {
            return Err(error);
        }
        result?;
        Ok(array)
    }

    /// A whole ragged batch as `request` says (`circlecut::smooth_many`): the curves, their offsets,
    /// each curve's level and bound on its distance to the limit curve, and the points the budget
    /// counted. `ceilings`, one per curve, caps each curve's level.
    #[pyo3(signature = (coords, offsets, closed, request, ceilings=None))]
    fn smooth_many<'py>(
        &self,
        py: Python<'py>,
        coords: PyReadonlyArray2<'py, f64>,
        offsets: PyReadonlyArray1<'py, i64>,
        closed: PyReadonlyArray1<'py, bool>,
        request: &PyRequest,
        ceilings: Option<PyReadonlyArray1<'py, i64>>,
    ) -> PyResult<Smoothed<'py>> {
        let (coords, offsets, closed, ceilings) = guard(py, || {
            let coords = points_of(py, &coords)?;
            let offsets = counts(py, &offsets, "offsets")?;
            let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
            let ceilings = match &ceilings {
                Some(c) => Some(counts(py, c, "ceilings")?),
                None => None,
            };
            Ok((coords, offsets, closed, ceilings))
        })?;
        let (scheme, request) = (&self.inner, request.request());
        let done =
            detached(py, || circlecut::smooth_many(coords, &offsets, closed, scheme, &request, ceilings.as_deref()))?;
        let wide = |values: Vec<usize>| values.into_iter().map(|v| v as i64).collect::<Vec<i64>>().into_pyarray(py);
        Ok((
            to_array(py, done.coords)?,
            wide(done.offsets),
            wide(done.levels),
            done.bounds.into_pyarray(py),
            done.counted,
        ))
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
    d.set_item("vertex_slots", info.vertex_slots)?;
    d.set_item("linear", info.is_linear())?;
    d.set_item("interpolating", info.interpolating)?;
    d.set_item("preserves", info.preserves.as_str())?;
    d.set_item("equations", info.equations)?;
    d.set_item("caveats", info.caveats.iter().map(|c| c.text).collect::<Vec<_>>())?;
    d.set_item("evidence", info.caveats.iter().map(|c| c.evidence).collect::<Vec<_>>())?;
    let masks = info.masks().map(|masks| {
        masks.iter().map(|m| m.iter().map(|t| (t.offset, t.weight, t.slope)).collect::<Vec<_>>()).collect::<Vec<_>>()
    });
    d.set_item("masks", masks)?;
    let params = PyList::empty(py);
    for p in info.params {
        let pd = PyDict::new(py);
        pd.set_item("name", p.name)?;
        pd.set_item("default", p.default)?;
        let range = PyDict::new(py);
        range.set_item("low", p.range.low)?;
        range.set_item("high", p.range.high)?;
        range.set_item("low_open", p.range.low_open)?;
        range.set_item("high_open", p.range.high_open)?;
        range.set_item("integer", p.range.integer)?;
        range.set_item("text", p.range.text)?;
        pd.set_item("range", range)?;
        pd.set_item("doc", p.doc)?;
        params.append(pd)?;
    }
    d.set_item("params", params)?;
    Ok(d)
}

/// The registry: one dict per built-in scheme.
#[pyfunction]
fn registry(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    guard(py, || Ok(circlecut::registry().iter().map(|info| info_dict(py, info)).collect::<PyResult<Vec<_>>>()?))
}

/// Every kind of core error and its message template.
#[pyfunction]
fn error_templates() -> Vec<(&'static str, &'static str)> {
    circlecut::TEMPLATES.to_vec()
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
    let points = guard(py, || points_of(py, &points))?;
    let phantom = if mirror { Phantom::Mirror } else { Phantom::Straight };
    let out = detached(py, || circlecut::padded(points, topology(closed, true), Padding { before, after }, phantom))?;
    to_array(py, out)
}

/// The library's thresholds and limits, by name.
#[pyfunction]
fn thresholds(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    use circlecut::thresholds::*;
    let d = PyDict::new(py);
    d.set_item("TURN_SINE", TURN_SINE)?;
    d.set_item("WEIGHT_SUM", WEIGHT_SUM)?;
    d.set_item("VERTEX_SLOT_CENTROID", VERTEX_SLOT_CENTROID)?;
    d.set_item("DEFAULT_MAX_POINTS", DEFAULT_MAX_POINTS)?;
    d.set_item("MAX_LEVELS", MAX_LEVELS)?;
    d.set_item("INCIRCLE_RESIDUAL", INCIRCLE_RESIDUAL)?;
    d.set_item("ZERO_LENGTH", ZERO_LENGTH)?;
    d.set_item("FINEST_TOLERANCE", FINEST_TOLERANCE)?;
    d.set_item("HAIRPIN", HAIRPIN)?;
    d.set_item("SLOWEST_DECAY", SLOWEST_DECAY)?;
    d.set_item("SPAN_SHARE", SPAN_SHARE)?;
    d.set_item("SEGMENT_SHARE", SEGMENT_SHARE)?;
    d.set_item("UNSETTLED_DECAY", UNSETTLED_DECAY)?;
    d.set_item("UNSETTLED_LEVELS", UNSETTLED_LEVELS)?;
    d.set_item("JOINT_ANGLE", JOINT_ANGLE)?;
    d.set_item("STRAIGHT_ARC", STRAIGHT_ARC)?;
    d.set_item("WRITTEN_SHARE", WRITTEN_SHARE)?;
    Ok(d)
}

/// The indices of the points a polyline within `tolerance` of `points` keeps (Douglas–Peucker).
#[pyfunction]
fn simplify<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    tolerance: f64,
    closed: bool,
) -> PyResult<Bound<'py, PyArray1<i64>>> {
    let points = guard(py, || points_of(py, &points))?;
    let kept = detached(py, || circlecut::simplify(points, tolerance, closed))?;
    Ok(kept.into_iter().map(|i| i as i64).collect::<Vec<_>>().into_pyarray(py))
}

/// The arc spline within `tolerance` of `points` (`circlecut::arcs::fit`), as an `(m, 7)` array: per
/// piece `x0, y0, x1, y1, cx, cy, sweep`, the centre NaN and the sweep 0 for a segment.
#[pyfunction]
#[pyo3(signature = (points, tolerance, closed, tangents=None))]
fn fit_arcs<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    tolerance: f64,
    closed: bool,
    tangents: Option<PyReadonlyArray2<'py, f64>>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (points, tangents) = guard(py, || {
        let tangents = match &tangents {
            Some(t) => Some(points_of(py, t)?),
            None => None,
        };
        Ok((points_of(py, &points)?, tangents))
    })?;
    let pieces = detached(py, || circlecut::arcs::fit(points, tangents, closed, tolerance))?;
    pieces_array(py, &pieces)
}

/// The arc spline of a level within `room` of its polyline (`circlecut::arcs::fit_level`), as
/// `fit_arcs` returns it, and how many of its steps fell back on the polyline.
#[pyfunction]
fn fit_level<'py>(
    py: Python<'py>,
    level: PyReadonlyArray2<'py, f64>,
    closed: bool,
    keep_ends: bool,
    room: f64,
    through: &str,
) -> PyResult<(Bound<'py, PyArray2<f64>>, usize)> {
    use circlecut::arcs::Through;
    let through = match through {
        "points" => Through::Points,
        "touch_points" => Through::TouchPoints,
        "midpoints" => Through::Midpoints,
        _ => {
            return Err(PyRuntimeError::new_err(format!(
                "through must be points, touch_points or midpoints, got {through:?}"
            )))
        }
    };
    let level = guard(py, || points_of(py, &level))?;
    let fit = detached(py, || circlecut::arcs::fit_level(level, topology(closed, keep_ends), room, through))?;
    Ok((pieces_array(py, &fit.pieces)?, fit.fallbacks))
}

fn pieces_array<'py>(py: Python<'py>, pieces: &[circlecut::arcs::Primitive]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = pieces
        .iter()
        .flat_map(|piece| match *piece {
            circlecut::arcs::Primitive::Line { start, end } => {
                [start.x, start.y, end.x, end.y, f64::NAN, f64::NAN, 0.0]
            }
            circlecut::arcs::Primitive::Arc { start, end, centre, sweep } => {
                [start.x, start.y, end.x, end.y, centre.x, centre.y, sweep]
            }
        })
        .collect();
    flat.into_pyarray(py).reshape([pieces.len(), 7])
}

/// Points and one unit tangent per point, as `touch_points` returns them.
type PointsAndTangents<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// The touch points of a corner cutter's polygon with the curve, and the tangents there
/// (`circlecut::arcs::touch_points`).
#[pyfunction]
fn touch_points<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    closed: bool,
    keep_ends: bool,
) -> PyResult<PointsAndTangents<'py>> {
    let points = guard(py, || points_of(py, &points))?;
    let (at, along) = detached(py, || circlecut::arcs::touch_points(points, topology(closed, keep_ends)))?;
    Ok((to_array(py, at)?, to_array(py, along)?))
}

/// An upper bound of the distance between a level and the next (see `circlecut::level_distance`).
#[pyfunction]
fn level_distance<'py>(
    py: Python<'py>,
    coarse: PyReadonlyArray2<'py, f64>,
    fine: PyReadonlyArray2<'py, f64>,
    arity: usize,
    closed: bool,
    offset: usize,
) -> PyResult<f64> {
    let (coarse, fine) = guard(py, || Ok((points_of(py, &coarse)?, points_of(py, &fine)?)))?;
    detached(py, || circlecut::level_distance(coarse, fine, arity, closed, offset))
}

/// A whole collection smoothed by `scheme` as `request` says (`circlecut::smooth_collection`): kept
/// corners, levels, the budget and the validity policy decided in the core, in one call. Its
/// levels are made by this scheme, or by `runner = (smooth, chunk_points)`: `smooth(coords,
/// offsets, closed, request, ceilings)` returns what `smooth_many` does (a rule written in
/// Python, a cluster), for batches of about `chunk_points` input points. `progress(done, jobs)`
/// is told between batches; an exception it (or the runner) raises, Ctrl-C too, stops the call
/// and is raised again. Returns the curves, offsets, each curve's level and bound, how many jobs
/// there were and the curve of each job held back.
#[pyfunction]
#[pyo3(signature = (scheme, collection, request, runner=None, progress=None))]
fn smooth_collection<'py>(
    py: Python<'py>,
    scheme: &PyScheme,
    collection: &PyCollection,
    request: &PyRequest,
    runner: Option<(Py<PyAny>, usize)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<CollectionSmoothed<'py>> {
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let keep = |error: PyErr| *raised.lock().unwrap_or_else(|e| e.into_inner()) = Some(error);
    let (coords, offsets, closed) = (
        collection.coords.bind(py).readonly(),
        collection.offsets.bind(py).readonly(),
        collection.closed.bind(py).readonly(),
    );
    let groups = collection.groups.as_ref().map(|g| g.bind(py).readonly());
    let corners = collection.corners.as_ref().map(|c| c.bind(py).readonly());
    let cuts = collection.corner_offsets.as_ref().map(|c| c.bind(py).readonly());
    let (coords, offsets, closed, groups, corners, cuts) = guard(py, || {
        let groups = match &groups {
            Some(g) => Some(
                g.as_slice()
                    .map_err(|_| input_error(py, "groups must be a contiguous array".into()))?
                    .iter()
                    .map(|&g| g as u64)
                    .collect::<Vec<u64>>(),
            ),
            None => None,
        };
        let corners = match &corners {
            Some(c) => Some(counts(py, c, "corners")?),
            None => None,
        };
        let cuts = match &cuts {
            Some(c) => Some(counts(py, c, "corner offsets")?),
            None => None,
        };
        let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
        Ok((points_of(py, &coords)?, counts(py, &offsets, "offsets")?, closed, groups, corners, cuts))
    })?;
    let tell = |done: f64, jobs: usize| -> bool {
        Python::attach(|py| {
            let told = py.check_signals().and_then(|()| match &progress {
                Some(callback) => callback.call1(py, (done, jobs)).map(drop),
                None => Ok(()),
            });
            told.map_err(keep).is_ok()
        })
    };
    let python_runner =
        runner.as_ref().map(|(smooth, chunk)| PythonRunner { smooth, chunk: *chunk, request, raised: &raised });
    let work = || {
        let collection = circlecut::Collection {
            coords,
            offsets: &offsets,
            closed,
            groups: groups.as_deref(),
            corners: corners.as_deref(),
            corner_offsets: cuts.as_deref(),
        };
        let runner: &dyn circlecut::Runner = match &python_runner {
            Some(runner) => runner,
            None => &scheme.inner,
        };
        circlecut::smooth_collection(&collection, &scheme.inner, runner, &request.request(), &tell)
    };
    let done = match py.detach(|| catch_unwind(AssertUnwindSafe(work))) {
        Ok(done) => done,
        Err(_) => return Err(panicked(py)),
    };
    if let Some(error) = raised.lock().unwrap_or_else(|e| e.into_inner()).take() {
        // The runner's or the callback's own exception, about the curve the core placed it at.
        let curve = done.as_ref().err().and_then(Error::curve);
        return match curve {
            Some(curve) if error.value(py).hasattr("curve").unwrap_or(false) => {
                let placed =
                    py.import("circlecut.errors")?.call_method1("relabel", (error.value(py), py.None(), curve))?;
                Err(PyErr::from_value(placed))
            }
            _ => Err(error),
        };
    }
    let done = done.map_err(|error| core_error(py, &error))?;
    let held: Vec<i64> = wide(done.held_back.into_iter());
    Ok((
        to_array(py, done.coords)?,
        wide(done.offsets.into_iter()).into_pyarray(py),
        wide(done.levels.into_iter()).into_pyarray(py),
        done.bounds.into_pyarray(py),
        done.jobs,
        held.into_pyarray(py),
    ))
}

/// The pairs of polylines (ragged `coords` cut by `offsets`) of one group that cross or touch; with
/// `changed` (a flag per curve), only the pairs with a changed curve.
#[pyfunction]
#[pyo3(signature = (coords, offsets, closed, groups, changed=None))]
fn crossings<'py>(
    py: Python<'py>,
    coords: PyReadonlyArray2<'py, f64>,
    offsets: PyReadonlyArray1<'py, i64>,
    closed: PyReadonlyArray1<'py, bool>,
    groups: PyReadonlyArray1<'py, i64>,
    changed: Option<PyReadonlyArray1<'py, bool>>,
) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let (coords, offsets, closed, groups, changed) = guard(py, || {
        let coords = points_of(py, &coords)?;
        let offsets = counts(py, &offsets, "offsets")?;
        let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
        let groups = groups.as_slice().map_err(|_| input_error(py, "groups must be a contiguous array".into()))?;
        let changed = match &changed {
            Some(flags) => {
                Some(flags.as_slice().map_err(|_| input_error(py, "changed must be a contiguous array".into()))?)
            }
            None => None,
        };
        Ok((coords, offsets, closed, groups.iter().map(|&g| g as u64).collect::<Vec<u64>>(), changed))
    })?;
    let pairs = detached(py, || match changed {
        Some(changed) => circlecut::crossings_of_changed(coords, &offsets, closed, &groups, changed),
        None => circlecut::crossings(coords, &offsets, closed, &groups),
    })?;
    let flat: Vec<i64> = pairs.iter().flat_map(|&(i, j)| [i as i64, j as i64]).collect();
    flat.into_pyarray(py).reshape([pairs.len(), 2])
}

/// The turning angle at every vertex in degrees (`circlecut::turning_degrees`).
#[pyfunction]
fn turning_degrees<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    closed: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let points = guard(py, || points_of(py, &points))?;
    Ok(circlecut::turning_degrees(points, closed).into_pyarray(py))
}

/// Indices per curve as one ragged array: values and offsets.
type RaggedIndices<'py> = (Bound<'py, PyArray1<i64>>, Bound<'py, PyArray1<i64>>);

/// The corners of every curve of a ragged batch (`circlecut::corners_of_batch`): indices into each
/// curve, as a ragged array (values, offsets); `listed` the corners asked for, one list for all or
/// (with `listed_offsets`) one per curve.
#[pyfunction]
#[pyo3(signature = (coords, offsets, closed, keep_corners, listed, listed_offsets=None))]
fn corners<'py>(
    py: Python<'py>,
    coords: PyReadonlyArray2<'py, f64>,
    offsets: PyReadonlyArray1<'py, i64>,
    closed: PyReadonlyArray1<'py, bool>,
    keep_corners: Option<f64>,
    listed: PyReadonlyArray1<'py, i64>,
    listed_offsets: Option<PyReadonlyArray1<'py, i64>>,
) -> PyResult<RaggedIndices<'py>> {
    let (coords, offsets, closed, listed, listed_offsets) = guard(py, || {
        let coords = points_of(py, &coords)?;
        let offsets = counts(py, &offsets, "offsets")?;
        let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
        let listed = counts(py, &listed, "corners")?;
        let listed_offsets = match &listed_offsets {
            Some(cuts) => Some(counts(py, cuts, "corner offsets")?),
            None => None,
        };
        Ok((coords, offsets, closed, listed, listed_offsets))
    })?;
    let (found, cuts) = detached(py, || {
        circlecut::corners_of_batch(coords, &offsets, closed, keep_corners, &listed, listed_offsets.as_deref())
    })?;
    let as_i64 = |v: Vec<usize>| v.into_iter().map(|i| i as i64).collect::<Vec<_>>().into_pyarray(py);
    Ok((as_i64(found), as_i64(cuts)))
}

/// The shared-border graph of a collection of curves (`circlecut::borders`), held by the core: its
/// borders and uses as arrays, and the curves rebuilt from smoothed borders.
#[pyclass(frozen, name = "Borders", module = "circlecut._native")]
struct PyBorders {
    inner: circlecut::Borders,
}

/// Ragged points as numpy: the coordinates and the offsets that cut them.
type RaggedArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

fn wide(values: impl Iterator<Item = usize>) -> Vec<i64> {
    values.map(|v| v as i64).collect()
}

#[pymethods]
impl PyBorders {
    /// The graph of the curves (ragged `coords` cut by `offsets`), closed where `closed`; of one
    /// part of a map when the other parts' `junctions` and `shared` vertices are given
    /// (`merge_summaries`).
    #[new]
    #[pyo3(signature = (coords, offsets, closed, junctions=None, shared=None, nearby=None, noded=None))]
    #[allow(clippy::too_many_arguments)] // the fields of `circlecut::Known`, as numpy arrays
    fn new(
        py: Python<'_>,
        coords: PyReadonlyArray2<'_, f64>,
        offsets: PyReadonlyArray1<'_, i64>,
        closed: PyReadonlyArray1<'_, bool>,
        junctions: Option<PyReadonlyArray2<'_, f64>>,
        shared: Option<PyReadonlyArray2<'_, f64>>,
        nearby: Option<PyReadonlyArray2<'_, f64>>,
        noded: Option<bool>,
    ) -> PyResult<Self> {
        let (coords, offsets, closed, known) = guard(py, || {
            let coords = points_of(py, &coords)?;
            let offsets = counts(py, &offsets, "offsets")?;
            let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
            let mut known = circlecut::Known { nearby: segments_of(py, nearby.as_ref())?, noded, ..Default::default() };
            for (given, into) in [(&junctions, &mut known.junctions), (&shared, &mut known.shared)] {
                if let Some(points) = given {
                    *into = points_of(py, points)?.to_vec();
                }
            }
            Ok((coords, offsets, closed, known))
        })?;
        let inner = detached(py, || circlecut::borders_knowing(coords, &offsets, closed, &known))?;
        Ok(PyBorders { inner })
    }

    /// Every border's vertices, one after the other.
    #[getter]
    fn coords<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        to_array(py, self.inner.coords.clone())
    }

    /// Where each border starts in `coords`, and one past the last.
    #[getter]
    fn offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        wide(self.inner.offsets.iter().copied()).into_pyarray(py)
    }

    /// Whether each border is a loop.
    #[getter]
    fn closed<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.inner.closed.clone().into_pyarray(py)
    }

    /// The border of each use, curve after curve.
    #[getter]
    fn use_borders<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        wide(self.inner.uses.iter().map(|&(border, _)| border)).into_pyarray(py)
    }

    /// Whether each use runs its border forward.
    #[getter]
    fn use_forward<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.inner.uses.iter().map(|&(_, forward)| forward).collect::<Vec<bool>>().into_pyarray(py)
    }

    /// Where each curve's uses start, and one past the last curve's.
    #[getter]
    fn use_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        wide(self.inner.use_offsets.iter().copied()).into_pyarray(py)
    }

    /// Whether any vertex is run through more than once (the curves have something to keep shared).
    #[getter]
    fn touches(&self) -> bool {
        self.inner.touches
    }

    /// Whether each curve is in the graph.
    #[getter]
    fn in_graph<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.inner.in_graph.clone().into_pyarray(py)
    }

    /// Every curve rebuilt from the smoothed borders (ragged `smoothed` cut by `offsets`), ragged.
    fn rebuild<'py>(
        &self,
        py: Python<'py>,
        smoothed: PyReadonlyArray2<'py, f64>,
        offsets: PyReadonlyArray1<'py, i64>,
        closed: PyReadonlyArray1<'py, bool>,
    ) -> PyResult<RaggedArrays<'py>> {
        let (smoothed, offsets, closed) = guard(py, || {
            let smoothed = points_of(py, &smoothed)?;
            let offsets = counts(py, &offsets, "offsets")?;
            let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
            Ok((smoothed, offsets, closed))
        })?;
        let (points, cuts) = detached(py, || self.inner.rebuild(smoothed, &offsets, closed))?;
        Ok((to_array(py, points)?, wide(cuts.into_iter()).into_pyarray(py)))
    }
}

/// A part's vertex summary as numpy: `(keys (n, 2), junction (n,), neighbours (n, 4), visits (n,))`.
type SummaryArrays<'py> =
    (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>, Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<i64>>);

/// Segments as an `(n, 4)` array (`x0, y0, x1, y1`), none when not given.
fn segments_of(py: Python<'_>, array: Option<&PyReadonlyArray2<'_, f64>>) -> Result<Vec<[Point; 2]>, Failure> {
    let Some(array) = array else { return Ok(Vec::new()) };
    let flat = array.as_slice().map_err(|_| input_error(py, "segments must be a C-contiguous array".into()))?;
    if array.shape()[1] != 4 {
        return Err(input_error(py, format!("segments must have shape (n, 4), got {:?}", array.shape())));
    }
    Ok(flat.chunks_exact(4).map(|c| [Point::new(c[0], c[1]), Point::new(c[2], c[3])]).collect())
}

/// What one part of a map says of its vertices (`circlecut::vertex_summary`), for
/// `merge_summaries`; `nearby`: the other parts' segments near it, `(n, 4)`; `noded`: whether the
/// whole map is noded (None: as the part alone says).
#[pyfunction]
#[pyo3(signature = (coords, offsets, closed, nearby=None, noded=None))]
fn vertex_summary<'py>(
    py: Python<'py>,
    coords: PyReadonlyArray2<'py, f64>,
    offsets: PyReadonlyArray1<'py, i64>,
    closed: PyReadonlyArray1<'py, bool>,
    nearby: Option<PyReadonlyArray2<'py, f64>>,
    noded: Option<bool>,
) -> PyResult<SummaryArrays<'py>> {
    let (coords, offsets, closed, known) = guard(py, || {
        let coords = points_of(py, &coords)?;
        let offsets = counts(py, &offsets, "offsets")?;
        let closed = closed.as_slice().map_err(|_| input_error(py, "closed must be a contiguous array".into()))?;
        let known = circlecut::Known { nearby: segments_of(py, nearby.as_ref())?, noded, ..Default::default() };
        Ok((coords, offsets, closed, known))
    })?;
    let summary = detached(py, || circlecut::vertex_summary(coords, &offsets, closed, &known))?;
    let n = summary.keys.len();
    let neighbours: Vec<f64> = summary.neighbours.iter().flat_map(|[a, b]| [a.x, a.y, b.x, b.y]).collect();
    Ok((
        to_array(py, summary.keys)?,
        summary.junction.into_pyarray(py),
        neighbours.into_pyarray(py).reshape([n, 4])?,
        summary.visits.iter().map(|&v| i64::from(v)).collect::<Vec<i64>>().into_pyarray(py),
    ))
}

/// Whether a part of a map has a vertex twice or one that ends a `nearby` segment of another part
/// (`circlecut::shares_a_vertex`): the whole map is noded when any part says so.
#[pyfunction]
#[pyo3(signature = (coords, nearby=None))]
fn shares_a_vertex(
    py: Python<'_>,
    coords: PyReadonlyArray2<'_, f64>,
    nearby: Option<PyReadonlyArray2<'_, f64>>,
) -> PyResult<bool> {
    let (coords, nearby) = guard(py, || Ok((points_of(py, &coords)?, segments_of(py, nearby.as_ref())?)))?;
    detached(py, || Ok(circlecut::shares_a_vertex(coords, &nearby)))
}

/// A vertex summary as it comes from Python (`vertex_summary`'s four arrays).
type SummaryInput<'py> =
    (PyReadonlyArray2<'py, f64>, PyReadonlyArray1<'py, bool>, PyReadonlyArray2<'py, f64>, PyReadonlyArray1<'py, i64>);

/// What a part must know of the others, as numpy: its junctions and shared vertices.
type KnownArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// What each part must know of the others (`circlecut::merge_summaries`): per summary given, the
/// `(junctions, shared)` vertices it could not see itself, as `(k, 2)` arrays.
#[pyfunction]
fn merge_summaries<'py>(py: Python<'py>, summaries: Vec<SummaryInput<'py>>) -> PyResult<Vec<KnownArrays<'py>>> {
    let parts = guard(py, || {
        let mut parts = Vec::with_capacity(summaries.len());
        for (part, (keys, junction, neighbours, visits)) in summaries.iter().enumerate() {
            let bad = |what: &str| input_error(py, format!("summary {part}: {what}"));
            let keys = points_of(py, keys)?.to_vec();
            let junction = junction.as_slice().map_err(|_| bad("junction must be a contiguous array"))?.to_vec();
            let flat = neighbours.as_slice().map_err(|_| bad("neighbours must be a contiguous array"))?;
            let visits = visits.as_slice().map_err(|_| bad("visits must be a contiguous array"))?;
            if neighbours.shape()[1] != 4
                || [junction.len(), flat.len() / 4, visits.len()].iter().any(|&n| n != keys.len())
            {
                return Err(bad("needs one junction flag, 4 neighbour coordinates and a visit count per key"));
            }
            let neighbours = flat.chunks_exact(4).map(|c| [Point::new(c[0], c[1]), Point::new(c[2], c[3])]).collect();
            let visits = visits.iter().map(|&v| u32::try_from(v.max(0)).unwrap_or(u32::MAX)).collect();
            parts.push(circlecut::VertexSummary { keys, junction, neighbours, visits });
        }
        Ok(parts)
    })?;
    let known = detached(py, || Ok(circlecut::merge_summaries(&parts)))?;
    known.into_iter().map(|k| Ok((to_array(py, k.junctions)?, to_array(py, k.shared)?))).collect()
}

/// Whole numbers >= 0 from an int64 array, named by `what` and the index when one is negative.
fn counts(py: Python<'_>, array: &PyReadonlyArray1<'_, i64>, what: &str) -> Result<Vec<usize>, Failure> {
    let values = array.as_slice().map_err(|_| input_error(py, format!("{what} must be a contiguous array")))?;
    values
        .iter()
        .enumerate()
        .map(|(i, &o)| usize::try_from(o).map_err(|_| input_error(py, format!("{what}[{i}]: {o} is negative"))))
        .collect()
}

/// Panics on purpose, so that tests can see a panic become `InternalError` (nothing else calls it).
#[pyfunction]
fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    detached(py, || -> Result<(), Error> { panic!("a test of the panic guard") })
}

/// The line `exit_on_interrupt` writes, kept where a signal handler may read it.
#[cfg(unix)]
static INTERRUPTED: std::sync::OnceLock<Box<[u8]>> = std::sync::OnceLock::new();

#[cfg(unix)]
extern "C" fn exit_interrupted(_: libc::c_int) {
    if let Some(line) = INTERRUPTED.get() {
        // SAFETY: write(2) and _exit(2) are async-signal-safe; `line` is initialised and never freed.
        unsafe { libc::write(2, line.as_ptr().cast(), line.len()) };
    }
    // SAFETY: as above; nothing is left to flush or clean up while a command has only read.
    unsafe { libc::_exit(130) };
}

/// Until Python's handler is put back (`signal.signal`), SIGINT writes `line` to stderr and ends
/// the process with status 130 at once, even inside a long call that never returns to Python (the
/// parse of a large JSON file). For a command that has only read so far: nothing is left half
/// done. Returns whether it is in place (not on platforms without POSIX signals).
#[pyfunction]
fn exit_on_interrupt(line: &str) -> bool {
    #[cfg(unix)]
    {
        let _ = INTERRUPTED.set(line.as_bytes().to_vec().into_boxed_slice());
        // SAFETY: a zeroed sigaction is valid; the handler only calls async-signal-safe functions.
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = exit_interrupted as *const () as libc::sighandler_t;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(libc::SIGINT, &action, std::ptr::null_mut()) == 0
        }
    }
    #[cfg(not(unix))]
    {
        let _ = line;
        false
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<PyScheme>()?;
    m.add_class::<PyRequest>()?;
    m.add_class::<PyBorders>()?;
    m.add_class::<PyCollection>()?;
    m.add_function(wrap_pyfunction!(registry, m)?)?;
    m.add_function(wrap_pyfunction!(error_templates, m)?)?;
    m.add_function(wrap_pyfunction!(padded, m)?)?;
    m.add_function(wrap_pyfunction!(thresholds, m)?)?;
    m.add_function(wrap_pyfunction!(simplify, m)?)?;
    m.add_function(wrap_pyfunction!(fit_arcs, m)?)?;
    m.add_function(wrap_pyfunction!(touch_points, m)?)?;
    m.add_function(wrap_pyfunction!(fit_level, m)?)?;
    m.add_function(wrap_pyfunction!(crossings, m)?)?;
    m.add_function(wrap_pyfunction!(smooth_collection, m)?)?;
    m.add("CHUNK_POINTS", circlecut::CHUNK_POINTS)?;
    m.add_function(wrap_pyfunction!(corners, m)?)?;
    m.add_function(wrap_pyfunction!(vertex_summary, m)?)?;
    m.add_function(wrap_pyfunction!(merge_summaries, m)?)?;
    m.add_function(wrap_pyfunction!(shares_a_vertex, m)?)?;
    m.add_function(wrap_pyfunction!(turning_degrees, m)?)?;
    m.add_function(wrap_pyfunction!(level_distance, m)?)?;
    m.add_function(wrap_pyfunction!(exit_on_interrupt, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_test, m)?)?;
    Ok(())
}
