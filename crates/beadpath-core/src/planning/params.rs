//! Parameters as data: a spec per parameter (name, default, range, doc), and the
//! resolved values a planner reads.

use crate::error::{Error, Result};
use std::collections::BTreeMap;

/// One planner parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Name, as in PythonRobotics where the paper relies on it.
    pub name: &'static str,
    /// Default value (Table 1 of the paper where it gives one).
    pub default: f64,
    /// Smallest allowed value (inclusive).
    pub min: f64,
    /// Largest allowed value (inclusive).
    pub max: f64,
    /// True when the value must be a whole number.
    pub integer: bool,
    /// Unit and meaning.
    pub doc: &'static str,
}

/// Resolved parameter values: every spec'd parameter has a value.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Params {
    values: BTreeMap<&'static str, f64>,
}

impl Params {
    /// Check user values against the specs and fill in defaults.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for an unknown name, a non-finite value, a value out
    /// of range, or a fraction where a whole number is needed.
    pub fn resolve(planner: &str, specs: &[ParamSpec], given: &[(String, f64)]) -> Result<Self> {
        let mut values: BTreeMap<&'static str, f64> =
            specs.iter().map(|s| (s.name, s.default)).collect();
        for (name, value) in given {
            let Some(spec) = specs.iter().find(|s| s.name == name) else {
                let known: Vec<&str> = specs.iter().map(|s| s.name).collect();
                return Err(Error::invalid(
                    name.clone(),
                    value,
                    format!(
                        "planner {planner:?} has no such parameter; known: {}",
                        known.join(", ")
                    ),
                ));
            };
            let v = *value;
            if !v.is_finite() {
                return Err(Error::invalid(name.clone(), v, "must be a finite number"));
            }
            if v < spec.min || v > spec.max {
                return Err(Error::invalid(
                    name.clone(),
                    v,
                    format!("must be in [{}, {}] ({})", spec.min, spec.max, spec.doc),
                ));
            }
            if spec.integer && v.fract() != 0.0 {
                return Err(Error::invalid(name.clone(), v, "must be a whole number"));
            }
            values.insert(spec.name, v);
        }
        Ok(Self { values })
    }

    /// The value of a parameter.
    ///
    /// # Panics
    /// When `name` is not one of the planner's specs (a programming error).
    #[must_use]
    pub fn get(&self, name: &str) -> f64 {
        self.values[name]
    }

    /// The value as an unsigned integer (for `integer` specs).
    #[must_use]
    pub fn get_usize(&self, name: &str) -> usize {
        self.get(name) as usize
    }

    /// All values, by name.
    #[must_use]
    pub fn values(&self) -> &BTreeMap<&'static str, f64> {
        &self.values
    }
}
