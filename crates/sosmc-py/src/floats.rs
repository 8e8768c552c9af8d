//! Numbers across the boundary: f64 blocks as `bytes` (numpy reads them with
//! `numpy.frombuffer`, no copy on its side and no per-element conversion), and
//! a fixed number of floats from whatever a user's code returns.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

/// `values` as native-endian f64 bytes (the layout of a C-ordered float64 array).
pub fn f64_bytes<'py>(py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyBytes>> {
    PyBytes::new_with(py, values.len() * 8, |b| {
        for (dst, v) in b.chunks_exact_mut(8).zip(values) {
            dst.copy_from_slice(&v.to_ne_bytes());
        }
        Ok(())
    })
}

/// Rows of `W` f64 each, as one C-ordered (rows, W) block of bytes.
pub fn rows_bytes<'py, const W: usize>(
    py: Python<'py>,
    rows: impl ExactSizeIterator<Item = [f64; W]>,
) -> PyResult<Bound<'py, PyBytes>> {
    PyBytes::new_with(py, rows.len() * W * 8, |b| {
        for (dst, row) in b.chunks_exact_mut(W * 8).zip(rows) {
            for (d, v) in dst.chunks_exact_mut(8).zip(row) {
                d.copy_from_slice(&v.to_ne_bytes());
            }
        }
        Ok(())
    })
}

/// Flags as one byte each (numpy's `bool` layout: 0 or 1).
pub fn flag_bytes<'py>(
    py: Python<'py>,
    flags: impl ExactSizeIterator<Item = bool>,
) -> PyResult<Bound<'py, PyBytes>> {
    PyBytes::new_with(py, flags.len(), |b| {
        for (d, f) in b.iter_mut().zip(flags) {
            *d = u8::from(f);
        }
        Ok(())
    })
}

/// Reads native-endian f64 rows of width `W` from `bytes`, which must hold
/// exactly `rows` of them (the caller names the array in `what`).
pub fn rows_from_bytes<const W: usize>(
    bytes: &[u8],
    rows: usize,
    what: &str,
) -> PyResult<Vec<[f64; W]>> {
    if bytes.len() != rows * W * 8 {
        return Err(PyValueError::new_err(format!(
            "{what}: {} bytes, expected {rows} × {W} float64 ({} bytes)",
            bytes.len(),
            rows * W * 8
        )));
    }
    Ok(bytes
        .chunks_exact(W * 8)
        .map(|row| {
            let mut o = [0.0; W];
            for (v, b) in o.iter_mut().zip(row.chunks_exact(8)) {
                let mut a = [0u8; 8];
                a.copy_from_slice(b);
                *v = f64::from_ne_bytes(a);
            }
            o
        })
        .collect())
}

/// Exactly `N` floats from any iterable of numbers (a tuple, a list, a 1-D
/// numpy array): `TypeError` if it is not one, `ValueError` for another length.
pub fn floats<const N: usize>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; N]> {
    let it = obj.try_iter().map_err(|_| {
        PyTypeError::new_err(format!(
            "{what}: expected {N} numbers, got {} (not iterable)",
            type_name(obj)
        ))
    })?;
    let mut out = [0.0; N];
    let mut n = 0;
    for item in it {
        let item = item?;
        if n < N {
            out[n] = item.extract::<f64>().map_err(|_| {
                PyTypeError::new_err(format!(
                    "{what}[{n}]: expected a number, got {}",
                    type_name(&item)
                ))
            })?;
        }
        n += 1;
    }
    if n != N {
        return Err(PyValueError::new_err(format!(
            "{what}: expected {N} numbers, got {n}"
        )));
    }
    Ok(out)
}

pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into())
}
