//! The master's logger, for both standards: the message is built once (category filter, stack
//! buffer, NUL handling) and handed to a [`Sink`], which each adapter implements over its
//! standard's callback (`crate::fmi2::exports`, `crate::fmi3::exports`).

use std::ffi::{CStr, CString};
use std::fmt;

use super::model::LOG_CATEGORIES;
use super::{ERROR, Status};

crate::enumeration::declare! {
    /// The log categories every model declares (`LogCategories`, [`LOG_CATEGORIES`]); the value
    /// is the category's position there and its bit in the enabled set.
    pub enum Category: "LogCategory", "Log categories of the FMUs";
    {
        Error = 0, "logStatusError", "Errors: bad arguments, illegal call sequences, failed steps";
        Warning = 1, "logStatusWarning", "Warnings";
        Events = 2, "logEvents",
            "Fault onset and end, stuck actuator, saturation and output-limit episodes, first \
             bound exit";
        Calls = 3, "logCalls", "Every FMI call (debug trace)";
    }
}

// The logger indexes its category names and bits by the value.
const _: () = {
    let mut i = 0;
    while i < LOG_CATEGORIES.len() {
        assert!(LOG_CATEGORIES[i].value == i as i32);
        i += 1;
    }
};

/// Where an instance's messages go: the master's callback with its environment pointer, called
/// the way the instance's standard says.
pub trait Sink {
    /// Passes one message on; every string is NUL-terminated and lives through the call.
    fn emit(&self, instance: &CStr, status: Status, category: &CStr, message: &CStr);
}

pub struct Logger {
    /// None when the master passed no callback.
    sink: Option<Box<dyn Sink>>,
    instance: CString,
    /// Enabled categories, one bit per entry of [`LOG_CATEGORIES`].
    enabled: u32,
    categories: [CString; Category::ALL.len()],
}

// SAFETY: the sink's callback and environment pointer belong to the master, which by FMI rules
// calls an instance from one thread at a time; the logger is only used inside such calls.
unsafe impl Send for Logger {}

const ALL: u32 = (1 << LOG_CATEGORIES.len()) - 1;

impl Logger {
    /// `instance` is the master's instanceName, kept byte for byte (it need not be UTF-8) so the
    /// master gets back exactly what it passed.
    pub fn new(sink: Option<Box<dyn Sink>>, instance: CString, logging_on: bool) -> Self {
        Self {
            sink,
            instance,
            enabled: if logging_on { ALL } else { 0 },
            categories: Category::ALL.map(|c| c_string(c.item().name)),
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance.to_str().unwrap_or("")
    }

    /// fmi2SetDebugLogging / fmi3SetDebugLogging: `names` empty means every category.
    pub fn set(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        let mut bits = 0;
        for name in names {
            match LOG_CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => bits |= 1 << i,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|c| c.name).collect();
                    return Err(format!(
                        "unknown log category \"{name}\" (declared: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        if names.is_empty() {
            bits = ALL;
        }
        if on {
            self.enabled |= bits;
        } else {
            self.enabled &= !bits;
        }
        Ok(())
    }

    pub fn enabled(&self, category: Category) -> bool {
        self.enabled & (1 << category as u32) != 0
    }

    /// Errors reach the master whatever the debug-logging setting; other categories only when
    /// enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if self.wants(category) {
            self.emit(status, category, &c_string(message));
        }
    }

    /// As [`Logger::log`], formatted into a stack buffer (truncated at 1 KiB) instead of a heap
    /// string, so that messages of the step path cost no allocation; nothing is formatted when
    /// the category is off.
    pub fn log_args(&self, status: Status, category: Category, message: fmt::Arguments<'_>) {
        if self.wants(category) {
            let mut text = StackText::default();
            let _ = fmt::Write::write_fmt(&mut text, message);
            self.emit(status, category, text.as_c_str());
        }
    }

    fn wants(&self, category: Category) -> bool {
        self.sink.is_some() && (category == Category::Error || self.enabled(category))
    }

    fn emit(&self, status: Status, category: Category, text: &CStr) {
        if let Some(sink) = &self.sink {
            sink.emit(
                &self.instance,
                status,
                &self.categories[category as usize],
                text,
            );
        }
    }

    pub fn error(&self, message: &str) {
        self.log(ERROR, Category::Error, message);
    }
}

/// A NUL-terminated message in a fixed buffer: longer text is cut at a character boundary,
/// interior NULs become '?' (as in [`c_string`]).
struct StackText {
    bytes: [u8; 1024],
    len: usize,
}

impl Default for StackText {
    fn default() -> Self {
        Self {
            bytes: [0; 1024],
            len: 0,
        }
    }
}

impl StackText {
    fn as_c_str(&self) -> &CStr {
        // The buffer's last byte is never written and interior NULs are replaced, so the text
        // ends at the first NUL, at `len`.
        CStr::from_bytes_until_nul(&self.bytes).expect("the last byte stays NUL")
    }
}

impl fmt::Write for StackText {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = self.bytes.len() - 1 - self.len; // the last byte stays NUL
        let mut n = s.len().min(room);
        while !s.is_char_boundary(n) {
            n -= 1;
        }
        for (dst, b) in self.bytes[self.len..self.len + n].iter_mut().zip(s.bytes()) {
            *dst = if b == 0 { b'?' } else { b };
        }
        self.len += n;
        Ok(())
    }
}

/// A C string from any text; interior NULs become '?' rather than truncating silently.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).expect("no interior NUL after replacement")
}
