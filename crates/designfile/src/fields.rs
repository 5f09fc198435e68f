//! The range checks of a section's values (`thermal`, `dynamics`), each failure an
//! [`DesignError::Invalid`] naming the file, the dotted field and the allowed range.

use std::path::Path;

use crate::error::DesignError;
use crate::format::num;
use crate::schema::Vec3;

pub(crate) type Check = Result<(), DesignError>;

/// The file whose fields are checked.
pub(crate) struct Fields<'a> {
    pub file: &'a Path,
}

impl Fields<'_> {
    pub fn fail(&self, field: &str, msg: impl Into<String>) -> Check {
        Err(DesignError::Invalid {
            file: self.file.to_path_buf(),
            field: field.to_string(),
            msg: msg.into(),
        })
    }

    /// `v` finite and `ok(v)`, else "must be `range` (got v)".
    pub fn range(&self, field: &str, v: f64, range: &str, ok: impl Fn(f64) -> bool) -> Check {
        if v.is_finite() && ok(v) {
            Ok(())
        } else {
            self.fail(field, format!("must be {range} (got {})", num(v)))
        }
    }

    pub fn positive(&self, field: &str, v: f64) -> Check {
        self.range(field, v, "> 0", |v| v > 0.0)
    }

    pub fn nonnegative(&self, field: &str, v: f64) -> Check {
        self.range(field, v, ">= 0", |v| v >= 0.0)
    }

    /// An absolute temperature (K): finite and > 0.
    pub fn temperature(&self, field: &str, v: f64) -> Check {
        self.range(field, v, "> 0 K (an absolute temperature)", |v| v > 0.0)
    }

    /// Each component finite.
    pub fn vector(&self, field: &str, v: &Vec3) -> Check {
        for (k, c) in v.iter().enumerate() {
            self.range(&format!("{field}[{k}]"), *c, "finite", |_| true)?;
        }
        Ok(())
    }
}
