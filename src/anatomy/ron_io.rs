//! Reading and writing a [`HandModel`] as RON text.

use thiserror::Error;

use super::checks::ModelError;
use super::model::HandModel;

/// Why a RON hand model could not be read.
#[derive(Debug, Error)]
pub enum HandModelReadError {
    /// The text is not valid RON for a `HandModel`; the message gives line, column and field.
    #[error("malformed hand model RON at {0}")]
    Parse(#[from] ron::error::SpannedError),
    /// The text parsed, but a value is invalid.
    #[error("invalid hand model: {0}")]
    Invalid(#[from] ModelError),
}

impl HandModel {
    /// Parses and validates a model from RON text.
    pub fn from_ron(text: &str) -> Result<HandModel, HandModelReadError> {
        let model: HandModel = ron::from_str(text)?;
        model.validate()?;
        Ok(model)
    }

    /// The model as pretty-printed RON.
    pub fn to_ron(&self) -> String {
        let config = ron::ser::PrettyConfig::new()
            .depth_limit(6)
            .struct_names(false);
        // Serialising plain data into a String cannot fail.
        ron::ser::to_string_pretty(self, config).unwrap_or_default()
    }
}
