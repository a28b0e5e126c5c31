//! Result buffers recycled between calls.
//!
//! A fresh numpy array of 10^6 `f64` is 8 MB of fresh pages: the kernel maps and zeroes each
//! 4 KiB page at its first write. Measured with perf on `Sky.eval` of 10^6 directions (CIE
//! type 12, two cores, December 2026), that was 25-30 % of the call (`clear_page_erms`,
//! `exc_page_fault`, `do_anonymous_page`), because glibc gives such large blocks back to the
//! kernel when they are freed (its mmap and trim thresholds, from 128 KiB), so the next call
//! faults them in again. At 16384 directions (four columns of 128 KiB) the faults made a call
//! take 220 us, where 1000 directions took 7 us.
//!
//! So the result columns of [`crate::NativeSky::eval`] are `Vec<f64>`s owned by a [`Buffer`],
//! the numpy array's base object. When Python drops the last array that uses a buffer of at
//! least [`MIN_BYTES`], the buffer goes back to a small pool (at most [`POOL_BYTES`] and
//! [`POOL_COUNT`] buffers, the oldest freed first) instead of to the allocator, and the next
//! call of about the same size writes into pages that are already mapped.
//!
//! Not done: new buffers in transparent huge pages (2 MiB-aligned, `madvise(MADV_HUGEPAGE)`).
//! A first write of 32 MB took 16 ms in 4 KiB pages and 2.4-3.9 ms in huge pages in a C test
//! on this machine, but in `Sky.eval` with every result kept alive a call took 36 ms instead of
//! 12.6 (two threads zeroing huge pages beside numpy's OpenBLAS threads; 7.8 ms with
//! `OPENBLAS_NUM_THREADS=1`), so it is not a gain one can count on.

use numpy::ndarray::ArrayView1;
use numpy::PyArray1;
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use std::sync::Mutex;

/// Buffers smaller than this (bytes) are not pooled (glibc keeps blocks this small on its heap).
pub(crate) const MIN_BYTES: usize = 64 << 10;

/// At most this many bytes of freed buffers are kept (two results of 10^6 directions: four
/// columns of 8 MB each).
pub(crate) const POOL_BYTES: usize = 64 << 20;

/// At most this many freed buffers are kept.
pub(crate) const POOL_COUNT: usize = 64;

/// The freed buffers, oldest first, and their bytes in all.
static POOL: Mutex<(Vec<Vec<f64>>, usize)> = Mutex::new((Vec::new(), 0));

fn bytes(v: &Vec<f64>) -> usize {
    v.capacity() * std::mem::size_of::<f64>()
}

/// A buffer of `n` elements: a pooled one with room for `n` and at most a quarter more, or a
/// new one (`MemoryError` if there is no memory for it). Its elements are unspecified (old
/// values, or uninitialised memory), so the caller must write every one before anything reads
/// it.
pub(crate) fn take(n: usize) -> PyResult<Vec<f64>> {
    if n.saturating_mul(std::mem::size_of::<f64>()) >= MIN_BYTES {
        let mut pool = POOL.lock().unwrap_or_else(|e| e.into_inner());
        let fits = |v: &Vec<f64>| v.capacity() >= n && v.capacity() - n <= n / 4;
        if let Some(i) = pool.0.iter().rposition(fits) {
            let v = pool.0.remove(i);
            pool.1 -= bytes(&v);
            return Ok(with_len(v, n));
        }
    }
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|_| PyMemoryError::new_err(format!("cannot allocate {n} result values")))?;
    Ok(with_len(v, n))
}

/// `v` with length `n` (`n <= v.capacity()`).
fn with_len(mut v: Vec<f64>, n: usize) -> Vec<f64> {
    assert!(n <= v.capacity(), "pool: a buffer too small");
    // SAFETY: within the capacity; `f64` has no invalid bit patterns, and the contract of
    // `take` is that every element is written before it is read (as for numpy's own
    // uninitialised arrays, which these buffers replace).
    unsafe { v.set_len(n) };
    v
}

/// `v` back into the pool if it is large enough, making room by freeing the oldest; otherwise
/// freed.
fn give(v: Vec<f64>) {
    let b = bytes(&v);
    if !(MIN_BYTES..=POOL_BYTES).contains(&b) {
        return;
    }
    let mut pool = POOL.lock().unwrap_or_else(|e| e.into_inner());
    while (pool.1 + b > POOL_BYTES || pool.0.len() >= POOL_COUNT) && !pool.0.is_empty() {
        let old = pool.0.remove(0);
        pool.1 -= bytes(&old);
    }
    pool.1 += b;
    pool.0.push(v);
}

/// Frees every pooled buffer (for the benchmark's first-call figure).
pub(crate) fn clear() {
    let mut pool = POOL.lock().unwrap_or_else(|e| e.into_inner());
    pool.0.clear();
    pool.1 = 0;
}

/// The bytes the pool holds now (for the tests).
pub(crate) fn pooled_bytes() -> usize {
    POOL.lock().unwrap_or_else(|e| e.into_inner()).1
}

/// The owner of one result column: the numpy array's base object. Dropping it gives its
/// buffer back to the pool.
#[pyclass(frozen, module = "skylum._skylum")]
pub(crate) struct Buffer {
    data: Vec<f64>,
}

impl Drop for Buffer {
    fn drop(&mut self) {
        give(std::mem::take(&mut self.data));
    }
}

/// `v` as a writeable one-dimensional numpy array that owns it (through a [`Buffer`]).
pub(crate) fn into_array(py: Python<'_>, v: Vec<f64>) -> PyResult<Bound<'_, PyArray1<f64>>> {
    let (ptr, n) = (v.as_ptr(), v.len());
    let owner = Bound::new(py, Buffer { data: v })?;
    // SAFETY: `ptr` points at the `n` elements of the vector now owned by `owner` (its heap
    // block does not move with the vector), never resized or moved out of until `owner` is
    // dropped; `owner` becomes the array's base object, so it lives as long as the array and
    // every view of it.
    let view = unsafe { ArrayView1::from_shape_ptr(n, ptr) };
    Ok(unsafe { PyArray1::borrow_from_array(&view, owner.into_any()) })
}
