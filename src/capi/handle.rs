//! Opaque handles: a boxed (without std: pooled), tagged wrapper around a core object with its
//! own last-error message and a poison flag, and the checked ways in and out of it.

use core::cell::{Cell, RefCell};
use core::ffi::c_char;
#[cfg(feature = "std")]
use std::panic::{AssertUnwindSafe, catch_unwind};

#[cfg(feature = "std")]
use super::ffi::Error;
use super::ffi::{self, Result, fail};
use super::message::{self, MessageBuf};
use super::status::CrfStatus;

/// What a handle wraps: its C-visible opaque type, a tag and a name for messages.
pub(crate) trait Kind: Sized + 'static {
    /// The type C sees only behind a pointer.
    type Opaque;
    const MAGIC: u64;
    const NAME: &'static str;
    /// Without a heap, the handles of this kind live in a fixed pool.
    #[cfg(not(feature = "std"))]
    fn pool() -> &'static Pool<Self>;
}

/// Handles a heap-free build can hand out at once, per kind.
#[cfg(not(feature = "std"))]
pub(crate) const POOL_SIZE: usize = 2;

/// The fixed storage of one kind's handles. Zero-initialised (`live` all false, the slots
/// uninitialised), so the pool takes RAM (.bss) but no flash.
#[cfg(not(feature = "std"))]
pub(crate) struct Slots<T> {
    live: [bool; POOL_SIZE],
    slots: [core::mem::MaybeUninit<Handle<T>>; POOL_SIZE],
}

#[cfg(not(feature = "std"))]
pub(crate) type Pool<T> = super::single::Single<Slots<T>>;

#[cfg(not(feature = "std"))]
pub(crate) const fn empty_pool<T>() -> Pool<T> {
    super::single::Single::new(Slots {
        live: [false; POOL_SIZE],
        slots: [const { core::mem::MaybeUninit::uninit() }; POOL_SIZE],
    })
}

#[cfg(not(feature = "std"))]
impl<T> Slots<T> {
    /// The live handles, as pointers.
    fn live(&mut self) -> impl Iterator<Item = (usize, *mut Handle<T>)> + '_ {
        let live = self.live;
        self.slots
            .iter_mut()
            .enumerate()
            .filter(move |(i, _)| live[*i])
            .map(|(i, s)| (i, s.as_mut_ptr()))
    }
}

/// `repr(C)` puts the tag first, so it can be read before the type is trusted.
#[repr(C)]
pub(crate) struct Handle<T> {
    magic: u64,
    poisoned: Cell<bool>,
    error: RefCell<MessageBuf>,
    inner: T,
}

/// Whether a call may run on a poisoned handle and cures it on success (reset, state restore).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Access {
    Normal,
    Revive,
}

impl<T: Kind> Handle<T> {
    fn new(inner: T) -> Self {
        Self {
            magic: T::MAGIC,
            poisoned: Cell::new(false),
            error: RefCell::new(MessageBuf::new()),
            inner,
        }
    }
}

/// Boxes a new handle and hands it out as its opaque pointer.
#[cfg(feature = "std")]
pub(crate) fn into_raw<T: Kind>(inner: T) -> Result<*mut T::Opaque> {
    Ok(Box::into_raw(Box::new(Handle::new(inner))).cast())
}

/// Puts a new handle in a free slot of the kind's pool and hands it out.
#[cfg(not(feature = "std"))]
pub(crate) fn into_raw<T: Kind>(inner: T) -> Result<*mut T::Opaque> {
    // SAFETY: single context (`Single`); no reference into the pool outlives a crf call.
    let pool = unsafe { &mut *T::pool().get() };
    match pool.live.iter().position(|live| !live) {
        Some(i) => {
            pool.live[i] = true;
            let h: *mut Handle<T> = pool.slots[i].write(Handle::new(inner));
            Ok(h.cast())
        }
        None => Err(fail(
            CrfStatus::CRF_ERR_NO_HANDLE,
            format_args!(
                "all {POOL_SIZE} {} handles are in use: free one first",
                T::NAME
            ),
        )),
    }
}

/// Without a heap a handle is valid only if it is one of the pool's live slots, so a foreign
/// or freed pointer is refused without being read.
#[cfg(not(feature = "std"))]
unsafe fn resolve<T: Kind>(p: *const T::Opaque) -> Result<*mut Handle<T>> {
    ffi::check_ptr(p.cast::<Handle<T>>(), format_args!("{} handle", T::NAME))?;
    // SAFETY: as in `into_raw`.
    let pool = unsafe { &mut *T::pool().get() };
    pool.live()
        .map(|(_, h)| h)
        .find(|h| h.cast_const().cast::<T::Opaque>() == p)
        .ok_or_else(|| {
            fail(
                CrfStatus::CRF_ERR_INVALID_HANDLE,
                format_args!(
                    "{p:p} is not a live {} handle (freed, or not handed out by this library)",
                    T::NAME
                ),
            )
        })
}

/// NULL, misaligned and wrongly tagged handles are rejected before anything else is read.
///
/// # Safety
/// A non-NULL aligned `p` must point to at least 8 readable bytes (a live crf handle).
#[cfg(feature = "std")]
unsafe fn resolve<T: Kind>(p: *const T::Opaque) -> Result<*mut Handle<T>> {
    let h = p.cast::<Handle<T>>();
    ffi::check_ptr(h, format_args!("{} handle", T::NAME))?;
    let magic = unsafe { h.cast::<u64>().read() };
    if magic != T::MAGIC {
        return Err(fail(
            CrfStatus::CRF_ERR_INVALID_HANDLE,
            format_args!(
                "{p:p} is not a live {} handle (freed, or a handle of another kind)",
                T::NAME
            ),
        ));
    }
    Ok(h.cast_mut())
}

impl<T: Kind> Handle<T> {
    fn check_poison(&self, access: Access) -> Result<()> {
        if self.poisoned.get() && access == Access::Normal {
            return Err(fail(
                CrfStatus::CRF_ERR_PANIC,
                format_args!(
                    "this {} was poisoned by an earlier panic; reset it or restore a saved state",
                    T::NAME
                ),
            ));
        }
        Ok(())
    }

    /// Turns a caught panic into a poisoned handle and a status.
    #[cfg(feature = "std")]
    fn poison(&self, payload: &(dyn core::any::Any + Send)) -> Error {
        self.poisoned.set(true);
        fail(
            CrfStatus::CRF_ERR_PANIC,
            format_args!(
                "panic inside the crf library: {} (the {} is poisoned until reset or a state restore)",
                ffi::panic_message(payload),
                T::NAME
            ),
        )
    }

    /// Copies a failure's message from the thread into the handle.
    fn record(&self, r: Result<()>) -> Result<()> {
        if r.is_err() {
            message::copy_last_into(&mut self.error.borrow_mut());
        }
        r
    }
}

/// Runs `f` on the handle's object, mutably.
///
/// # Safety
/// `p` must be NULL or a pointer returned by this kind's create that has not been freed, and no
/// other thread may use the handle during the call.
pub(crate) unsafe fn call_mut<T: Kind>(
    p: *mut T::Opaque,
    access: Access,
    f: impl FnOnce(&mut T) -> Result<()>,
) -> CrfStatus {
    ffi::entry(|| {
        let h = unsafe { &mut *resolve::<T>(p)? };
        let r = h.check_poison(access).and_then(|()| {
            #[cfg(feature = "std")]
            return catch_unwind(AssertUnwindSafe(|| f(&mut h.inner)))
                .unwrap_or_else(|p| Err(h.poison(&*p)));
            #[cfg(not(feature = "std"))]
            f(&mut h.inner)
        });
        if r.is_ok() && access == Access::Revive {
            h.poisoned.set(false);
        }
        h.record(r)
    })
}

/// Runs `f` on the handle's object, read-only.
///
/// # Safety
/// As for [`call_mut`].
pub(crate) unsafe fn call_ref<T: Kind>(
    p: *const T::Opaque,
    f: impl FnOnce(&T) -> Result<()>,
) -> CrfStatus {
    ffi::entry(|| {
        let h = unsafe { &*resolve::<T>(p)? };
        let r = h.check_poison(Access::Normal).and_then(|()| {
            #[cfg(feature = "std")]
            return catch_unwind(AssertUnwindSafe(|| f(&h.inner)))
                .unwrap_or_else(|p| Err(h.poison(&*p)));
            #[cfg(not(feature = "std"))]
            f(&h.inner)
        });
        h.record(r)
    })
}

/// Frees a handle; NULL is a no-op, an invalid handle is left alone (and reported in the thread).
///
/// # Safety
/// As for [`call_mut`]; the handle must not be used afterwards.
pub(crate) unsafe fn free<T: Kind>(p: *mut T::Opaque) {
    if p.is_null() {
        return;
    }
    ffi::entry(|| {
        let h = unsafe { resolve::<T>(p)? };
        #[cfg(feature = "std")]
        {
            // Clear the tag so a later use of this dangling pointer is likely (not certain)
            // caught.
            unsafe { core::ptr::write_volatile(h.cast::<u64>(), 0) };
            drop(unsafe { Box::from_raw(h) });
        }
        #[cfg(not(feature = "std"))]
        {
            // SAFETY: as in `into_raw`; `h` is one of the pool's live slots, dropped once.
            let pool = unsafe { &mut *T::pool().get() };
            let found = pool.live().find(|&(_, s)| s == h).map(|(i, _)| i);
            if let Some(i) = found {
                pool.live[i] = false;
                unsafe { core::ptr::drop_in_place(h) };
            }
        }
        Ok(())
    });
}

/// The handle's last message, or the thread's message explaining why the handle is invalid.
///
/// # Safety
/// As for [`call_mut`].
pub(crate) unsafe fn last_error<T: Kind>(p: *const T::Opaque) -> *const c_char {
    let mut out = core::ptr::null();
    let status = ffi::entry(|| {
        let h = unsafe { resolve::<T>(p)? };
        out = unsafe { MessageBuf::c_str((*h).error.as_ptr()) };
        Ok(())
    });
    if status == CrfStatus::CRF_OK {
        out
    } else {
        unsafe { message::crf_last_error() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    struct Counter(u32);
    struct CounterOpaque;

    impl Kind for Counter {
        type Opaque = CounterOpaque;
        const MAGIC: u64 = 0x1234_5678;
        const NAME: &'static str = "Counter";
    }

    fn message(p: *const CounterOpaque) -> String {
        let s = unsafe { CStr::from_ptr(last_error::<Counter>(p)) };
        s.to_str().unwrap().to_owned()
    }

    #[test]
    fn a_panic_poisons_the_handle_until_it_is_revived() {
        let p = into_raw(Counter(0)).expect("the heap build always has room");
        let bump = |c: &mut Counter| {
            c.0 += 1;
            Ok(())
        };
        unsafe {
            assert_eq!(call_mut(p, Access::Normal, bump), CrfStatus::CRF_OK);
            let status = call_mut(p, Access::Normal, |_: &mut Counter| panic!("inside"));
            assert_eq!(status, CrfStatus::CRF_ERR_PANIC);
            assert_eq!(
                message(p),
                "panic inside the crf library: inside (the Counter is poisoned until reset or a state restore)"
            );
            assert_eq!(call_mut(p, Access::Normal, bump), CrfStatus::CRF_ERR_PANIC);
            assert_eq!(call_ref(p, |_: &Counter| Ok(())), CrfStatus::CRF_ERR_PANIC);
            assert!(message(p).contains("was poisoned by an earlier panic"));
            // A failing revive leaves it poisoned, a successful one cures it.
            let fails =
                |_: &mut Counter| Err(fail(CrfStatus::CRF_ERR_BAD_STATE, format_args!("no")));
            assert_eq!(
                call_mut(p, Access::Revive, fails),
                CrfStatus::CRF_ERR_BAD_STATE
            );
            assert_eq!(call_mut(p, Access::Normal, bump), CrfStatus::CRF_ERR_PANIC);
            assert_eq!(call_mut(p, Access::Revive, bump), CrfStatus::CRF_OK);
            let mut seen = 0;
            let read = |c: &Counter| {
                seen = c.0;
                Ok(())
            };
            assert_eq!(call_ref(p, read), CrfStatus::CRF_OK);
            assert_eq!(seen, 2, "the panicking and the refused calls did not run");
            free::<Counter>(p);
        }
    }
}
