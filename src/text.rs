//! Text for messages that must not allocate: `Text` is `String` where there is a heap, and a
//! fixed-capacity string in the `no_std` build, so the core's parameter errors are built the
//! same way in both (`text!` is `format!` there).

#[cfg(not(feature = "std"))]
pub use fixed::Text;
#[cfg(feature = "std")]
pub type Text = String;

/// `format!` with a heap, a truncating [`fixed::Text`] without.
#[cfg(feature = "std")]
#[macro_export]
#[doc(hidden)]
macro_rules! text {
    ($($arg:tt)*) => { ::std::format!($($arg)*) };
}

#[cfg(not(feature = "std"))]
#[macro_export]
#[doc(hidden)]
macro_rules! text {
    ($($arg:tt)*) => {{
        let mut t = $crate::text::Text::new();
        // Writing never fails: what does not fit is cut at a character boundary.
        let _ = ::core::fmt::Write::write_fmt(&mut t, ::core::format_args!($($arg)*));
        t
    }};
}

#[cfg(not(feature = "std"))]
mod fixed {
    use core::fmt;

    /// Longest text kept, in bytes: enough for every parameter path and reason of the core.
    pub const CAPACITY: usize = 160;

    /// A UTF-8 string of at most [`CAPACITY`] bytes; longer input is cut at a character boundary.
    #[derive(Clone, Copy)]
    pub struct Text {
        bytes: [u8; CAPACITY],
        len: usize,
    }

    impl Text {
        pub const fn new() -> Self {
            Self {
                bytes: [0; CAPACITY],
                len: 0,
            }
        }

        pub fn as_str(&self) -> &str {
            // Only whole characters are ever copied in.
            core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
        }
    }

    impl Default for Text {
        fn default() -> Self {
            Self::new()
        }
    }

    impl fmt::Write for Text {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            let mut n = s.len().min(CAPACITY - self.len);
            while !s.is_char_boundary(n) {
                n -= 1;
            }
            self.bytes[self.len..self.len + n].copy_from_slice(&s.as_bytes()[..n]);
            self.len += n;
            Ok(())
        }
    }

    impl core::ops::Deref for Text {
        type Target = str;
        fn deref(&self) -> &str {
            self.as_str()
        }
    }

    impl fmt::Display for Text {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str(self.as_str())
        }
    }

    impl fmt::Debug for Text {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            fmt::Debug::fmt(self.as_str(), f)
        }
    }

    impl PartialEq for Text {
        fn eq(&self, other: &Self) -> bool {
            self.as_str() == other.as_str()
        }
    }

    impl PartialEq<&str> for Text {
        fn eq(&self, other: &&str) -> bool {
            self.as_str() == *other
        }
    }
}
