//! Statics for the `no_std` build, where there are no threads to keep apart: the library is
//! used from one execution context (docs/embedded.md), so a value needs no lock, only a cell.

use core::cell::UnsafeCell;

/// A static value used from one execution context; [`Single::with`] mirrors `LocalKey::with`.
pub(crate) struct Single<T>(UnsafeCell<T>);

// SAFETY: the no_std library is documented as single-context (not from an interrupt handler
// while the main loop is inside a crf call), so no two references are ever live at once.
unsafe impl<T> Sync for Single<T> {}

impl<T> Single<T> {
    pub(crate) const fn new(v: T) -> Self {
        Self(UnsafeCell::new(v))
    }

    pub(crate) fn with<R>(&'static self, f: impl FnOnce(&T) -> R) -> R {
        // SAFETY: single context, see above; `T` is a cell type where mutation is needed.
        f(unsafe { &*self.0.get() })
    }

    /// The value's address, for handles handed out to C.
    pub(crate) fn get(&'static self) -> *mut T {
        self.0.get()
    }
}
