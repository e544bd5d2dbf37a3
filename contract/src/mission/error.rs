//! Why a mission is refused.

use std::fmt;

/// One thing wrong in a mission file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Problem {
    /// Where: a path into the file such as `tasks[2].waypoint` or `safety_zone.points`.
    pub place: String,
    /// Why it is refused.
    pub why: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.place, self.why)
    }
}

/// Why a mission was refused.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// The file could not be read.
    #[error("{source_name}: cannot read the mission: {error}")]
    Io {
        /// The file.
        source_name: String,
        /// The cause.
        #[source]
        error: std::io::Error,
    },
    /// The file is not valid TOML or does not have the mission's shape (unknown or missing
    /// keys, wrong types). The message carries the line and column.
    #[error("{source_name}: {message}")]
    Parse {
        /// The file.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// The file parsed but its content is refused.
    #[error("{source_name}: invalid mission:{}", list(problems))]
    Invalid {
        /// The file.
        source_name: String,
        /// Everything found wrong, in file order.
        problems: Vec<Problem>,
    },
}

fn list(problems: &[Problem]) -> String {
    problems.iter().map(|p| format!("\n  {p}")).collect()
}

impl MissionError {
    /// The problems of an [`MissionError::Invalid`], empty for the other kinds.
    pub fn problems(&self) -> &[Problem] {
        match self {
            MissionError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}
