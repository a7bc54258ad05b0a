//! `trackride._trackride`, the native half of the `trackride` Python package (python/trackride
//! holds the Python half: the public functions, their docstrings, the result classes and stubs).
//!
//! Thin on purpose: it converts arguments and results between Python and the scenario crate,
//! releases the GIL while the model runs, and turns [`scenario::Error`] into Python exceptions
//! carrying the CLI's one-line message. Everything else (loading, checking, stepping, reports) is
//! the scenario crate's, so Python gets the same numbers as `trackride`.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use scenario::reports::{self, ComfortOptions, SeatRecord};
use scenario::sweep::{self, Column, Kind, Outcome, Run, Spec};
use scenario::{ColumnRecorder, Loaded, SampleSink, Session};
use serde_json::Value;
use toml_edit::{Array, ArrayOfTables, DocumentMut, Item, Table, Value as TomlValue};

pyo3::create_exception!(
    trackride,
    ScenarioError,
    PyValueError,
    "Bad input: a scenario, sweep spec, vehicle or signal that is refused (the CLI's exit code 2). The message is the CLI's one line, naming the file line and key."
);
pyo3::create_exception!(
    trackride,
    RunError,
    PyRuntimeError,
    "A run that failed while stepping (divergence, non-finite output; the CLI's exit code 1)."
);

/// What a scenario or sweep spec given as nested dicts is called in messages.
const DICT_NAME: &str = "<dict>";

/// A message about a source given as dicts, without the line: the lines are those of the TOML the
/// dicts were written out as, which the user never sees.
fn without_dict_lines(name: &str, err: scenario::Error) -> scenario::Error {
    if name == DICT_NAME {
        err.without_line(name)
    } else {
        err
    }
}

/// The Python exception for a scenario-crate error.
fn py_err(err: scenario::Error) -> PyErr {
    match err {
        scenario::Error::Invalid(message) => ScenarioError::new_err(message),
        scenario::Error::Failed(message) => RunError::new_err(message),
    }
}

/// A JSON value as plain Python objects: dict, list, str, int, float, bool, None.
fn json_to_py<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(n) if n.is_f64() => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN)).into_any(),
        },
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(json_to_py(py, item)?)?;
            }
            list.into_any()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (key, item) in map {
                dict.set_item(key, json_to_py(py, item)?)?;
            }
            dict.into_any()
        }
    })
}

/// A Python value as TOML: a dict is a table (a list of dicts an array of tables), a list, a
/// tuple or a numpy array an array, a path its text; `path` (the key path so far) names the value in errors.
/// Tables keep the dicts' order, which is the order a sweep spec's keys vary in, as a file's
/// lines are.
fn py_to_toml(value: &Bound<'_, PyAny>, path: &str) -> PyResult<Item> {
    let at = |what: &str| dict_error(path, what);
    let scalar = |v: TomlValue| Ok(Item::Value(v));
    if value.is_instance_of::<PyBool>() {
        return scalar(value.extract::<bool>()?.into());
    }
    if value.is_instance_of::<PyInt>() {
        let i: i64 = value.extract().map_err(|_| at("integer out of range"))?;
        return scalar(i.into());
    }
    if value.is_instance_of::<PyFloat>() {
        return scalar(value.extract::<f64>()?.into());
    }
    if value.is_instance_of::<PyString>() {
        return scalar(value.extract::<String>()?.into());
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        return Ok(Item::Table(py_to_table(dict, path)?));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = value.try_iter()?.collect::<PyResult<_>>()?;
        let items = items
            .iter()
            .enumerate()
            .map(|(i, item)| py_to_toml(item, &format!("{path}[{i}]")))
            .collect::<PyResult<Vec<Item>>>()?;
        if !items.is_empty() && items.iter().all(Item::is_table) {
            let tables = items.into_iter().filter_map(|item| item.into_table().ok());
            return Ok(Item::ArrayOfTables(tables.collect::<ArrayOfTables>()));
        }
        // a table inside a mixed list is written inline
        let values = items.into_iter().filter_map(|item| item.into_value().ok());
        return scalar(TomlValue::Array(values.collect::<Array>()));
    }
    if value.is_none() {
        return Err(at("None has no TOML form (leave the key out for its default)"));
    }
    // paths (`pathlib.Path` for a vehicle or terrain file) as their text
    if value.hasattr("__fspath__")? {
        return py_to_toml(&value.call_method0("__fspath__")?, path);
    }
    // numpy arrays (`np.linspace` for a grid) as the lists they hold
    if value.hasattr("tolist")? && value.hasattr("ndim")? {
        return py_to_toml(&value.call_method0("tolist")?, path);
    }
    // numpy integers are integers (`__index__`), other numbers floats
    if value.hasattr("__index__")? {
        let i: i64 = value.extract().map_err(|_| at("integer out of range"))?;
        return scalar(i.into());
    }
    if let Ok(f) = value.extract::<f64>() {
        return scalar(f.into());
    }
    let type_name = value.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string());
    Err(at(&format!("a {type_name} has no TOML form (use numbers, strings, booleans, lists and dicts)")))
}

/// Bad input in a dict, at key path `path` (the whole scenario at the top).
fn dict_error(path: &str, what: &str) -> PyErr {
    let key = if path.is_empty() { "scenario" } else { path };
    ScenarioError::new_err(format!("{DICT_NAME}: {key}: {what}"))
}

/// A dict as a TOML table, in the dict's order.
fn py_to_table(dict: &Bound<'_, PyDict>, path: &str) -> PyResult<Table> {
    let mut table = Table::new();
    for (key, item) in dict.iter() {
        let key: String = key.extract().map_err(|_| {
            let key = key.repr().map_or_else(|_| "?".to_string(), |r| r.to_string());
            dict_error(path, &format!("key {key} is not a string"))
        })?;
        let inner = if path.is_empty() { key.clone() } else { format!("{path}.{key}") };
        table.insert(&key, py_to_toml(&item, &inner)?);
    }
    Ok(table)
}

/// A scenario or sweep spec given as nested dicts, as TOML text.
#[pyfunction]
fn dict_to_toml(mapping: &Bound<'_, PyDict>) -> PyResult<String> {
    Ok(DocumentMut::from(py_to_table(mapping, "")?).to_string())
}

fn samples(array: &PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<Vec<f64>> {
    Ok(array.as_slice().map_err(|e| PyValueError::new_err(format!("{name}: {e}")))?.to_vec())
}

/// The comfort report of `trackride comfort --json` for float64 arrays (the Python wrapper
/// converts its arguments).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (t, ax, ay, az, posture, wx, wy, wz, exposure_h, subtract_first_sample))]
fn comfort<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<'py, f64>,
    ax: PyReadonlyArray1<'py, f64>,
    ay: PyReadonlyArray1<'py, f64>,
    az: PyReadonlyArray1<'py, f64>,
    posture: &str,
    wx: Option<PyReadonlyArray1<'py, f64>>,
    wy: Option<PyReadonlyArray1<'py, f64>>,
    wz: Option<PyReadonlyArray1<'py, f64>>,
    exposure_h: f64,
    subtract_first_sample: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let name = "comfort";
    let posture = reports::posture("posture", posture).map_err(py_err)?;
    let exposure_h = reports::exposure_h("exposure_h", exposure_h).map_err(py_err)?;
    let [t, ax, ay, az] = [("t", &t), ("ax", &ax), ("ay", &ay), ("az", &az)].map(|(n, a)| samples(a, n));
    let (t, ax, ay, az) = (t?, ax?, ay?, az?);
    let rotation = match (wx, wy, wz) {
        (None, None, None) => None,
        (Some(wx), Some(wy), Some(wz)) => {
            Some([samples(&wx, "wx")?, samples(&wy, "wy")?, samples(&wz, "wz")?])
        }
        _ => return Err(ScenarioError::new_err("wx, wy, wz: give all three angular velocities or none")),
    };
    if let Some(other) = [&ax, &ay, &az].iter().map(|c| c.len()).find(|&len| len != t.len()) {
        return Err(ScenarioError::new_err(format!(
            "{name}: the signals differ in length ({other} samples, t has {})",
            t.len()
        )));
    }
    let report = py.detach(|| {
        let rate_hz = reports::sample_rate(name, "t", &t)?;
        let rate_hz = reports::rate("t", rate_hz)?;
        let record = SeatRecord {
            name,
            rate_hz,
            accelerations: [&ax, &ay, &az],
            angular_velocities: rotation.as_ref().map(|[x, y, z]| [x.as_slice(), y.as_slice(), z.as_slice()]),
        };
        reports::comfort_json(&record, &ComfortOptions { posture, exposure_h, subtract_first_sample })
    });
    json_to_py(py, &report.map_err(py_err)?)
}

/// The modes of `trackride modes --json`: `vehicle` is a preset name or the path of a vehicle
/// file (str or os.PathLike).
#[pyfunction]
#[pyo3(signature = (vehicle, speed_kmh=0.0))]
fn modes<'py>(py: Python<'py>, vehicle: &Bound<'py, PyAny>, speed_kmh: f64) -> PyResult<Bound<'py, PyAny>> {
    let speed_kmh = reports::speed_kmh("speed_kmh", speed_kmh).map_err(py_err)?;
    let preset: Option<String> =
        if vehicle.is_instance_of::<PyString>() { Some(vehicle.extract()?) } else { None };
    let (label, params) = match preset {
        Some(name) if vehicle::presets::by_name(&name).is_some() || !PathBuf::from(&name).is_file() => {
            (name.clone(), scenario::model::vehicle_preset("vehicle", &name).map_err(py_err)?)
        }
        _ => {
            let path: PathBuf = vehicle.extract().map_err(|_| {
                ScenarioError::new_err("vehicle: expected a preset name or the path of a vehicle file")
            })?;
            (path.display().to_string(), scenario::model::read_vehicle_file(&path).map_err(py_err)?)
        }
    };
    let modes = py.detach(|| reports::modes(&label, &params, speed_kmh)).map_err(py_err)?;
    json_to_py(py, &reports::modes_json(&modes))
}

/// A scenario from where the Python `Scenario` says it comes from: `kind` is `builtin`, `file`
/// (`payload` the path) or `text` (`payload` the TOML, called `name` in messages, relative paths
/// read from `base_dir`).
fn load(kind: &str, payload: &str, name: &str, base_dir: &str) -> scenario::Result<Loaded> {
    match kind {
        "builtin" => Loaded::builtin(),
        "file" => Loaded::from_file(Path::new(payload)),
        "text" => {
            Loaded::from_text(name, payload, PathBuf::from(base_dir)).map_err(|e| without_dict_lines(name, e))
        }
        other => Err(scenario::Error::invalid(format!("scenario: unknown source kind '{other}'"))),
    }
}

/// Reads and checks a scenario (the GIL released); raises ScenarioError with the CLI's message.
#[pyfunction]
fn check_scenario(py: Python<'_>, kind: &str, payload: &str, name: &str, base_dir: &str) -> PyResult<()> {
    py.detach(|| load(kind, payload, name, base_dir).map(|_| ())).map_err(py_err)
}

type Timeseries = Option<(Vec<String>, Vec<Vec<f64>>)>;

/// Ctrl-C during a run: every [`scenario::PROGRESS_EVERY`] steps the GIL is taken for a moment to
/// run Python's signal handlers; when one raises (KeyboardInterrupt), the run stops at its next
/// row and the exception is raised in place of its result.
#[derive(Default)]
struct Interrupt {
    raised: RefCell<Option<PyErr>>,
}

impl Interrupt {
    fn check(&self) {
        if self.raised.borrow().is_some() {
            return;
        }
        if let Err(raised) = Python::attach(|py| py.check_signals()) {
            *self.raised.borrow_mut() = Some(raised);
        }
    }

    fn sink(&self) -> StopOnInterrupt<'_> {
        StopOnInterrupt(self)
    }
}

/// The sink that ends a run once [`Interrupt::check`] saw a signal handler raise.
struct StopOnInterrupt<'a>(&'a Interrupt);

impl SampleSink for StopOnInterrupt<'_> {
    fn push_row(&mut self, _row: &[f64]) -> std::result::Result<(), String> {
        if self.0.raised.borrow().is_some() {
            Err("interrupted".to_string())
        } else {
            Ok(())
        }
    }
}

/// Runs a scenario with the GIL released: `(summary, timeseries)`, the summary.json dict and the
/// columns by name as float64 arrays (the vectors handed to numpy, not copied), or `None`
/// without `timeseries`.
#[pyfunction]
fn run<'py>(
    py: Python<'py>,
    kind: &str,
    payload: &str,
    name: &str,
    base_dir: &str,
    timeseries: bool,
) -> PyResult<(Bound<'py, PyAny>, Option<Bound<'py, PyDict>>)> {
    let (result, interrupted) = py.detach(|| {
        let interrupt = Interrupt::default();
        let result = (|| -> scenario::Result<(Value, Timeseries)> {
            let mut session = Session::new(load(kind, payload, name, base_dir)?)?;
            let mut stop = interrupt.sink();
            let mut progress = |_| interrupt.check();
            if !timeseries {
                return Ok((session.run_with_summary(&mut [&mut stop], &mut progress)?, None));
            }
            let rows = usize::try_from(session.timing().rows).unwrap_or(0);
            let names = session.columns().to_vec();
            let mut sink = ColumnRecorder::new(names.len(), rows);
            let summary = session.run_with_summary(&mut [&mut stop, &mut sink], &mut progress)?;
            Ok((summary, Some((names, sink.columns))))
        })();
        (result, interrupt.raised.into_inner())
    });
    if let Some(raised) = interrupted {
        return Err(raised);
    }
    let (summary, columns) = result.map_err(py_err)?;
    let summary = json_to_py(py, &summary)?;
    let columns = match columns {
        None => None,
        Some((names, data)) => {
            let dict = PyDict::new(py);
            for (name, values) in names.into_iter().zip(data) {
                dict.set_item(name, PyArray1::from_vec(py, values))?;
            }
            Some(dict)
        }
    };
    Ok((summary, columns))
}

fn value_to_py<'py>(py: Python<'py>, value: &sweep::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        sweep::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        sweep::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        sweep::Value::Text(s) => PyString::new(py, s).into_any(),
        sweep::Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
    })
}

fn value_from_py(value: &Bound<'_, PyAny>) -> PyResult<sweep::Value> {
    Ok(if value.is_instance_of::<PyBool>() {
        sweep::Value::Bool(value.extract()?)
    } else if value.is_instance_of::<PyInt>() {
        sweep::Value::Integer(value.extract()?)
    } else if value.is_instance_of::<PyString>() {
        sweep::Value::Text(value.extract()?)
    } else {
        sweep::Value::Float(value.extract()?)
    })
}

/// An outcome as the Python `SweepOutcome` fields: `(index, values, metrics, error)`, metrics a
/// list of `(name, value)` or `None` when the run failed.
fn outcome_to_py<'py>(py: Python<'py>, outcome: &Outcome) -> PyResult<Bound<'py, PyTuple>> {
    let values = PyList::empty(py);
    for value in &outcome.values {
        values.append(value_to_py(py, value)?)?;
    }
    let (metrics, error) = match &outcome.result {
        Ok(leaves) => (Some(leaves.clone()), None),
        Err(message) => (None, Some(message.clone())),
    };
    (outcome.index, values, metrics, error).into_pyobject(py)
}

/// `(index, values, metrics, error)` as Python gives them.
type OutcomeFields<'py> = (usize, Vec<Bound<'py, PyAny>>, Option<Vec<(String, f64)>>, Option<String>);

fn outcome_from_py(item: &Bound<'_, PyAny>) -> PyResult<Outcome> {
    let (index, values, metrics, error): OutcomeFields<'_> = item.extract().map_err(|_| {
        PyValueError::new_err("outcomes: expected SweepOutcome tuples (index, values, metrics, error)")
    })?;
    let values = values.iter().map(value_from_py).collect::<PyResult<_>>()?;
    let result = match (metrics, error) {
        (_, Some(message)) => Err(message),
        (Some(leaves), None) => Ok(leaves),
        (None, None) => {
            return Err(PyValueError::new_err("outcomes: an outcome has neither metrics nor error"))
        }
    };
    Ok(Outcome { index, values, result })
}

/// A checked sweep spec and its runs (every run's scenario built and checked), shared by the
/// Python `SweepSpec`, `SweepRun` and `sweep`.
#[pyclass(frozen, module = "trackride._trackride")]
struct SweepPlan {
    varied: Vec<String>,
    kinds: Vec<Kind>,
    runs: Vec<Run>,
}

impl SweepPlan {
    fn get(&self, index: usize) -> PyResult<&Run> {
        self.runs.get(index).ok_or_else(|| {
            pyo3::exceptions::PyIndexError::new_err(format!(
                "run {index}: the sweep has {} runs",
                self.runs.len()
            ))
        })
    }
}

#[pymethods]
impl SweepPlan {
    /// Reads and checks a sweep spec (`kind`, `payload`, `name` and `base_dir` as for a scenario).
    #[new]
    fn new(py: Python<'_>, kind: &str, payload: &str, name: &str, base_dir: &str) -> PyResult<Self> {
        py.detach(|| -> scenario::Result<Self> {
            let spec = match kind {
                "file" => Spec::from_file(Path::new(payload))?,
                "text" => Spec::from_text(name, payload, PathBuf::from(base_dir))
                    .map_err(|e| without_dict_lines(name, e))?,
                other => {
                    return Err(scenario::Error::invalid(format!("spec: unknown source kind '{other}'")))
                }
            };
            let runs = spec.runs().map_err(|e| without_dict_lines(name, e))?;
            Ok(Self { varied: spec.varied(), kinds: spec.varied_kinds(), runs })
        })
        .map_err(py_err)
    }

    /// The varied keys, in column order.
    #[getter]
    fn varied(&self) -> Vec<String> {
        self.varied.clone()
    }

    fn __len__(&self) -> usize {
        self.runs.len()
    }

    /// The varied keys' values in run `index`.
    fn values<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for value in &self.get(index)?.values {
            list.append(value_to_py(py, value)?)?;
        }
        Ok(list)
    }

    /// Runs run `index` (the GIL released) to its outcome tuple.
    fn run<'py>(&self, py: Python<'py>, index: usize) -> PyResult<Bound<'py, PyTuple>> {
        let run = self.get(index)?;
        let outcome = py.detach(|| sweep::run_one(run, None));
        outcome_to_py(py, &outcome)
    }

    /// Runs every run, or shard `(i, n)`'s (1-based: the runs with index % n == i - 1, as
    /// `--shard I/N`), on `jobs` threads (default: all cores), the GIL released; outcome tuples in
    /// run order.
    #[pyo3(signature = (jobs=None, shard=None))]
    fn run_all<'py>(
        &self,
        py: Python<'py>,
        jobs: Option<usize>,
        shard: Option<(usize, usize)>,
    ) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        if jobs == Some(0) {
            return Err(ScenarioError::new_err("jobs: must be at least 1"));
        }
        let runs = match shard {
            Some((i, n)) if n >= 1 && (1..=n).contains(&i) => sweep::shard(self.runs.clone(), i, n),
            Some((i, n)) => {
                return Err(ScenarioError::new_err(format!(
                    "shard: expected (I, N) with 1 <= I <= N, got ({i}, {n})"
                )))
            }
            None => self.runs.clone(),
        };
        let outcomes =
            py.detach(|| sweep::run_all_on(&runs, jobs, None, &|_| {})).map_err(RunError::new_err)?;
        outcomes.iter().map(|o| outcome_to_py(py, o)).collect()
    }

    /// The results table of `outcomes` (outcome tuples, any order): `[(name, type, values)]`
    /// with type `int64`, `float64` or `string` and `None` for nulls, rows in run order, the
    /// columns `trackride sweep` writes.
    fn table<'py>(&self, py: Python<'py>, outcomes: Vec<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyList>> {
        let mut outcomes: Vec<Outcome> = outcomes.iter().map(outcome_from_py).collect::<PyResult<_>>()?;
        outcomes.sort_by_key(|o| o.index);
        if let Some(o) = outcomes.iter().find(|o| o.values.len() != self.varied.len()) {
            return Err(PyValueError::new_err(format!(
                "outcomes: run {} has {} values, the sweep varies {} keys",
                o.index,
                o.values.len(),
                self.varied.len()
            )));
        }
        let columns = sweep::table(&self.varied, &self.kinds, &outcomes);
        let list = PyList::empty(py);
        for (name, column) in columns {
            let item = match column {
                Column::Integer(values) => (name, "int64", values.into_pyobject(py)?.into_any()),
                Column::Float(values) => (name, "float64", values.into_pyobject(py)?.into_any()),
                Column::Text(values) => (name, "string", values.into_pyobject(py)?.into_any()),
            };
            list.append(item)?;
        }
        Ok(list)
    }
}

/// The names of the vehicle presets.
#[pyfunction]
fn vehicle_presets() -> Vec<&'static str> {
    vehicle::presets::NAMES.to_vec()
}

#[pymodule]
fn _trackride(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DICT_NAME", DICT_NAME)?;
    m.add_function(wrap_pyfunction!(dict_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(comfort, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_presets, m)?)?;
    m.add_function(wrap_pyfunction!(check_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_class::<SweepPlan>()?;
    Ok(())
}
