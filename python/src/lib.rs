//! `lmp_rs._lmp_rs`: the native half of the `lmp_rs` Python package. One class, `Instance`,
//! wraps an `lmp_rs::session::Session`; the Python half (`lmp_rs/core.py`) gives it the
//! interface of LAMMPS's `lammps.lammps` (ctypes pointers, numpy views, constants).
//!
//! What crosses the boundary is plain data: numbers, strings, lists, and for the per-atom
//! floating-point arrays the address and shape of lmp-rs's own storage, which the Python half
//! wraps without copying (as LAMMPS's module wraps its pointers: valid until atoms are added,
//! deleted or sorted, or the instance is closed).
use lmp_rs::input::Stop;
use lmp_rs::lammps::Lammps;
use lmp_rs::output::thermo::Val;
use lmp_rs::session::Session;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::IntoPyObjectExt;

create_exception!(
    _lmp_rs,
    LammpsError,
    PyException,
    "An lmp-rs error; the message is LAMMPS's text (ERROR line, Last input line)."
);
create_exception!(
    _lmp_rs,
    LammpsQuit,
    PyException,
    "A `quit` command ended the input; args = (message, exit status)."
);

// LAMMPS's data type, style and type constants (lammps/constants.py)
const LAMMPS_INT: i32 = 0;
const LAMMPS_INT_2D: i32 = 1;
const LAMMPS_DOUBLE: i32 = 2;
const LAMMPS_DOUBLE_2D: i32 = 3;
const LAMMPS_INT64: i32 = 4;
const LAMMPS_STRING: i32 = 6;
const STYLE_GLOBAL: i32 = 0;
const STYLE_ATOM: i32 = 1;
const STYLE_LOCAL: i32 = 2;
const TYPE_SCALAR: i32 = 0;
const TYPE_VECTOR: i32 = 1;
const TYPE_ARRAY: i32 = 2;
const SIZE_VECTOR: i32 = 3;
const SIZE_ROWS: i32 = 4;
const SIZE_COLS: i32 = 5;
const VAR_EQUAL: i32 = 0;
const VAR_ATOM: i32 = 1;
const VAR_VECTOR: i32 = 2;
const VAR_STRING: i32 = 3;

/// Error text with lmp-rs's source locations relative to its repository (`src/x.rs:N`, as
/// the `lmp-rs` program prints them): built as a dependency, `file!()` is absolute.
fn relative(msg: &str) -> String {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../");
    let root = std::path::Path::new(root)
        .canonicalize()
        .map(|p| format!("{}/", p.display()))
        .unwrap_or_default();
    if root.len() > 1 {
        msg.replace(&root, "")
    } else {
        msg.to_string()
    }
}

fn lib_error(msg: String) -> PyErr {
    LammpsError::new_err(format!("ERROR: {}", msg))
}

#[pyclass(unsendable, module = "lmp_rs._lmp_rs")]
struct Instance {
    s: Option<Session>,
}

impl Instance {
    fn session(&mut self) -> PyResult<&mut Session> {
        self.s
            .as_mut()
            .ok_or_else(|| lib_error("the lmp-rs instance is closed".into()))
    }
    fn lmp(&self) -> PyResult<&Lammps> {
        self.s
            .as_ref()
            .map(|s| &s.lmp)
            .ok_or_else(|| lib_error("the lmp-rs instance is closed".into()))
    }
    fn stop(&self, r: Result<(), Stop>) -> PyResult<()> {
        match r {
            Ok(()) => Ok(()),
            Err(Stop::Quit(n)) => Err(LammpsQuit::new_err((format!("quit {}", n), n))),
            Err(Stop::Error(e)) => {
                let msg = match &self.s {
                    Some(s) => s.report(&e),
                    None => e.to_string(),
                };
                Err(LammpsError::new_err(relative(&msg)))
            }
        }
    }
}

fn floats(py: Python<'_>, v: Vec<f64>) -> PyResult<PyObject> {
    v.into_py_any(py)
}

fn val(py: Python<'_>, v: Val) -> PyResult<PyObject> {
    match v {
        Val::I(n) => n.into_py_any(py),
        Val::F(x) => x.into_py_any(py),
    }
}

/// Per-atom values of a compute or fix as rows (one per local atom) of `ncols` columns.
fn peratom_rows(
    ncols: usize,
    col: impl Fn(Option<usize>) -> Option<lmp_rs::error::Result<Vec<f64>>>,
) -> Option<lmp_rs::error::Result<Vec<Vec<f64>>>> {
    let mut cols = Vec::with_capacity(ncols);
    for j in 1..=ncols {
        match col(Some(j))? {
            Ok(c) => cols.push(c),
            Err(e) => return Some(Err(e)),
        }
    }
    let n = cols.first().map_or(0, |c| c.len());
    Some(Ok((0..n)
        .map(|i| cols.iter().map(|c| c[i]).collect())
        .collect()))
}

#[pymethods]
impl Instance {
    #[new]
    fn new(args: Vec<String>) -> PyResult<Self> {
        match Session::open(&args) {
            Ok(s) => Ok(Instance { s: Some(s) }),
            Err(e) => Err(LammpsError::new_err(relative(&e.to_string()))),
        }
    }

    fn command(&mut self, line: &str) -> PyResult<()> {
        let r = self.session()?.command(line);
        self.stop(r)
    }

    fn commands_string(&mut self, text: &str) -> PyResult<()> {
        let r = self.session()?.commands_string(text);
        self.stop(r)
    }

    fn file(&mut self, path: &str) -> PyResult<()> {
        let r = self.session()?.file(path);
        self.stop(r)
    }

    fn close(&mut self) {
        if let Some(mut s) = self.s.take() {
            s.close();
        }
    }

    fn is_open(&self) -> bool {
        self.s.is_some()
    }

    fn flush(&mut self) -> PyResult<()> {
        self.session()?.lmp.console.flush();
        Ok(())
    }

    fn natoms(&self) -> PyResult<f64> {
        // LAMMPS's atom->natoms: updated when atoms are created or deleted, or when thermo
        // output notices lost ones
        Ok(self.lmp()?.atom.natoms_total as f64)
    }

    /// (data type, value) of a global property (LAMMPS `lammps_extract_global`), None when
    /// the name is not one lmp-rs knows.
    fn extract_global(&self, py: Python<'_>, name: &str) -> PyResult<Option<(i32, PyObject)>> {
        let l = self.lmp()?;
        let d = &l.domain;
        let f = |x: f64| -> PyResult<Option<(i32, PyObject)>> {
            Ok(Some((LAMMPS_DOUBLE, x.into_py_any(py)?)))
        };
        let fv = |x: &[f64]| -> PyResult<Option<(i32, PyObject)>> {
            Ok(Some((LAMMPS_DOUBLE, x.to_vec().into_py_any(py)?)))
        };
        let i = |x: i64| -> PyResult<Option<(i32, PyObject)>> {
            Ok(Some((LAMMPS_INT, x.into_py_any(py)?)))
        };
        let i64_ = |x: i64| -> PyResult<Option<(i32, PyObject)>> {
            Ok(Some((LAMMPS_INT64, x.into_py_any(py)?)))
        };
        let s = |x: &str| -> PyResult<Option<(i32, PyObject)>> {
            Ok(Some((LAMMPS_STRING, x.into_py_any(py)?)))
        };
        match name {
            "units" => s(l.units.style),
            "atom_style" => s(l.atom.style_name()),
            "dimension" => i(d.dimension as i64),
            "box_exist" => i(d.box_exist as i64),
            "triclinic" => i(d.triclinic as i64),
            "boxlo" => fv(&d.boxlo),
            "boxhi" => fv(&d.boxhi),
            "boxxlo" => f(d.boxlo[0]),
            "boxxhi" => f(d.boxhi[0]),
            "boxylo" => f(d.boxlo[1]),
            "boxyhi" => f(d.boxhi[1]),
            "boxzlo" => f(d.boxlo[2]),
            "boxzhi" => f(d.boxhi[2]),
            "sublo" => fv(&d.boxlo),
            "subhi" => fv(&d.boxhi),
            "periodicity" => Ok(Some((
                LAMMPS_INT,
                d.periodic
                    .iter()
                    .map(|&p| p as i64)
                    .collect::<Vec<_>>()
                    .into_py_any(py)?,
            ))),
            "xy" => f(d.xy),
            "xz" => f(d.xz),
            "yz" => f(d.yz),
            "xlattice" => f(l.lattice.spacing[0]),
            "ylattice" => f(l.lattice.spacing[1]),
            "zlattice" => f(l.lattice.spacing[2]),
            "natoms" => i64_(l.atom.natoms_total as i64),
            "ntypes" => i(l.atom.ntypes as i64),
            "nlocal" => i(l.atom.nlocal() as i64),
            "nghost" => i(0),
            "nmax" => i(l.atom.nlocal().max(1) as i64),
            "dt" => f(l.update.dt),
            "ntimestep" => i64_(l.update.ntimestep),
            "atime" => f(l.update.atime),
            "atimestep" => i64_(l.update.atimestep),
            "sortfreq" => i(l.atom.sortfreq),
            "nprocs" | "nthreads" => i(1),
            "q_flag" => i(0),
            _ => Ok(None),
        }
    }

    /// A per-atom floating-point property: (address, rows, columns) of lmp-rs's storage,
    /// None when the atom style has no such property.
    fn atom_double(&mut self, name: &str) -> PyResult<Option<(usize, usize, usize)>> {
        let a = &mut self.session()?.lmp.atom;
        if !a.has_attr(name) || a.style.is_none() {
            return Ok(None);
        }
        let three = |v: &mut Vec<[f64; 3]>| Some((v.as_mut_ptr() as usize, v.len(), 3));
        Ok(match name {
            "x" => three(&mut a.x),
            "v" => three(&mut a.v),
            "f" => three(&mut a.f),
            "omega" => three(&mut a.omega),
            "torque" => three(&mut a.torque),
            "radius" => Some((a.radius.as_mut_ptr() as usize, a.radius.len(), 1)),
            "rmass" => Some((a.rmass.as_mut_ptr() as usize, a.rmass.len(), 1)),
            // per-type masses (index 0 unused), atom style atomic only, as in LAMMPS
            "mass" if a.style_name() == "atomic" => {
                Some((a.type_mass.as_mut_ptr() as usize, a.type_mass.len(), 1))
            }
            _ => None,
        })
    }

    /// A per-atom integer property as a copy (LAMMPS's 32-bit layout: `image` packed as
    /// LAMMPS's imageint), None when unknown.
    fn atom_int(&self, name: &str) -> PyResult<Option<Vec<i64>>> {
        let a = &self.lmp()?.atom;
        if a.style.is_none() {
            return Ok(None);
        }
        Ok(match name {
            "id" => Some(a.tag.clone()),
            "type" => Some(a.type_.iter().map(|&t| t as i64).collect()),
            "mask" => Some(a.mask.iter().map(|&m| m as i64).collect()),
            "image" => Some(
                a.image
                    .iter()
                    .map(|im| {
                        let b = |k: usize| ((im[k] + 512) & 1023) as i64;
                        (b(2) << 20) | (b(1) << 10) | b(0)
                    })
                    .collect(),
            ),
            _ => None,
        })
    }

    /// Set a per-atom integer property (`type`, `mask`, `image`) from values in local order.
    fn set_atom_int(&mut self, name: &str, values: Vec<i64>) -> PyResult<()> {
        let a = &mut self.session()?.lmp.atom;
        if values.len() != a.nlocal() {
            return Err(lib_error(format!(
                "set_atom_int(): {} values for {} atoms",
                values.len(),
                a.nlocal()
            )));
        }
        match name {
            "type" => {
                for (&v, t) in values.iter().zip(a.type_.iter_mut()) {
                    if v < 1 || v as usize > a.ntypes {
                        return Err(lib_error(format!("Invalid atom type {}", v)));
                    }
                    *t = v as usize;
                }
                a.sync_type_mass();
            }
            "mask" => {
                for (&v, m) in values.iter().zip(a.mask.iter_mut()) {
                    *m = v as u32;
                }
                a.masks_changed();
            }
            "image" => {
                for (&v, im) in values.iter().zip(a.image.iter_mut()) {
                    let u = |k: u32| (((v >> (10 * k)) & 1023) - 512) as i32;
                    *im = [u(0), u(1), u(2)];
                }
            }
            _ => {
                return Err(lib_error(format!(
                    "scatter_atoms(): lmp-rs cannot set per-atom property {}",
                    name
                )))
            }
        }
        Ok(())
    }

    /// Data of a compute (LAMMPS `lammps_extract_compute`): a float, an int (sizes), a list
    /// (vectors) or a list of rows (arrays).
    fn extract_compute(
        &self,
        py: Python<'_>,
        id: &str,
        style: i32,
        kind: i32,
    ) -> PyResult<PyObject> {
        let l = self.lmp()?;
        let Some(k) = l.modify.find_compute(id) else {
            return Err(lib_error(format!(
                "lammps_extract_compute(): Compute {} does not exist",
                id
            )));
        };
        let c = l.modify.computes[k].clone();
        let no = |what: &str| {
            lib_error(format!(
                "lammps_extract_compute(): Compute {} does not compute {}",
                id, what
            ))
        };
        let run = |e: lmp_rs::error::LmpError| LammpsError::new_err(relative(&e.to_string()));
        match (style, kind) {
            (STYLE_GLOBAL, TYPE_SCALAR) => match c.scalar(l) {
                Some(r) => r.map_err(run)?.into_py_any(py),
                None => Err(no("global scalar")),
            },
            (STYLE_GLOBAL, TYPE_VECTOR) => match c.vector(l) {
                Some(r) => floats(py, r.map_err(run)?),
                None => Err(no("global vector")),
            },
            (STYLE_GLOBAL, SIZE_VECTOR) => match c.vector(l) {
                Some(r) => r.map_err(run)?.len().into_py_any(py),
                None => Err(no("global vector")),
            },
            (STYLE_GLOBAL, TYPE_ARRAY) | (STYLE_GLOBAL, SIZE_ROWS) | (STYLE_GLOBAL, SIZE_COLS) => {
                Err(no("global array"))
            }
            (STYLE_ATOM, TYPE_VECTOR) if c.peratom_cols() == 0 => match c.peratom(l, None) {
                Some(r) => floats(py, r.map_err(run)?),
                None => Err(no("per-atom vector")),
            },
            (STYLE_ATOM, TYPE_VECTOR) => Err(no("per-atom vector")),
            (STYLE_ATOM, TYPE_ARRAY) if c.peratom_cols() > 0 => {
                match peratom_rows(c.peratom_cols(), |j| c.peratom(l, j)) {
                    Some(r) => r.map_err(run)?.into_py_any(py),
                    None => Err(no("per-atom array")),
                }
            }
            (STYLE_ATOM, TYPE_ARRAY) => Err(no("per-atom array")),
            (STYLE_ATOM, SIZE_COLS) => c.peratom_cols().into_py_any(py),
            (STYLE_LOCAL, _) => {
                let rows = match c.local(l) {
                    Some(r) => r.map_err(run)?,
                    None => return Err(no("local data")),
                };
                // a local compute's columns (pair/local: its values) when it has no rows
                let ncols = rows.first().map_or(c.peratom_cols(), |r| r.len());
                match kind {
                    TYPE_SCALAR | SIZE_VECTOR | SIZE_ROWS => rows.len().into_py_any(py),
                    SIZE_COLS => (if ncols == 1 { 0 } else { ncols }).into_py_any(py),
                    TYPE_VECTOR if ncols <= 1 => floats(
                        py,
                        rows.iter()
                            .map(|r| r.first().copied().unwrap_or(0.0))
                            .collect(),
                    ),
                    TYPE_ARRAY if ncols > 1 => rows.into_py_any(py),
                    _ => Err(no("local data of this type")),
                }
            }
            _ => Ok(py.None()),
        }
    }

    /// Data of a fix (LAMMPS `lammps_extract_fix`): global data one element at a time
    /// (`nrow`, `ncol` 0-based), per-atom data whole.
    fn extract_fix(
        &self,
        py: Python<'_>,
        id: &str,
        style: i32,
        kind: i32,
        nrow: usize,
        ncol: usize,
    ) -> PyResult<PyObject> {
        let l = self.lmp()?;
        let Some(k) = l.modify.find_fix(id) else {
            return Err(lib_error(format!(
                "lammps_extract_fix(): Fix {} does not exist",
                id
            )));
        };
        let fx = l.modify.fixes[k].clone();
        let f = fx
            .try_borrow()
            .map_err(|_| lib_error(format!("lammps_extract_fix(): Fix {} is busy", id)))?;
        let no = |what: &str| {
            lib_error(format!(
                "lammps_extract_fix(): Fix {} does not compute {}",
                id, what
            ))
        };
        let run = |e: lmp_rs::error::LmpError| LammpsError::new_err(relative(&e.to_string()));
        match (style, kind) {
            (STYLE_GLOBAL, TYPE_SCALAR) => match f.scalar(l) {
                Some(r) => r.map_err(run)?.into_py_any(py),
                None => Err(no("global scalar")),
            },
            (STYLE_GLOBAL, TYPE_VECTOR) => {
                if f.vector_len() == 0 {
                    return Err(no("global vector"));
                }
                if nrow >= f.vector_len() {
                    return Err(lib_error(format!(
                        "lammps_extract_fix(): Fix {} vector accessed out-of-range",
                        id
                    )));
                }
                match f.vector(l, nrow + 1) {
                    Some(r) => r.map_err(run)?.into_py_any(py),
                    None => Err(no("global vector")),
                }
            }
            (STYLE_GLOBAL, TYPE_ARRAY) => {
                let Some((nr, nc)) = f.array_size() else {
                    return Err(no("global array"));
                };
                if (nr != usize::MAX && nrow >= nr) || ncol >= nc {
                    return Err(lib_error(format!(
                        "lammps_extract_fix(): Fix {} array accessed out-of-range",
                        id
                    )));
                }
                match f.array(l, nrow + 1, ncol + 1) {
                    Some(r) => r.map_err(run)?.into_py_any(py),
                    None => Err(no("global array")),
                }
            }
            (STYLE_GLOBAL, SIZE_VECTOR) => f.vector_len().into_py_any(py),
            (STYLE_GLOBAL, SIZE_ROWS) => f.array_size().map_or(0, |s| s.0).into_py_any(py),
            (STYLE_GLOBAL, SIZE_COLS) => f.array_size().map_or(0, |s| s.1).into_py_any(py),
            (STYLE_ATOM, TYPE_VECTOR) => match f.peratom(l, None) {
                Some(r) => floats(py, r.map_err(run)?),
                None => Err(no("per-atom vector")),
            },
            (STYLE_ATOM, TYPE_ARRAY) | (STYLE_ATOM, SIZE_COLS) => {
                // lmp-rs fixes give per-atom arrays column by column; count the columns
                let mut ncols = 0;
                while ncols < 64 && f.peratom(l, Some(ncols + 1)).is_some() {
                    ncols += 1;
                }
                if kind == SIZE_COLS {
                    return ncols.into_py_any(py);
                }
                if ncols == 0 {
                    return Err(no("per-atom array"));
                }
                match peratom_rows(ncols, |j| f.peratom(l, j)) {
                    Some(r) => r.map_err(run)?.into_py_any(py),
                    None => Err(no("per-atom array")),
                }
            }
            _ => Ok(py.None()),
        }
    }

    /// LAMMPS's `lammps_extract_variable_datatype`: -1 when there is no such variable.
    fn variable_datatype(&self, name: &str) -> PyResult<i32> {
        use lmp_rs::input::variable::Style;
        let l = self.lmp()?;
        Ok(match l.vars.style_of(name) {
            None => -1,
            Some(Style::Equal | Style::Internal | Style::Timer) => VAR_EQUAL,
            Some(Style::Atom | Style::AtomFile) => VAR_ATOM,
            Some(Style::Vector) => VAR_VECTOR,
            Some(_) => VAR_STRING,
        })
    }

    /// Evaluate a variable as `vartype` (LAMMPS `lammps_extract_variable`): a float, a list
    /// (atom-style: one value per local atom, 0 outside `group`; vector-style) or a string.
    #[pyo3(signature = (name, group=None, vartype=None))]
    fn extract_variable(
        &self,
        py: Python<'_>,
        name: &str,
        group: Option<&str>,
        vartype: Option<i32>,
    ) -> PyResult<PyObject> {
        let vt = match vartype {
            Some(v) => v,
            None => self.variable_datatype(name)?,
        };
        let l = self.lmp()?;
        if !l.vars.exists(name) {
            return Err(lib_error(format!(
                "lammps_extract_variable(): Variable {} does not exist",
                name
            )));
        }
        let run = |e: lmp_rs::error::LmpError| LammpsError::new_err(relative(&e.to_string()));
        match vt {
            VAR_EQUAL => l.vars.compute_equal(name, l).map_err(run)?.into_py_any(py),
            VAR_ATOM => {
                let bit = l.groups.bit(group.unwrap_or("all")).map_err(run)?;
                let mask: Vec<bool> = l.atom.mask.iter().map(|m| m & bit != 0).collect();
                floats(py, l.vars.compute_atom(name, l, Some(&mask)).map_err(run)?)
            }
            VAR_VECTOR => floats(py, l.vars.compute_vector(name, l).map_err(run)?),
            VAR_STRING => l.vars.retrieve(name, l).map_err(run)?.into_py_any(py),
            _ => Ok(py.None()),
        }
    }

    /// Value of a thermo keyword now (LAMMPS `lammps_get_thermo`).
    fn get_thermo(&self, name: &str) -> PyResult<Option<f64>> {
        let l = self.lmp()?;
        match lmp_rs::output::keyword_value(l, name) {
            None => Ok(None),
            Some(Err(e)) => Err(LammpsError::new_err(relative(&e.to_string()))),
            Some(Ok(Val::I(n))) => Ok(Some(n as f64)),
            Some(Ok(Val::F(x))) => Ok(Some(x)),
        }
    }

    /// (step, [(column name, value)]) of the last thermo row, None before the first.
    #[allow(clippy::type_complexity)]
    fn last_thermo(&self, py: Python<'_>) -> PyResult<Option<(i64, Vec<(String, PyObject)>)>> {
        let l = self.lmp()?;
        let (Some(step), Some(row)) = (l.output.thermo_step, l.output.last_row.as_ref()) else {
            return Ok(None);
        };
        let names = &l.output.thermo.names;
        let mut out = Vec::with_capacity(row.len());
        for (n, v) in names.iter().zip(row.iter()) {
            out.push((n.clone(), val(py, *v)?));
        }
        Ok(Some((step, out)))
    }

    /// LAMMPS `lammps_set_string_variable`: 0 on success, -1 when there is no string-style
    /// variable `name`.
    fn set_string_variable(&mut self, name: &str, value: &str) -> PyResult<i32> {
        use lmp_rs::input::variable::Style;
        let s = self.session()?;
        if s.lmp.vars.style_of(name) != Some(Style::String) {
            return Ok(-1);
        }
        let words = [name.to_string(), "string".to_string(), value.to_string()];
        let mut vars = std::mem::take(&mut s.lmp.vars);
        let r = vars.command(&words, &s.lmp, &mut |_| {});
        s.lmp.vars = vars;
        Ok(if r.is_ok() { 0 } else { -1 })
    }

    /// LAMMPS `lammps_set_internal_variable`: 0 on success, -1 when `name` exists with
    /// another style.
    fn set_internal_variable(&mut self, name: &str, value: f64) -> PyResult<i32> {
        use lmp_rs::input::variable::Style;
        let s = self.session()?;
        match s.lmp.vars.style_of(name) {
            Some(Style::Internal) | None => {}
            Some(_) => return Ok(-1),
        }
        Ok(if s.lmp.vars.internal_set(name, value).is_ok() {
            0
        } else {
            -1
        })
    }

    /// Evaluate an equal-style formula (LAMMPS `lammps_eval`).
    fn eval(&self, expr: &str) -> PyResult<f64> {
        let l = self.lmp()?;
        l.vars
            .evaluate(expr, None, l)
            .map_err(|e| LammpsError::new_err(relative(&e.to_string())))
    }

    /// `$` substitution of a line (LAMMPS `lammps_expand`).
    fn expand(&self, line: &str) -> PyResult<String> {
        let l = self.lmp()?;
        lmp_rs::input::subst::substitute(line, &l.vars, l, None)
            .map_err(|e| LammpsError::new_err(relative(&e.to_string())))
    }
}

#[pymodule]
fn _lmp_rs(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Instance>()?;
    m.add("LammpsError", m.py().get_type::<LammpsError>())?;
    m.add("LammpsQuit", m.py().get_type::<LammpsQuit>())?;
    m.add("BANNER", lmp_rs::session::BANNER)?;
    m.add("LAMMPS_VERSION", lmp_rs::session::LAMMPS_VERSION)?;
    m.add("VERSION", lmp_rs::session::VERSION)?;
    let _ = (LAMMPS_INT_2D, LAMMPS_DOUBLE_2D);
    Ok(())
}
