//! Reading scenario files (TOML).

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use std::path::Path;

/// Text of `scenarios/paper.toml`, built into the binary.
pub const PAPER_TOML: &str = include_str!("../../scenarios/paper.toml");

/// Parse a scenario from TOML text; errors name the key (dotted path).
/// `origin` names the source in messages (a path, or "built-in").
pub fn parse_scenario(text: &str, origin: &str) -> Result<Scenario> {
    let value: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| Error::input(origin, format!("TOML syntax error: {e}")))?;
    for (key, v) in &value {
        if !v.is_table() {
            return Err(Error::input(
                key.as_str(),
                format!(
                    "is of TOML type {} but must be a section; allowed: a table such as [{key}] with named keys (in {origin})",
                    v.type_str()
                ),
            ));
        }
    }
    let scenario: Scenario = serde_path_to_error::deserialize(value).map_err(|e| {
        let path = e.path().to_string();
        let field = if path.is_empty() || path == "." {
            origin.to_string()
        } else {
            path
        };
        Error::input(field, format!("{} (in {origin})", e.inner()))
    })?;
    Ok(scenario)
}

/// Load a scenario file, or the built-in Table-1 scenario when `path` is None.
/// The result is not yet validated (overrides may follow).
pub fn load_scenario(path: Option<&Path>) -> Result<Scenario> {
    match path {
        None => parse_scenario(PAPER_TOML, "built-in scenario"),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                Error::input("SCENARIO", format!("cannot read {}: {e}", p.display()))
            })?;
            parse_scenario(&text, &p.display().to_string())
        }
    }
}
