use thiserror::Error;

/// Why a scene could not be read or built. Every message names where the problem
/// is (file and line, polygon, light or parameter) and what is wrong.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SceneError {
    /// The file could not be read or parsed.
    #[error("{file}: {message}")]
    Read {
        /// File path.
        file: String,
        /// What went wrong (with a line number where known).
        message: String,
    },
    /// A polygon is invalid.
    #[error("{origin}: {polygon}: {problem}")]
    Polygon {
        /// File or scene name.
        origin: String,
        /// `polygon 3 ("name")`.
        polygon: String,
        /// What is wrong with it.
        problem: String,
    },
    /// A light is missing or invalid.
    #[error("{origin}: {light}: {problem}")]
    Light {
        /// File or scene name.
        origin: String,
        /// `light`, or `light 2` in a scene with several.
        light: String,
        /// What is wrong with it.
        problem: String,
    },
    /// Any other problem with a scene or a request about it.
    #[error("{origin}: {problem}")]
    Invalid {
        /// File or scene name.
        origin: String,
        /// What is wrong.
        problem: String,
    },
}

impl SceneError {
    pub(crate) fn invalid(origin: &str, problem: impl Into<String>) -> Self {
        SceneError::Invalid {
            origin: origin.to_string(),
            problem: problem.into(),
        }
    }
    pub(crate) fn light(origin: &str, light: &str, problem: impl Into<String>) -> Self {
        SceneError::Light {
            origin: origin.to_string(),
            light: light.to_string(),
            problem: problem.into(),
        }
    }
}
