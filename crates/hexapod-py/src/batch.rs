//! Rows in, rows out: the arrays a call takes, checked for dtype and shape
//! with errors that name the argument; the rows run on all cores (a chunk
//! of rows per task, each with its own `Data`) outside the GIL; a row that
//! fails is NaN with its error kept, the first one reported.

use hexapod_core::{Data, Model};
use numpy::ndarray::{Array, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::sync::Mutex;

use crate::errors::Kind;

/// Rows per task: below it a call runs on the calling thread alone.
const CHUNK: usize = 2048;

/// An argument's rows, row-major, `width` numbers each.
pub struct Rows {
    pub values: Vec<f64>,
    pub n: usize,
    pub width: usize,
    /// Given as one row (1-D): the results are 1-D too.
    pub single: bool,
}

impl Rows {
    /// Row `i`.
    #[inline]
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.width..(i + 1) * self.width]
    }
}

/// `obj` as rows of `width` float64: an array of shape `(N, width)` or
/// `(width,)`, or a (nested) list numpy turns into one.
pub fn rows(py: Python<'_>, name: &str, obj: &Bound<'_, PyAny>, width: usize) -> PyResult<Rows> {
    let array = if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        a.clone()
    } else if let Ok(u) = obj.cast::<numpy::PyUntypedArray>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an array of float64, got dtype {}",
            u.dtype()
        )));
    } else {
        let np = py.import("numpy")?;
        let converted = np.call_method1("asarray", (obj, "float64")).map_err(|e| {
            PyTypeError::new_err(format!("{name}: expected an array of float64 ({e})"))
        })?;
        converted.cast_into::<PyArrayDyn<f64>>()?
    };
    let shape = array.shape().to_vec();
    let (n, single) = match shape.as_slice() {
        [w] if *w == width => (1, true),
        [n, w] if *w == width => (*n, false),
        _ => {
            return Err(PyValueError::new_err(format!(
                "{name}: expected shape (N, {width}) or ({width},), got {}",
                show_shape(&shape)
            )))
        }
    };
    let ro = array.readonly();
    let values = match ro.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => ro.as_array().iter().copied().collect(),
    };
    Ok(Rows {
        values,
        n,
        width,
        single,
    })
}

fn show_shape(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// The row count of several arguments, which must agree.
pub fn same_n(args: &[(&str, &Rows)]) -> PyResult<(usize, bool)> {
    let (first, r) = args[0];
    for (name, other) in &args[1..] {
        if other.n != r.n {
            return Err(PyValueError::new_err(format!(
                "{name} has {} rows, {first} {}: give one row of each per pose",
                other.n, r.n
            )));
        }
    }
    Ok((r.n, args.iter().all(|(_, r)| r.single)))
}

/// Every argument's rows (name, object, width), checked to have one row
/// count: the rows, that count, and whether all were given as single rows.
pub fn all_rows<const K: usize>(
    py: Python<'_>,
    args: [(&str, &Bound<'_, PyAny>, usize); K],
) -> PyResult<([Rows; K], usize, bool)> {
    let mut parsed = Vec::with_capacity(K);
    for (name, obj, width) in args {
        parsed.push(rows(py, name, obj, width)?);
    }
    let named: Vec<(&str, &Rows)> = args.iter().map(|a| a.0).zip(parsed.iter()).collect();
    let (n, single) = same_n(&named)?;
    let parsed: [Rows; K] = parsed
        .try_into()
        .unwrap_or_else(|_| unreachable!("K rows for K arguments"));
    Ok((parsed, n, single))
}

/// Why a row failed.
#[derive(Debug, Clone)]
pub struct RowError {
    pub kind: Kind,
    pub message: String,
}

impl RowError {
    pub fn new(kind: Kind, message: impl Into<String>) -> Self {
        RowError {
            kind,
            message: message.into(),
        }
    }
}

/// What a batch gives back: `width` numbers per row (NaN where it failed),
/// whether each row succeeded, and the first failure.
pub struct Done {
    pub out: Vec<f64>,
    pub ok: Vec<bool>,
    pub first: Option<(usize, RowError)>,
    pub n: usize,
    pub width: usize,
}

/// Run `f(data, i, out_row)` for rows `0..n`; `scratch` serves a small batch.
pub fn run<F>(
    py: Python<'_>,
    model: &Model,
    scratch: &Mutex<Data>,
    n: usize,
    width: usize,
    f: F,
) -> Done
where
    F: Fn(&mut Data, usize, &mut [f64]) -> Result<(), RowError> + Sync,
{
    py.detach(|| {
        let mut out = vec![f64::NAN; n * width];
        let mut ok = vec![false; n];
        let first: Mutex<Option<(usize, RowError)>> = Mutex::new(None);
        let one = |data: &mut Data, i: usize, o: &mut [f64], k: &mut bool| {
            let result = f(data, i, o).and_then(|()| {
                if o.iter().all(|x| x.is_finite()) {
                    Ok(())
                } else {
                    Err(RowError::new(
                        Kind::Overflow,
                        "the result is not finite: the inputs overflow floating point",
                    ))
                }
            });
            match result {
                Ok(()) => *k = true,
                Err(e) => {
                    o.fill(f64::NAN);
                    let mut g = first.lock().expect("no panic under the lock");
                    if g.as_ref().is_none_or(|(j, _)| i < *j) {
                        *g = Some((i, e));
                    }
                }
            }
        };
        if n <= CHUNK {
            let mut data = scratch.lock().expect("no panic under the lock");
            for (i, (o, k)) in out.chunks_mut(width.max(1)).zip(ok.iter_mut()).enumerate() {
                one(&mut data, i, o, k);
            }
        } else {
            out.par_chunks_mut(CHUNK * width)
                .zip(ok.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each(|(c, (o, k))| {
                    let mut data = model.make_data();
                    for (j, (o, k)) in o.chunks_mut(width).zip(k.iter_mut()).enumerate() {
                        one(&mut data, c * CHUNK + j, o, k);
                    }
                });
        }
        Done {
            out,
            ok,
            first: first.into_inner().expect("no panic under the lock"),
            n,
            width,
        }
    })
}

impl Done {
    /// Columns `from..to` of every row as an array of shape `(N, to − from)`
    /// (or `(to − from,)` for a single row), reshaped to `shape` per row
    /// when given.
    pub fn array<'py>(
        &self,
        py: Python<'py>,
        from: usize,
        to: usize,
        single: bool,
        shape: &[usize],
    ) -> Bound<'py, PyArrayDyn<f64>> {
        let w = to - from;
        let mut v = Vec::with_capacity(self.n * w);
        for i in 0..self.n {
            v.extend_from_slice(&self.out[i * self.width + from..i * self.width + to]);
        }
        let per_row: Vec<usize> = if shape.is_empty() {
            vec![w]
        } else {
            shape.to_vec()
        };
        let dims: Vec<usize> = if single {
            per_row
        } else {
            std::iter::once(self.n).chain(per_row).collect()
        };
        Array::from_shape_vec(IxDyn(&dims), v)
            .expect("the shape holds the rows")
            .into_pyarray(py)
    }

    /// Whether each row succeeded, as a bool array (a bool for a single row).
    pub fn mask<'py>(&self, py: Python<'py>, single: bool) -> PyResult<Bound<'py, PyAny>> {
        if single {
            return Ok(self.ok[0].into_pyobject(py)?.to_owned().into_any());
        }
        Ok(Array::from_shape_vec(IxDyn(&[self.n]), self.ok.clone())
            .expect("a bool per row")
            .into_pyarray(py)
            .into_any())
    }
}

/// A finite row, or an error naming the argument and the element.
pub fn finite(name: &str, row: &[f64]) -> Result<(), RowError> {
    match row.iter().position(|x| !x.is_finite()) {
        Some(j) => Err(RowError::new(
            Kind::Input,
            format!("{name}[{j}] is {}: expected a finite number", row[j]),
        )),
        None => Ok(()),
    }
}
