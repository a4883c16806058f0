//! The importer's logger: the one list of log categories, the switches of
//! `fmi2SetDebugLogging`, and messages escaped for the logger's printf format.

use super::ffi::*;
use std::ffi::{CStr, CString};

/// A log category: its name (for the logger's C call and `fmi2SetDebugLogging`) and its text.
#[derive(Debug, Clone, Copy)]
pub struct LogCategory {
    pub name: &'static CStr,
    pub description: &'static str,
}

impl LogCategory {
    /// The name as text (the names are ASCII).
    pub fn name(&self) -> &'static str {
        self.name.to_str().unwrap_or_default()
    }
}

/// The log categories, in the order of `LogCategories` in `modelDescription.xml`; [`Category`]
/// indexes them.
pub const LOG_CATEGORIES: [LogCategory; 3] = [
    LogCategory {
        name: c"logStatusError",
        description: "Errors: rejected calls and their reasons",
    },
    LogCategory {
        name: c"logStatusWarning",
        description: "Warnings: the model left its range of validity (once per excursion, whatever the debug setting)",
    },
    LogCategory {
        name: c"logEvents",
        description: "Events: initialization, rupture, resets, state restores",
    },
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    Events = 2,
}

/// The importer's logger and the category switches.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; 3],
}

/// The text passed as the logger's printf format: `%` and `#` escaped.
pub fn escape_message(msg: &str) -> CString {
    let text = msg.replace('%', "%%").replace('#', "##").replace('\0', " ");
    CString::new(text).unwrap_or_default()
}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name: CString::new(instance_name.replace('\0', " ")).unwrap_or_default(),
            // Errors and warnings (the model left its range) are not debug messages: they reach
            // the host whatever loggingOn says, unless fmi2SetDebugLogging names them off.
            enabled: [true, true, logging_on],
        }
    }

    pub fn log(&self, status: fmi2Status, category: Category, msg: &str) {
        if !self.enabled[category as usize] {
            return;
        }
        if let Some(cb) = self.callback {
            let text = escape_message(msg);
            // SAFETY: the callback is the importer's logger, called with valid C strings; the
            // message carries no conversion specifications, so no variadic argument follows.
            unsafe {
                cb(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status,
                    LOG_CATEGORIES[category as usize].name.as_ptr(),
                    text.as_ptr(),
                )
            }
        }
    }

    /// fmi2SetDebugLogging. `categories` empty means all; but switching all off only silences
    /// the debug category (logEvents): errors and warnings go off only when named.
    pub fn set(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut idx = Vec::with_capacity(categories.len());
        for c in categories {
            match LOG_CATEGORIES.iter().position(|k| k.name() == *c) {
                Some(i) => idx.push(i),
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(LogCategory::name).collect();
                    return Err(format!("unknown log category \"{c}\" (known: {})", known.join(", ")));
                }
            }
        }
        let debug = Category::Events as usize;
        if idx.is_empty() {
            if on {
                self.enabled = [true; 3];
            } else {
                self.enabled[debug] = false;
            }
        } else if on {
            // only the named debug categories; errors and warnings keep their switch
            self.enabled[debug] = false;
            for i in idx {
                self.enabled[i] = true;
            }
        } else {
            for i in idx {
                self.enabled[i] = false;
            }
        }
        Ok(())
    }

    pub fn enabled(&self) -> [bool; 3] {
        self.enabled
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_are_escaped_for_printf() {
        assert_eq!(escape_message("100% #1").to_str().unwrap(), "100%% ##1");
    }
}
