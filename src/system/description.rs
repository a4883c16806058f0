//! The system file (`madlot-system/1`): the Parachute's parameters, every line's parameters
//! and per-line overrides, the communication step and stop time. Every name is checked against
//! the units' variable tables, every value against its type and bound, so an error names the
//! field before any simulator sees the file.

use crate::core::material::{Material, Source};
use crate::fmi::parachute_variables::{self, MAX_LINES};
use crate::fmi::variables::{Causality, Interface, NYLON_LINE, Start, Variable};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

pub const FORMAT: &str = "madlot-system/1";

/// The file as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SystemFile {
    format: String,
    name: String,
    #[serde(default)]
    description: String,
    step_size_s: f64,
    stop_time_s: f64,
    /// libcosim's worker threads for stepping the units (`numWorkerThreads` of the OSP
    /// annotation); absent: libcosim's default, one per core; 0: all in the calling thread.
    #[serde(default)]
    worker_threads: Option<u32>,
    lines: usize,
    /// Parachute parameters by their FMI names.
    #[serde(default)]
    parachute: BTreeMap<String, serde_json::Value>,
    /// Every line's NylonLine parameters by their FMI names.
    #[serde(default)]
    line: BTreeMap<String, serde_json::Value>,
    /// Line number (1-based) to the parameters that differ from `line`.
    #[serde(default)]
    line_overrides: BTreeMap<String, BTreeMap<String, serde_json::Value>>,
}

/// A parameter value of the type its variable has.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Boolean(bool),
    String(String),
}

/// One instance of the system: its name, its unit and its parameter values.
#[derive(Debug, Clone)]
pub struct Component {
    pub name: String,
    pub unit: &'static Interface,
    pub parameters: Vec<(String, Value)>,
}

/// A checked system.
#[derive(Debug, Clone)]
pub struct System {
    pub name: String,
    pub description: String,
    pub step_size: f64,
    pub stop_time: f64,
    pub worker_threads: Option<u32>,
    pub lines: usize,
    /// The Parachute first, then `line1` to `lineN`.
    pub components: Vec<Component>,
}

#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    #[error("{0}: cannot read: {1}")]
    Io(String, std::io::Error),
    #[error("{0}: not a system file: {1}")]
    Json(String, serde_json::Error),
    #[error("{0}: {1}")]
    Material(String, crate::core::material::MaterialError),
    #[error("{origin}: {path}: {message}")]
    Field {
        origin: String,
        path: String,
        message: String,
    },
}

/// The name of line `i` (1-based) in the system.
pub fn line_name(i: usize) -> String {
    format!("line{i}")
}

impl System {
    pub fn load(path: &std::path::Path) -> Result<System, SystemError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SystemError::Io(origin.clone(), e))?;
        System::from_json(&text, &origin)
    }

    pub fn from_json(text: &str, origin: &str) -> Result<System, SystemError> {
        let f: SystemFile = serde_json::from_str(text).map_err(|e| SystemError::Json(origin.into(), e))?;
        let err = |path: &str, message: String| SystemError::Field {
            origin: origin.into(),
            path: path.into(),
            message,
        };
        if f.format != FORMAT {
            return Err(err("format", format!("must be \"{FORMAT}\", found \"{}\"", f.format)));
        }
        if !(f.step_size_s.is_finite() && f.step_size_s > 0.0) {
            return Err(err("step_size_s", format!("must be positive, found {}", f.step_size_s)));
        }
        if !(f.stop_time_s.is_finite() && f.stop_time_s >= f.step_size_s) {
            return Err(err(
                "stop_time_s",
                format!("must be at least one step, found {}", f.stop_time_s),
            ));
        }
        let Some((parachute, _)) = parachute_variables::parachute(f.lines) else {
            return Err(err("lines", format!("must be 1 to {MAX_LINES}, found {}", f.lines)));
        };
        let mut components = vec![Component {
            name: "parachute".into(),
            unit: parachute,
            parameters: values(parachute, &f.parachute, "parachute").map_err(|(p, m)| err(&p, m))?,
        }];
        for key in f.line_overrides.keys() {
            if !key.parse::<usize>().is_ok_and(|i| (1..=f.lines).contains(&i)) {
                return Err(err(
                    &format!("line_overrides.{key}"),
                    format!("must name a line from 1 to {}", f.lines),
                ));
            }
        }
        for i in 1..=f.lines {
            let mut merged = f.line.clone();
            if let Some(o) = f.line_overrides.get(&i.to_string()) {
                merged.extend(o.clone());
            }
            let at = if f.line_overrides.contains_key(&i.to_string()) {
                format!("line_overrides.{i}")
            } else {
                "line".into()
            };
            components.push(Component {
                name: line_name(i),
                unit: &NYLON_LINE,
                parameters: values(&NYLON_LINE, &merged, &at).map_err(|(p, m)| err(&p, m))?,
            });
        }
        Ok(System {
            name: f.name,
            description: f.description,
            step_size: f.step_size_s,
            stop_time: f.stop_time_s,
            worker_threads: f.worker_threads,
            lines: f.lines,
            components,
        })
    }
}

impl System {
    /// Makes the system carry its material files: every line's `material` that names a file
    /// (relative to `base`, the system file's folder) is read, checked, and renamed to its file
    /// name, to be packaged in the NylonLine FMU's `resources/` (where the unit looks first).
    /// Returns the files (name, JSON text), each once.
    pub fn bundle_materials(&mut self, base: &Path) -> Result<Vec<(String, String)>, SystemError> {
        let mut files: Vec<(String, String)> = Vec::new();
        for c in &mut self.components {
            for (name, value) in &mut c.parameters {
                let Value::String(spec) = value else { continue };
                if name != "material" {
                    continue;
                }
                let at = format!("{}.material", c.name);
                let source = Source::resolve(spec, &[base]).map_err(|e| SystemError::Material(at.clone(), e))?;
                let Source::File(path) = &source else { continue };
                let (text, origin) = source.read().map_err(|e| SystemError::Material(at.clone(), e))?;
                Material::from_json(&text, &origin).map_err(|e| SystemError::Material(at.clone(), e))?;
                let file = path
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default();
                match files.iter().find(|(n, _)| *n == file) {
                    Some((_, t)) if *t != text => {
                        return Err(SystemError::Field {
                            origin: origin.clone(),
                            path: at,
                            message: format!("another material file is also called {file}"),
                        });
                    }
                    Some(_) => {}
                    None => files.push((file.clone(), text)),
                }
                *spec = file;
            }
        }
        Ok(files)
    }
}

/// The values of `given` checked against `unit`'s parameters; `Err((path, message))`.
fn values(
    unit: &Interface,
    given: &BTreeMap<String, serde_json::Value>,
    at: &str,
) -> Result<Vec<(String, Value)>, (String, String)> {
    let mut out = Vec::with_capacity(given.len());
    for (name, v) in given {
        let path = format!("{at}.{name}");
        let var = unit
            .named(name)
            .filter(|x| x.causality == Causality::Parameter)
            .ok_or_else(|| {
                (
                    path.clone(),
                    format!("{} has no parameter {name}", unit.model_identifier),
                )
            })?;
        out.push((name.clone(), value(var, v).map_err(|m| (path, m))?));
    }
    Ok(out)
}

fn value(var: &Variable, v: &serde_json::Value) -> Result<Value, String> {
    match (var.start, v) {
        (Start::Real(_), serde_json::Value::Number(n)) => {
            let x = n.as_f64().ok_or("is not a number")?;
            if !x.is_finite() || !var.bound.admits(x) {
                return Err(format!("{}, found {x}", var.bound.requirement()));
            }
            Ok(Value::Real(x))
        }
        (Start::Boolean(_), serde_json::Value::Bool(b)) => Ok(Value::Boolean(*b)),
        (Start::String(_), serde_json::Value::String(s)) => Ok(Value::String(s.clone())),
        (s, _) => Err(format!("must be a {}, found {v}", s.type_name())),
    }
}
