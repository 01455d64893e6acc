//! Checked access to the importer's pointers: arrays of announced length, C strings,
//! out-pointers. Every failure is an `fmi2Error` naming the argument.

use crate::guard::{error, Res};
use std::ffi::CStr;
use std::os::raw::c_char;

/// `n` elements at `p`, checked for null and alignment.
pub(super) unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Res<&'a [T]> {
    if p.is_null() {
        return Err(error(format!(
            "{what} is null but {n} elements were announced"
        )));
    }
    #[allow(clippy::manual_is_multiple_of)]
    // is_multiple_of needs Rust 1.87; the workspace rust-version is 1.85
    let misaligned = (p as usize) % std::mem::align_of::<T>() != 0;
    if misaligned {
        return Err(error(format!("{what} is not aligned for its element type")));
    }
    let too_big = match n.checked_mul(std::mem::size_of::<T>()) {
        Some(b) => b > isize::MAX as usize,
        None => true,
    };
    if too_big {
        return Err(error(format!(
            "{what}: {n} elements is more than memory can hold"
        )));
    }
    // SAFETY: non-null, aligned, size in range; validity of `n` elements is the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// Mutable version of [`slice`].
pub(super) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Res<&'a mut [T]> {
    unsafe { slice(p as *const T, n, what)? };
    // SAFETY: checked as above; the importer hands us exclusive use of the output array.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A non-null, UTF-8 C string.
pub(super) unsafe fn text<'a>(p: *const c_char, what: &str) -> Res<&'a str> {
    if p.is_null() {
        return Err(error(format!("{what} is null")));
    }
    // SAFETY: non-null and NUL-terminated by contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| error(format!("{what} is not valid UTF-8")))
}

/// Write through an out-pointer, checked for null.
pub(super) unsafe fn put<T>(p: *mut T, v: T, what: &str) -> Res<()> {
    if p.is_null() {
        return Err(error(format!("{what} is null")));
    }
    // SAFETY: non-null; points to a writable T by contract.
    unsafe { p.write(v) };
    Ok(())
}
