//! Named terms beyond the report's model, each a physically meaningful change of one or two
//! parameters. All are off unless a material file (its `extensions` block) switches them on,
//! and with all of them off the model is the listing to the bit.
//!
//! The catalog follows the report's own list of shortcomings (Sections III.2, V, VII) and the
//! usual suspects of textile drop tests; `diagnose` fits them and `synth` plants them.

use serde::{Deserialize, Serialize};

/// Interval and held-out gain of a fitted parameter, as `diagnose` writes it (informative).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fitted {
    /// 95 % interval of each parameter, in the order of the extension's fields.
    pub intervals: Vec<(f64, f64)>,
    /// Held-out error reduction (%), with its 95 % interval.
    pub gain_pct: f64,
    pub gain_interval_pct: (f64, f64),
}

macro_rules! extension {
    ($(#[$doc:meta])* $name:ident { $($(#[$fdoc:meta])* $field:ident),* }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name {
            $($(#[$fdoc])* pub $field: f64,)*
            #[serde(default, skip_serializing_if = "Option::is_none")]
            pub fitted: Option<Fitted>,
        }
    };
}

extension!(
    /// Repeated loading after the load has returned to zero: the transformed strain is
    /// `ELOT' = ELM * (ELOT/ELM)^exponent` (1 = the report; above 1 softer toe, steeper near
    /// the vertex). The report's main shortcoming (8F1 against 1F3, 2F3).
    ReloadStiffening { exponent });
extension!(
    /// Repeated loading does not repeat the shape of the first loading (warp's hump): the
    /// reload curve is blended with the chord to the vertex, `(1-a) FSR + a * FS(ELM) ELOT/ELM`.
    HumpNotRepeated { blend });
extension!(
    /// Creep strain rate times `factor` while TF is below the end of primary creep (TC(5)).
    /// The report found primary creep 3-4 times low.
    PrimaryCreepScale { factor });
extension!(
    /// Accelerating creep: the creep rate times `1 + (EC/onset_strain)^3`.
    TertiaryCreep { onset_strain });
extension!(
    /// Residual strain relaxes over `seconds` of zero load instead of the listing's 0.3 s.
    RelaxationTime { seconds });
extension!(
    /// Loading stiffness times `1 + beta * log10(DELOMAX / 1 s^-1)`, beyond what creep gives.
    RateStiffening { beta });
extension!(
    /// Loading stiffness times `1 - per_degf * (T - 77 degF)` for a test at temperature T.
    TemperatureSoftening { per_degf });
extension!(
    /// Loading stiffness times `1 + gain * (1 - exp(-(n-1)))` in the n-th loading cycle.
    CyclicStiffening { gain });
extension!(
    /// Unloading decrement FD times `factor` (the report's KDP as a fitted parameter).
    DampingScale { factor });
extension!(
    /// Rupture: the tension falls to zero, for good, once the strain reaches `strain`.
    Rupture { strain });
extension!(
    /// Residual strain ELR times `factor` (the report's KRL as a fitted parameter).
    ResidualStrainScale { factor });
extension!(
    /// Creep strain rate times `factor` at every time, primary and secondary (the report's KCR
    /// as a fitted parameter; `PrimaryCreepScale` acts only before TC(5)).
    CreepScale { factor });
extension!(
    /// Loading characteristic times `factor` along the whole curve, first loading and reloading.
    StiffnessScale { factor });

/// The extension block of a material file.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Extensions {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reload_stiffening: Option<ReloadStiffening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hump_not_repeated: Option<HumpNotRepeated>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub primary_creep_scale: Option<PrimaryCreepScale>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tertiary_creep: Option<TertiaryCreep>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub relaxation_time: Option<RelaxationTime>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_stiffening: Option<RateStiffening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_softening: Option<TemperatureSoftening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyclic_stiffening: Option<CyclicStiffening>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_scale: Option<DampingScale>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rupture: Option<Rupture>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual_strain_scale: Option<ResidualStrainScale>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub creep_scale: Option<CreepScale>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness_scale: Option<StiffnessScale>,
}

/// The reference temperature of `TemperatureSoftening`, degF (mid-range of 66-88 degF).
pub const REFERENCE_TEMPERATURE_DEGF: f64 = 77.0;

impl Extensions {
    pub fn is_empty(&self) -> bool {
        *self == Extensions::default()
    }

    /// Whether any term scales the loading stiffness (so the model computes the factor).
    pub fn scales_stiffness(&self) -> bool {
        self.rate_stiffening.is_some()
            || self.temperature_softening.is_some()
            || self.cyclic_stiffening.is_some()
            || self.stiffness_scale.is_some()
    }

    /// The loading-stiffness factor for the history's rate, the test's temperature and cycle.
    pub fn stiffness_factor(&self, delomax: f64, temperature_degf: Option<f64>, loading_cycle: u32) -> f64 {
        let mut f = self.stiffness_scale.as_ref().map_or(1.0, |s| s.factor);
        if let Some(r) = &self.rate_stiffening {
            f *= 1.0 + r.beta * delomax.max(1e-3).log10();
        }
        if let (Some(t), Some(temp)) = (&self.temperature_softening, temperature_degf) {
            f *= 1.0 - t.per_degf * (temp - REFERENCE_TEMPERATURE_DEGF);
        }
        if let Some(c) = &self.cyclic_stiffening {
            f *= 1.0 + c.gain * (1.0 - (-(loading_cycle.max(1) as f64 - 1.0)).exp());
        }
        f.max(0.0)
    }

    /// Every parameter with its name, for validation: `(field, value, must be positive)`.
    /// The extensions switched on, with their values, for titles and summaries
    /// ("reload_stiffening.exponent = 1.6"); `None` for the report's model.
    pub fn describe(&self) -> Option<String> {
        let p = self.parameters();
        if p.is_empty() {
            return None;
        }
        let parts: Vec<String> = p
            .iter()
            .map(|(name, v, _)| format!("{} = {v}", name.trim_start_matches("extensions.")))
            .collect();
        Some(parts.join(", "))
    }

    pub fn parameters(&self) -> Vec<(&'static str, f64, bool)> {
        let mut v = Vec::new();
        if let Some(e) = &self.reload_stiffening {
            v.push(("extensions.reload_stiffening.exponent", e.exponent, true));
        }
        if let Some(e) = &self.hump_not_repeated {
            v.push(("extensions.hump_not_repeated.blend", e.blend, false));
        }
        if let Some(e) = &self.primary_creep_scale {
            v.push(("extensions.primary_creep_scale.factor", e.factor, false));
        }
        if let Some(e) = &self.tertiary_creep {
            v.push(("extensions.tertiary_creep.onset_strain", e.onset_strain, true));
        }
        if let Some(e) = &self.relaxation_time {
            v.push(("extensions.relaxation_time.seconds", e.seconds, true));
        }
        if let Some(e) = &self.rate_stiffening {
            v.push(("extensions.rate_stiffening.beta", e.beta, false));
        }
        if let Some(e) = &self.temperature_softening {
            v.push(("extensions.temperature_softening.per_degf", e.per_degf, false));
        }
        if let Some(e) = &self.cyclic_stiffening {
            v.push(("extensions.cyclic_stiffening.gain", e.gain, false));
        }
        if let Some(e) = &self.damping_scale {
            v.push(("extensions.damping_scale.factor", e.factor, false));
        }
        if let Some(e) = &self.rupture {
            v.push(("extensions.rupture.strain", e.strain, true));
        }
        if let Some(e) = &self.residual_strain_scale {
            v.push(("extensions.residual_strain_scale.factor", e.factor, false));
        }
        if let Some(e) = &self.creep_scale {
            v.push(("extensions.creep_scale.factor", e.factor, false));
        }
        if let Some(e) = &self.stiffness_scale {
            v.push(("extensions.stiffness_scale.factor", e.factor, true));
        }
        v
    }
}
