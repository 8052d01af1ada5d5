//! Warnings of a run: said on stderr in text and JSON modes alike, and listed in the JSON
//! object (`"warnings": [...]`), so that neither a person nor a program misses one.
//!
//! ```
//! let mut warnings = ferrocam_cli::warnings::Warnings::default();
//! warnings.push("the drive saturated at its peak torque in 12 samples");
//! warnings.emit(); // "warning: the drive saturated ..." on stderr
//! assert_eq!(warnings.as_slice().len(), 1);
//! ```

/// The warnings collected so far, in order.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
#[serde(transparent)]
pub struct Warnings(Vec<String>);

impl Warnings {
    /// Adds one.
    pub fn push(&mut self, warning: impl Into<String>) {
        self.0.push(warning.into());
    }

    /// Prints each as `warning: …` on stderr.
    pub fn emit(&self) {
        for warning in &self.0 {
            eprintln!("warning: {warning}");
        }
    }

    /// The warnings.
    #[must_use]
    pub fn as_slice(&self) -> &[String] {
        &self.0
    }
}

impl Extend<String> for Warnings {
    fn extend<I: IntoIterator<Item = String>>(&mut self, iter: I) {
        self.0.extend(iter);
    }
}
