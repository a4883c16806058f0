//! A material: the data of one Appendix B subroutine, read from JSON and checked.

use crate::core::extensions::Extensions;
use crate::core::spline::PiecewiseCubic;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The format tag every material file carries.
pub const MATERIAL_FORMAT: &str = "madlot-material/1";

/// The three materials of Appendix B, as shipped in `src/materials/`.
pub const BUILTIN: [(&str, &str); 3] = [
    ("cord", include_str!("../materials/cord.json")),
    ("warp", include_str!("../materials/warp.json")),
    ("fill", include_str!("../materials/fill.json")),
];

#[derive(Debug, thiserror::Error)]
pub enum MaterialError {
    #[error("material file {path}: {source}")]
    Io { path: String, source: std::io::Error },
    #[error("material {origin}: not valid material JSON: {source}")]
    Json { origin: String, source: serde_json::Error },
    #[error("material {origin}: field `{field}`: {reason}")]
    Invalid {
        origin: String,
        field: String,
        reason: String,
    },
    #[error("unknown material `{0}` (built in: cord, warp, fill; or give a path to a material file)")]
    Unknown(String),
    #[error("material file `{spec}` not found (looked for {tried})")]
    NotFound { spec: String, tried: String },
}

/// Unit of the material's load variables (FS, FD, FT, EXO, DPO, FC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum LoadUnit {
    /// Cords, webs, tapes: the load itself.
    #[serde(rename = "lbf")]
    Pound,
    /// Fabrics: load per inch of width; the total load is `FT * WIDTH`.
    #[serde(rename = "lbf/in")]
    PoundPerInch,
}

/// Creep strain-rate surface `CSR(TC, FC)` and the scalar applied to it in `P(3)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Creep {
    /// TC: cumulative time under load, s.
    pub times: Vec<f64>,
    /// FC: load, in the material's load unit.
    pub loads: Vec<f64>,
    /// One row per load FC(J): the creep strain rates at every TC(I), 1/s.
    pub rates: Vec<Vec<f64>>,
    /// The constant in `P(3) = DEC*KCR*factor` (the cord listing has 1.8, the fabrics none).
    pub rate_factor: f64,
}

/// Residual strain bounds `ELRL`, `ELRR` as cubics through the origin in `ELM`, plus an offset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResidualStrain {
    /// ELRLC: bound reached under continuous load (no relaxation).
    pub upper: [f64; 3],
    /// ELRRC: bound reached after `relaxation_time` at zero load.
    pub lower: [f64; 3],
    /// Constant added to both cubics (cord listing: 0.0018).
    pub offset: f64,
    /// Zero-load time over which ELR moves linearly from the upper to the lower bound, s.
    pub relaxation_time: f64,
}

/// The viscous damping factor VSFD: each listing has its own law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
pub enum Damping {
    /// Cord: `VSFD = intercept + rate_slope*DELOMAX`.
    Linear { intercept: f64, rate_slope: f64 },
    /// Warp: `VSFD = ((c3*DELOMAX + c2)*DELOMAX + c1)*DELOMAX`, coefficients `[c1, c2, c3]`.
    Cubic { coefficients: [f64; 3] },
    /// Fill: `VSFD = intercept + strain_gain*(max(ELM-threshold,0)/strain_scale) + rate_slope*DELOMAX`.
    StrainThreshold {
        intercept: f64,
        strain_gain: f64,
        strain_threshold: f64,
        strain_scale: f64,
        rate_slope: f64,
    },
}

/// The small constants the listings add to denominators and use as rate floors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Guards {
    /// Added to `ELM-ELR` in ELOT.
    pub elot: f64,
    /// Added to `ELM1-ELR` in ELS.
    pub els: f64,
    /// Added to `ELM-ELR` in FD3.
    pub fd3: f64,
    /// RMAXD1 when the strain rate is not negative.
    pub rmaxd1: f64,
    /// RMAXD2 when the strain rate is not negative.
    pub rmaxd2: f64,
}

/// KRL, KCR, KDP: the report's model-development factors (1 in the published model).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Factors {
    pub krl: f64,
    pub kcr: f64,
    pub kdp: f64,
}

impl Default for Factors {
    fn default() -> Self {
        Factors {
            krl: 1.0,
            kcr: 1.0,
            kdp: 1.0,
        }
    }
}

/// One material model: everything a listing of Appendix B holds as data.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    pub format: String,
    pub name: String,
    pub title: String,
    pub source: String,
    pub load_unit: LoadUnit,
    /// Minimum breaking strength in the load unit (FC(2) is 20 % of it).
    pub breaking_strength: f64,
    /// EXA, EXO, EXC: initial (and, through ELOT, repeated) loading FS(strain).
    pub loading: PiecewiseCubic,
    /// DPA, DPO, DPC: unloading decrement FD/RATIO as a function of ELS.
    pub unloading: PiecewiseCubic,
    pub creep: Creep,
    pub residual_strain: ResidualStrain,
    /// RATC: `RATIO = ((r3*ELM1 + r2)*ELM1 + r1)*ELM1`.
    pub ratio: [f64; 3],
    pub damping: Damping,
    /// Power on `DELO/RMAXD2` in the continuous-loading term (0.5 cord and warp, 1 fill).
    pub unloading_rate_exponent: f64,
    /// DELO above which the FORTRAN STOPs, 1/s.
    pub strain_rate_limit: f64,
    pub guards: Guards,
    #[serde(default)]
    pub factors: Factors,
    /// Terms beyond the report's model (off when absent).
    #[serde(default, skip_serializing_if = "Extensions::is_empty")]
    pub extensions: Extensions,
}

/// Where a material named by a user comes from: the one rule behind the command line, the
/// campaigns and the FMU's `material` parameter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A built-in material: its name and JSON text.
    Builtin(&'static str, &'static str),
    /// A material file.
    File(PathBuf),
}

impl Source {
    /// A built-in name (cord, warp, fill), or else a file path: absolute, or relative to the
    /// first of `bases` that holds it (the working directory when `bases` is empty). A missing
    /// file is `NotFound`, naming every place looked in; a name that is no file name (no `.` or
    /// `/`) and no built-in is `Unknown`.
    pub fn resolve(spec: &str, bases: &[&Path]) -> Result<Source, MaterialError> {
        if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == spec) {
            return Ok(Source::Builtin(name, text));
        }
        if spec.is_empty() {
            return Err(MaterialError::Unknown(spec.to_string()));
        }
        let p = Path::new(spec);
        let tried: Vec<PathBuf> = if p.is_absolute() || bases.is_empty() {
            vec![p.to_path_buf()]
        } else {
            bases.iter().map(|b| b.join(p)).collect()
        };
        if let Some(found) = tried.iter().find(|c| c.is_file()) {
            return Ok(Source::File(found.clone()));
        }
        if !spec.contains(['.', '/', '\\']) {
            return Err(MaterialError::Unknown(spec.to_string()));
        }
        let tried: Vec<String> = tried.iter().map(|t| t.display().to_string()).collect();
        Err(MaterialError::NotFound {
            spec: spec.to_string(),
            tried: tried.join(", then "),
        })
    }

    /// The JSON text, and the name of its origin for error messages.
    pub fn read(&self) -> Result<(String, String), MaterialError> {
        match self {
            Source::Builtin(name, text) => Ok((text.to_string(), format!("built-in `{name}`"))),
            Source::File(path) => {
                let text = std::fs::read_to_string(path).map_err(|source| MaterialError::Io {
                    path: path.display().to_string(),
                    source,
                })?;
                Ok((text, path.display().to_string()))
            }
        }
    }
}

impl Material {
    /// Parse only, without any check (for `madlot check-material`, which reports every check).
    pub fn parse(text: &str, origin: &str) -> Result<Material, MaterialError> {
        serde_json::from_str(text).map_err(|source| MaterialError::Json {
            origin: origin.to_string(),
            source,
        })
    }

    /// A built-in material by name.
    pub fn builtin(name: &str) -> Result<Material, MaterialError> {
        let (_, text) = BUILTIN
            .iter()
            .find(|(n, _)| *n == name)
            .ok_or_else(|| MaterialError::Unknown(name.to_string()))?;
        Material::from_json(text, &format!("built-in `{name}`"))
    }

    /// A built-in name, or else a path to a material file (relative to the working directory).
    pub fn load(name_or_path: &str) -> Result<Material, MaterialError> {
        Material::resolve(name_or_path, &[])
    }

    /// A built-in name, or else a material file, relative paths taken from the first of `bases`
    /// that holds it (see [`Source::resolve`]).
    pub fn resolve(spec: &str, bases: &[&Path]) -> Result<Material, MaterialError> {
        let (text, origin) = Source::resolve(spec, bases)?.read()?;
        Material::from_json(&text, &origin)
    }

    pub fn from_file(path: &Path) -> Result<Material, MaterialError> {
        let text = std::fs::read_to_string(path).map_err(|source| MaterialError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Material::from_json(&text, &path.display().to_string())
    }

    /// Parse and validate; `origin` names the file in every error.
    pub fn from_json(text: &str, origin: &str) -> Result<Material, MaterialError> {
        let m = Material::parse(text, origin)?;
        m.validate().map_err(|(field, reason)| MaterialError::Invalid {
            origin: origin.to_string(),
            field,
            reason,
        })?;
        Ok(m)
    }

    /// The strain range in which the loading spline is defined: `[EXA(1), EXA(6))`.
    pub fn valid_strain(&self) -> (f64, f64) {
        (self.loading.knots[0], *self.loading.knots.last().unwrap())
    }

    /// Sample width to use when none is given: 1 for cords (the listing's convention).
    pub fn is_fabric(&self) -> bool {
        self.load_unit == LoadUnit::PoundPerInch
    }
}

/// `((c3*e + c2)*e + c1)*e`: the listings' cubics through the origin (RATC, ELRLC, ELRRC), in
/// their Horner order.
#[inline]
pub fn cubic_through_origin(c: &[f64; 3], e: f64) -> f64 {
    ((c[2] * e + c[1]) * e + c[0]) * e
}

impl Damping {
    /// VSFD at the largest strain `elm` and strain rate `delomax`, by the listing's law.
    #[inline]
    pub fn vsfd(&self, elm: f64, delomax: f64) -> f64 {
        match *self {
            Damping::Linear { intercept, rate_slope } => intercept + rate_slope * delomax,
            Damping::Cubic {
                coefficients: [c1, c2, c3],
            } => ((c3 * delomax + c2) * delomax + c1) * delomax,
            Damping::StrainThreshold {
                intercept,
                strain_gain,
                strain_threshold,
                strain_scale,
                rate_slope,
            } => {
                let vsfdm = crate::core::fortran::fsw(elm - strain_threshold, 0.0, 0.0, elm - strain_threshold);
                intercept + strain_gain * (vsfdm / strain_scale) + rate_slope * delomax
            }
        }
    }
}

impl Creep {
    /// `P(3)` of the listing for a time under load `tf` and a load `ft` (material unit), with
    /// KCR = 1 and no extension: the table interpolated (TBL2), zero at no load and after the
    /// table's last time, times `rate_factor`. For tools that need the creep rate without a
    /// model (the material builder); the model itself evaluates it in its own statement order.
    pub fn rate_at(&self, tf: f64, ft: f64) -> f64 {
        let last = self.times[self.times.len() - 1];
        if ft <= 0.0 || tf > last || tf.is_nan() {
            return 0.0;
        }
        let csr = self.rates.concat();
        let dec = crate::core::fortran::tbl2(&self.times, &self.loads, &csr, self.times.len(), tf, ft)
            .0
            .unwrap_or(0.0);
        dec * self.rate_factor
    }
}
