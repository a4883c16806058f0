//! The candidate causes `diagnose` judges and `synth` plants: each a named term of one parameter,
//! either of the rig and its measurement chain or of the material model (`extensions`).

use crate::core::extensions::Fitted;
use crate::core::material::Material;
use serde::{Deserialize, Serialize};

/// The catalog of candidate causes. Ids are snake case, in JSON and on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Candidate {
    LoadGain,
    DisplacementGain,
    RailFriction,
    ChannelLag,
    ReloadStiffening,
    HumpNotRepeated,
    PrimaryCreepScale,
    TertiaryCreep,
    RelaxationTime,
    RateStiffening,
    TemperatureSoftening,
    CyclicStiffening,
    DampingScale,
    Rupture,
    ResidualStrainScale,
    CreepScale,
    StiffnessScale,
}

pub const ALL: [Candidate; 17] = [
    Candidate::LoadGain,
    Candidate::DisplacementGain,
    Candidate::RailFriction,
    Candidate::ChannelLag,
    Candidate::ReloadStiffening,
    Candidate::HumpNotRepeated,
    Candidate::PrimaryCreepScale,
    Candidate::TertiaryCreep,
    Candidate::RelaxationTime,
    Candidate::RateStiffening,
    Candidate::TemperatureSoftening,
    Candidate::CyclicStiffening,
    Candidate::DampingScale,
    Candidate::Rupture,
    Candidate::ResidualStrainScale,
    Candidate::CreepScale,
    Candidate::StiffnessScale,
];

/// Where a candidate acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Domain {
    /// The measurement chain: changes the recorded traces, not the sled.
    Measurement,
    /// The rig: changes the sled's motion.
    Rig,
    /// The material: an extension of the model, written into the extended material.
    Material,
}

/// What a candidate is, and how to judge it.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Info {
    pub id: &'static str,
    pub domain: Domain,
    /// The parameter's name and unit.
    pub parameter: &'static str,
    /// The value that leaves the baseline unchanged.
    pub neutral: f64,
    /// Plausible range for fitting and for planting.
    pub range: (f64, f64),
    /// Finite-difference step for its signature.
    pub step: f64,
    /// The experiment that reveals it where drop tests cannot.
    pub reveals: &'static str,
}

/// What each candidate is, in the order of [`Candidate`]'s variants.
const INFO: [Info; 17] = [
    // LoadGain
    i(
        "load_gain",
        Domain::Measurement,
        "gain error of the load channel (fraction)",
        0.0,
        (-0.15, 0.15),
        0.02,
        "a dead-weight calibration of the load link",
    ),
    // DisplacementGain
    i(
        "displacement_gain",
        Domain::Measurement,
        "gain error of the displacement channel (fraction)",
        0.0,
        (-0.15, 0.15),
        0.02,
        "a static calibration of the LVDT",
    ),
    // RailFriction
    i(
        "rail_friction",
        Domain::Rig,
        "Coulomb friction, fraction of sled weight",
        0.0,
        (0.0, 0.1),
        0.01,
        "a free drop without sample (time of fall)",
    ),
    // ChannelLag
    i(
        "channel_lag",
        Domain::Measurement,
        "delay of displacement behind load (s)",
        0.0,
        (-0.01, 0.01),
        0.001,
        "a step input to both channels",
    ),
    // ReloadStiffening
    i(
        "reload_stiffening",
        Domain::Material,
        "reload exponent after slack (1 = report)",
        1.0,
        (0.4, 2.5),
        0.15,
        "repeated drops with and without slack between loadings",
    ),
    // HumpNotRepeated
    i(
        "hump_not_repeated",
        Domain::Material,
        "blend of the reload curve toward the chord (0 = report)",
        0.0,
        (0.0, 1.0),
        0.2,
        "cyclic pulls below the first maximum strain",
    ),
    // PrimaryCreepScale
    i(
        "primary_creep_scale",
        Domain::Material,
        "factor on the primary creep rate (1 = report)",
        1.0,
        (0.2, 5.0),
        0.5,
        "a creep test with the load applied fast",
    ),
    // TertiaryCreep
    i(
        "tertiary_creep",
        Domain::Material,
        "1/onset creep strain (0 = none; onset at 5 % creep strain or more)",
        0.0,
        (0.0, 20.0),
        10.0,
        "a creep test at high load to rupture, or a slow static pull to rupture",
    ),
    // RelaxationTime
    i(
        "relaxation_time",
        Domain::Material,
        "relaxation time at zero load (s; report 0.3)",
        0.3,
        (0.03, 10.0),
        1.0,
        "drops with long and short slack intervals",
    ),
    // RateStiffening
    i(
        "rate_stiffening",
        Domain::Material,
        "stiffness per decade of strain rate (fraction)",
        0.0,
        (-0.2, 0.3),
        0.05,
        "static pulls at several strain rates",
    ),
    // TemperatureSoftening
    i(
        "temperature_softening",
        Domain::Material,
        "stiffness loss per degF above 77 degF (fraction)",
        0.0,
        (-0.02, 0.03),
        0.003,
        "repeat a condition at controlled temperatures",
    ),
    // CyclicStiffening
    i(
        "cyclic_stiffening",
        Domain::Material,
        "stiffness gain with loading cycles (fraction)",
        0.0,
        (-0.3, 0.6),
        0.1,
        "many cycles without slack",
    ),
    // DampingScale
    i(
        "damping_scale",
        Domain::Material,
        "factor on the unloading decrement FD (1 = report)",
        1.0,
        (0.3, 3.0),
        0.2,
        "loops at several strain rates",
    ),
    // Rupture
    i(
        "rupture",
        Domain::Material,
        "strain at rupture",
        f64::INFINITY,
        (0.05, 0.6),
        0.02,
        "drops to rupture at several energies",
    ),
    // ResidualStrainScale
    i(
        "residual_strain_scale",
        Domain::Material,
        "factor on the residual strain ELR (the report's KRL, 1 = report)",
        1.0,
        (0.3, 3.0),
        0.2,
        "repeated drops: the slack length after each loading",
    ),
    // CreepScale
    i(
        "creep_scale",
        Domain::Material,
        "factor on the creep strain rate, primary and secondary (the report's KCR, 1 = report)",
        1.0,
        (0.2, 5.0),
        0.5,
        "creep tests longer than the primary creep (1.8 s)",
    ),
    // StiffnessScale
    i(
        "stiffness_scale",
        Domain::Material,
        "factor on the loading characteristic (1 = report)",
        1.0,
        (0.7, 1.4),
        0.05,
        "a slow static pull: load against strain",
    ),
];

#[allow(clippy::too_many_arguments)]
const fn i(
    id: &'static str,
    domain: Domain,
    parameter: &'static str,
    neutral: f64,
    range: (f64, f64),
    step: f64,
    reveals: &'static str,
) -> Info {
    Info {
        id,
        domain,
        parameter,
        neutral,
        range,
        step,
        reveals,
    }
}

impl Candidate {
    pub fn info(self) -> Info {
        INFO[self as usize]
    }

    /// A term that acts only past a threshold, so that its cost has a cliff where the
    /// threshold enters the tests (tertiary creep: the runaway once its onset is reached).
    pub fn has_threshold(self) -> bool {
        matches!(self, Candidate::TertiaryCreep)
    }

    pub fn id(self) -> &'static str {
        self.info().id
    }

    pub fn from_id(id: &str) -> Option<Candidate> {
        ALL.iter().copied().find(|c| c.id() == id)
    }

    /// The material with this candidate's term at parameter value `v` (material candidates).
    pub fn apply_to_material(self, m: &mut Material, v: f64) {
        let e = &mut m.extensions;
        use Candidate::*;
        match self {
            ReloadStiffening => {
                e.reload_stiffening = Some(crate::core::extensions::ReloadStiffening {
                    exponent: v,
                    fitted: None,
                })
            }
            HumpNotRepeated => {
                e.hump_not_repeated = Some(crate::core::extensions::HumpNotRepeated {
                    blend: v.clamp(0.0, 1.0),
                    fitted: None,
                })
            }
            PrimaryCreepScale => {
                e.primary_creep_scale = Some(crate::core::extensions::PrimaryCreepScale {
                    factor: v.max(0.0),
                    fitted: None,
                })
            }
            TertiaryCreep => {
                e.tertiary_creep = (v > 0.0).then(|| crate::core::extensions::TertiaryCreep {
                    onset_strain: 1.0 / v,
                    fitted: None,
                })
            }
            RelaxationTime => {
                e.relaxation_time = Some(crate::core::extensions::RelaxationTime {
                    seconds: v.max(1e-3),
                    fitted: None,
                })
            }
            RateStiffening => {
                e.rate_stiffening = Some(crate::core::extensions::RateStiffening { beta: v, fitted: None })
            }
            TemperatureSoftening => {
                e.temperature_softening = Some(crate::core::extensions::TemperatureSoftening {
                    per_degf: v,
                    fitted: None,
                })
            }
            CyclicStiffening => {
                e.cyclic_stiffening = Some(crate::core::extensions::CyclicStiffening { gain: v, fitted: None })
            }
            DampingScale => {
                e.damping_scale = Some(crate::core::extensions::DampingScale {
                    factor: v.max(0.0),
                    fitted: None,
                })
            }
            Rupture => {
                e.rupture = v.is_finite().then_some(crate::core::extensions::Rupture {
                    strain: v,
                    fitted: None,
                })
            }
            ResidualStrainScale => {
                e.residual_strain_scale = Some(crate::core::extensions::ResidualStrainScale {
                    factor: v.max(0.0),
                    fitted: None,
                })
            }
            CreepScale => {
                e.creep_scale = Some(crate::core::extensions::CreepScale {
                    factor: v.max(0.0),
                    fitted: None,
                })
            }
            StiffnessScale => {
                e.stiffness_scale = Some(crate::core::extensions::StiffnessScale {
                    factor: v.max(1e-3),
                    fitted: None,
                })
            }
            LoadGain | DisplacementGain | RailFriction | ChannelLag => {}
        }
    }

    /// Attach the fit's intervals and gain to the material's extension entry.
    pub fn annotate(self, m: &mut Material, fitted: Fitted) {
        let e = &mut m.extensions;
        use Candidate::*;
        let f = Some(fitted);
        match self {
            ReloadStiffening => e.reload_stiffening.iter_mut().for_each(|x| x.fitted = f.clone()),
            HumpNotRepeated => e.hump_not_repeated.iter_mut().for_each(|x| x.fitted = f.clone()),
            PrimaryCreepScale => e.primary_creep_scale.iter_mut().for_each(|x| x.fitted = f.clone()),
            TertiaryCreep => e.tertiary_creep.iter_mut().for_each(|x| x.fitted = f.clone()),
            RelaxationTime => e.relaxation_time.iter_mut().for_each(|x| x.fitted = f.clone()),
            RateStiffening => e.rate_stiffening.iter_mut().for_each(|x| x.fitted = f.clone()),
            TemperatureSoftening => e.temperature_softening.iter_mut().for_each(|x| x.fitted = f.clone()),
            CyclicStiffening => e.cyclic_stiffening.iter_mut().for_each(|x| x.fitted = f.clone()),
            DampingScale => e.damping_scale.iter_mut().for_each(|x| x.fitted = f.clone()),
            Rupture => e.rupture.iter_mut().for_each(|x| x.fitted = f.clone()),
            ResidualStrainScale => e.residual_strain_scale.iter_mut().for_each(|x| x.fitted = f.clone()),
            CreepScale => e.creep_scale.iter_mut().for_each(|x| x.fitted = f.clone()),
            StiffnessScale => e.stiffness_scale.iter_mut().for_each(|x| x.fitted = f.clone()),
            LoadGain | DisplacementGain | RailFriction | ChannelLag => {}
        }
    }
}

/// A candidate at a parameter value: what `synth --effect id=value` plants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Effect {
    pub candidate: Candidate,
    pub value: f64,
}

impl std::str::FromStr for Effect {
    type Err = String;
    fn from_str(s: &str) -> Result<Effect, String> {
        let (id, v) = s
            .split_once('=')
            .ok_or_else(|| format!("effect `{s}`: expected ID=VALUE, e.g. reload_stiffening=1.6"))?;
        let candidate = Candidate::from_id(id.trim()).ok_or_else(|| {
            format!(
                "effect `{s}`: unknown candidate `{id}` (one of: {})",
                ALL.map(|c| c.id()).join(", ")
            )
        })?;
        let value: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("effect `{s}`: `{v}` is not a number"))?;
        if !value.is_finite() {
            return Err(format!("effect `{s}`: value must be finite"));
        }
        let (lo, hi) = candidate.info().range;
        if value < lo || value > hi {
            return Err(format!(
                "effect `{s}`: value outside the plausible range {lo} to {hi} of {}",
                candidate.info().parameter
            ));
        }
        Ok(Effect { candidate, value })
    }
}

/// A perturbation's exact value, as a map key: two are equal only where every number has the
/// same bits and the material terms come in the same order (the order they are applied in).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct PerturbationBits([u64; 4], Vec<(Candidate, u64)>);

/// Effects that act on the model, the sled and the measurement chain of one test.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Perturbation {
    pub load_gain: f64,
    pub displacement_gain: f64,
    pub rail_friction: f64,
    pub channel_lag_s: f64,
    pub material: Vec<(Candidate, f64)>,
}

impl Perturbation {
    pub fn add(&mut self, c: Candidate, v: f64) {
        match c {
            Candidate::LoadGain => self.load_gain = v,
            Candidate::DisplacementGain => self.displacement_gain = v,
            Candidate::RailFriction => self.rail_friction = v,
            Candidate::ChannelLag => self.channel_lag_s = v,
            _ => {
                self.material.retain(|(x, _)| *x != c);
                self.material.push((c, v));
            }
        }
    }

    /// Its exact value as a map key ([`PerturbationBits`]).
    pub(crate) fn bits(&self) -> PerturbationBits {
        PerturbationBits(
            [
                self.load_gain,
                self.displacement_gain,
                self.rail_friction,
                self.channel_lag_s,
            ]
            .map(f64::to_bits),
            self.material.iter().map(|(c, v)| (*c, v.to_bits())).collect(),
        )
    }

    /// Whether it changes the simulated motion (material terms, rail friction), not only the
    /// recording chain. (Bits, not value: a friction of -0.0 is not taken to be none.)
    pub fn moves_model(&self) -> bool {
        !self.material.is_empty() || self.rail_friction.to_bits() != 0
    }

    /// The base material with the material terms applied.
    pub fn material(&self, base: &Material) -> Material {
        let mut m = base.clone();
        for (c, v) in &self.material {
            c.apply_to_material(&mut m, *v);
        }
        m
    }
}
