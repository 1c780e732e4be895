//! Error messages in fixed-size buffers, so that failing calls on the real-time path allocate
//! nothing: one per handle and one per thread (for errors with no handle, e.g. create).

use core::cell::RefCell;
use core::ffi::c_char;
use core::fmt;

/// Longest message kept, in bytes including the terminating NUL; longer ones are truncated.
pub const CRF_MESSAGE_CAPACITY: usize = 512;

/// A NUL-terminated UTF-8 message of at most `CRF_MESSAGE_CAPACITY - 1` bytes.
pub(crate) struct MessageBuf {
    bytes: [u8; CRF_MESSAGE_CAPACITY],
    len: usize,
}

impl MessageBuf {
    pub const fn new() -> Self {
        Self {
            bytes: [0; CRF_MESSAGE_CAPACITY],
            len: 0,
        }
    }

    /// Replaces the message by the formatted arguments (truncated at a character boundary).
    pub fn set(&mut self, args: fmt::Arguments<'_>) {
        self.len = 0;
        // Our `write_str` never fails; a failing `Display` impl just leaves a shorter message.
        let _ = fmt::Write::write_fmt(self, args);
        self.bytes[self.len] = 0;
    }

    pub fn copy_from(&mut self, other: &MessageBuf) {
        self.bytes[..=other.len].copy_from_slice(&other.bytes[..=other.len]);
        self.len = other.len;
    }

    #[cfg(test)]
    pub fn as_str(&self) -> &str {
        core::str::from_utf8(&self.bytes[..self.len]).expect("only whole characters are copied")
    }

    /// The message as a C string, valid while `this` is neither moved nor written.
    ///
    /// # Safety
    /// `this` must point to a live `MessageBuf`.
    pub unsafe fn c_str(this: *const MessageBuf) -> *const c_char {
        unsafe { core::ptr::addr_of!((*this).bytes).cast() }
    }
}

impl fmt::Write for MessageBuf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = CRF_MESSAGE_CAPACITY - 1 - self.len;
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        let dst = &mut self.bytes[self.len..self.len + n];
        dst.copy_from_slice(&s.as_bytes()[..n]);
        // An embedded NUL would cut the C string short.
        dst.iter_mut().filter(|b| **b == 0).for_each(|b| *b = b'?');
        self.len += n;
        Ok(())
    }
}

#[cfg(feature = "std")]
thread_local! {
    // Const-initialised and without `Drop`: no allocation or registration on first use.
    static LAST_ERROR: RefCell<MessageBuf> = const { RefCell::new(MessageBuf::new()) };
}

/// Without std: one message for the one execution context.
#[cfg(not(feature = "std"))]
static LAST_ERROR: super::single::Single<RefCell<MessageBuf>> =
    super::single::Single::new(RefCell::new(MessageBuf::new()));

/// Records the message of a failure in the calling thread.
pub(crate) fn set_last(args: fmt::Arguments<'_>) {
    LAST_ERROR.with(|m| m.borrow_mut().set(args));
}

/// Copies the calling thread's last message into a handle's buffer.
pub(crate) fn copy_last_into(dst: &mut MessageBuf) {
    LAST_ERROR.with(|m| dst.copy_from(&m.borrow()));
}

/// The calling thread's last message, for unit tests.
#[cfg(test)]
pub(crate) fn last() -> String {
    LAST_ERROR.with(|m| m.borrow().as_str().to_owned())
}

/// Message of the most recent failed `crf_*` call on the calling thread (including create
/// failures and calls with a NULL or invalid handle), or `""` if none failed yet. Successful
/// calls do not clear it.
///
/// # Safety
/// Always safe to call. The returned string is owned by the library and never NULL: it stays
/// readable until the calling thread exits, and its content is replaced by the next failing call
/// on this thread; copy it if you need it longer. Do not free it.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn crf_last_error() -> *const c_char {
    // The buffer lives as long as the thread; the pointer is taken without a borrow.
    LAST_ERROR.with(|m| unsafe { MessageBuf::c_str(m.as_ptr()) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_messages_are_cut_at_a_character_boundary_and_stay_terminated() {
        let mut m = MessageBuf::new();
        let long = "θ".repeat(CRF_MESSAGE_CAPACITY); // two bytes each
        // 511 bytes of room: "xy" and 254 θs fill 510, the next θ would straddle the end.
        m.set(format_args!("xy{long}"));
        assert_eq!(m.len, CRF_MESSAGE_CAPACITY - 2, "whole characters only");
        assert!(m.as_str().starts_with("xyθθ"));
        assert_eq!(m.bytes[m.len], 0);
        m.set(format_args!("a\0b"));
        assert_eq!(m.as_str(), "a?b");
        let mut n = MessageBuf::new();
        n.copy_from(&m);
        assert_eq!(n.as_str(), "a?b");
        assert_eq!(n.bytes[3], 0);
    }
}
