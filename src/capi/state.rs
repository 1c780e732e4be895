//! State save and restore as byte buffers in the sealed `crf::snapshot` format (magic, version,
//! kind, length, CRC-32): a damaged, truncated or foreign blob is rejected and leaves the handle
//! unchanged. These calls allocate; keep them out of the real-time loop.

use super::controller::{Controller, CrfController};
use super::ffi::{self, Result, fail};
use super::handle::{self, Access, Kind};
use super::plant::CrfPlant;
use super::status::CrfStatus;
use crate::robot::Plant;
use crate::snapshot::{Reader, Snapshot, SnapshotError, Writer};

/// Frame kinds of the C API's blobs ("C1", "C2"): a plant blob cannot be loaded into a controller.
const CONTROLLER_KIND: u16 = crate::snapshot::kind::CAPI_CONTROLLER;
const PLANT_KIND: u16 = crate::snapshot::kind::CAPI_PLANT;

fn blob(s: &impl Snapshot, kind: u16) -> Vec<u8> {
    let mut w = Writer::new(kind);
    s.save(&mut w);
    w.finish()
}

unsafe fn size_into(s: &impl Snapshot, kind: u16, size: *mut usize) -> Result<()> {
    ffi::check_ptr(size, "size")?;
    unsafe { ffi::write(size, blob(s, kind).len()) };
    Ok(())
}

unsafe fn save_into(
    s: &impl Snapshot,
    kind: u16,
    buf: *mut u8,
    capacity: usize,
    written: *mut usize,
) -> Result<()> {
    ffi::check_ptr(buf, "buf")?;
    ffi::check_optional(written, "written")?;
    let b = blob(s, kind);
    unsafe { ffi::write(written, b.len()) };
    if b.len() > capacity {
        return Err(fail(
            CrfStatus::CRF_ERR_BUFFER_TOO_SMALL,
            format_args!(
                "the state needs {} bytes, the buffer holds {capacity}",
                b.len()
            ),
        ));
    }
    unsafe { std::ptr::copy_nonoverlapping(b.as_ptr(), buf, b.len()) };
    Ok(())
}

/// Loads into a copy and swaps it in only if the whole blob was read, so a rejected blob
/// changes nothing.
unsafe fn load_from<S: Snapshot + Clone + Kind>(
    s: &mut S,
    kind: u16,
    buf: *const u8,
    len: usize,
) -> Result<()> {
    ffi::check_ptr(buf, "buf")?;
    let bad = |e: SnapshotError| {
        fail(
            CrfStatus::CRF_ERR_BAD_STATE,
            format_args!("bad state blob for a {}: {e}", S::NAME),
        )
    };
    if len > isize::MAX as usize {
        return Err(bad(SnapshotError::TooShort { len }));
    }
    let bytes = unsafe { std::slice::from_raw_parts(buf, len) };
    let mut r = Reader::open(bytes, kind).map_err(bad)?;
    let mut next = s.clone();
    next.load(&mut r).map_err(bad)?;
    r.finish().map_err(bad)?;
    *s = next;
    Ok(())
}

impl Snapshot for Controller {
    fn save(&self, w: &mut Writer) {
        self.unit.save(w);
    }
    fn load(&mut self, r: &mut Reader<'_>) -> std::result::Result<(), SnapshotError> {
        self.unit.load(r)?;
        self.pending = false;
        Ok(())
    }
}

/// Writes to `*size` the number of bytes `crf_controller_save_state` needs now (it grows by 48
/// bytes while an external reference is set).
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `size` must point
/// to a writable, aligned `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_state_size(
    c: *const CrfController,
    size: *mut usize,
) -> CrfStatus {
    unsafe { handle::call_ref::<Controller>(c, |c| size_into(c, CONTROLLER_KIND, size)) }
}

/// Saves the controller's adaptive state, counters and reference into `buf` (`capacity` bytes)
/// and writes the length used to `*written` (if not NULL). If the buffer is too small, returns
/// `CRF_ERR_BUFFER_TOO_SMALL` and writes the length needed to `*written`. Save at a
/// communication point (after an advance): a pending sample is not part of the state.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `buf` must point
/// to `capacity` writable bytes; `written` must be NULL or point to a writable, aligned `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_save_state(
    c: *const CrfController,
    buf: *mut u8,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    unsafe {
        handle::call_ref::<Controller>(c, |c| save_into(c, CONTROLLER_KIND, buf, capacity, written))
    }
}

/// Restores a state saved by `crf_controller_save_state` from a controller with the same
/// algorithm; continuing from it is bit-identical to continuing from the save. A damaged,
/// truncated or foreign blob returns `CRF_ERR_BAD_STATE` and changes nothing. Discards a pending
/// sample; also clears a poisoned handle.
///
/// # Safety
/// `c` must be NULL or a live controller handle, used by one thread at a time; `buf` must point
/// to `len` readable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_controller_load_state(
    c: *mut CrfController,
    buf: *const u8,
    len: usize,
) -> CrfStatus {
    unsafe {
        handle::call_mut::<Controller>(c, Access::Revive, |c| {
            load_from(c, CONTROLLER_KIND, buf, len)
        })
    }
}

/// Writes to `*size` the number of bytes `crf_plant_save_state` needs.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `size` must point to a
/// writable, aligned `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_state_size(p: *const CrfPlant, size: *mut usize) -> CrfStatus {
    unsafe { handle::call_ref::<Plant>(p, |p| size_into(p, PLANT_KIND, size)) }
}

/// Saves the plant's state (time, q, q_dot, held force) into `buf` (`capacity` bytes) and writes
/// the length used to `*written` (if not NULL). If the buffer is too small, returns
/// `CRF_ERR_BUFFER_TOO_SMALL` and writes the length needed to `*written`.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `buf` must point to
/// `capacity` writable bytes; `written` must be NULL or point to a writable, aligned `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_save_state(
    p: *const CrfPlant,
    buf: *mut u8,
    capacity: usize,
    written: *mut usize,
) -> CrfStatus {
    unsafe { handle::call_ref::<Plant>(p, |p| save_into(p, PLANT_KIND, buf, capacity, written)) }
}

/// Restores a state saved by `crf_plant_save_state`. A damaged, truncated, foreign or
/// non-finite blob returns `CRF_ERR_BAD_STATE` and changes nothing. Also clears a poisoned
/// handle.
///
/// # Safety
/// `p` must be NULL or a live plant handle, used by one thread at a time; `buf` must point to
/// `len` readable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_plant_load_state(
    p: *mut CrfPlant,
    buf: *const u8,
    len: usize,
) -> CrfStatus {
    unsafe { handle::call_mut::<Plant>(p, Access::Revive, |p| load_from(p, PLANT_KIND, buf, len)) }
}
