//! Configurations from Python: a TOML path (the CLI's schema and messages), keyword sections
//! over it (`controller={"speed_gain": 1.2}`), or the built-in reference.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ferrocam_cli::config::Config;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::argument;

/// What a config is read from; `Send`, so the reading runs with the GIL released.
#[derive(Debug, Clone, Default)]
pub struct Source {
    path: Option<PathBuf>,
    sections: toml::Table,
}

impl Source {
    /// `path` (None: the reference) with the keyword `sections` (each a dict of keys) over it.
    pub fn new(path: Option<PathBuf>, sections: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut table = toml::Table::new();
        if let Some(sections) = sections {
            for (name, value) in sections.iter() {
                let name: String = name.extract()?;
                let Ok(keys) = value.cast::<PyDict>() else {
                    return Err(argument(format!(
                        "the section {name}= must be a dict of keys, got {}",
                        value.get_type().name()?
                    )));
                };
                table.insert(name.clone(), to_toml(keys.as_any(), &name)?);
            }
        }
        Ok(Self {
            path,
            sections: table,
        })
    }

    /// The config: the file (or the reference) with the sections' keys replacing its own.
    ///
    /// # Errors
    /// An unreadable file, or a schema error naming the file (or the keyword section), the
    /// line and the key.
    pub fn read(&self) -> Result<Config> {
        let mut table = match &self.path {
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read config file {}", path.display()))?;
                toml::from_str::<toml::Table>(&text)
                    .with_context(|| format!("invalid config file {}", path.display()))?
            }
            None => toml::Table::new(),
        };
        for (name, value) in &self.sections {
            match (table.get_mut(name), value) {
                (Some(toml::Value::Table(own)), toml::Value::Table(keys)) => {
                    own.extend(keys.clone());
                }
                _ => {
                    table.insert(name.clone(), value.clone());
                }
            }
        }
        let text = toml::to_string(&table).context("the keyword sections")?;
        Config::from_toml(&text, self.path.as_deref().map(Path::new))
    }
}

/// A Python value as a TOML value (`what` names it in errors).
fn to_toml(value: &Bound<'_, PyAny>, what: &str) -> PyResult<toml::Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(value.extract()?));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let k: String = k.extract()?;
            let inner = format!("{what}.{k}");
            table.insert(k, to_toml(&v, &inner)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>()
        || value.is_instance_of::<PyTuple>()
        || value.hasattr("tolist")?
    {
        let list = if value.hasattr("tolist")? {
            value.call_method0("tolist")?
        } else {
            value.clone()
        };
        if let Ok(items) = list.cast::<PyList>() {
            let items = items
                .iter()
                .enumerate()
                .map(|(i, v)| to_toml(&v, &format!("{what}[{i}]")))
                .collect::<PyResult<Vec<_>>>()?;
            return Ok(toml::Value::Array(items));
        }
        if let Ok(items) = list.cast::<PyTuple>() {
            let items = items
                .iter()
                .enumerate()
                .map(|(i, v)| to_toml(&v, &format!("{what}[{i}]")))
                .collect::<PyResult<Vec<_>>>()?;
            return Ok(toml::Value::Array(items));
        }
        return to_toml(&list, what);
    }
    Err(argument(format!(
        "{what} must be a bool, number, string, list or dict, got {}",
        value.get_type().name()?
    )))
}
