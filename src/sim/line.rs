//! One suspension line in SI units: the material model plus the state a co-simulation step
//! carries (the Reference FMUs' `model.c`). No FMI code lives here.
//!
//! The line is driven by its length and the relative velocity of its ends: over a step of
//! length `h` from the line's time `t`, the length moves as `length + velocity * tau`. The only
//! integrated state is the creep strain `EC` (`dEC/dt = P(3)`); the rest of the history
//! ([`History`]) is committed once per internal sub-step, as in [`crate::sim::droptest::run`] with
//! [`HistoryPolicy::PerStep`](crate::core::model::HistoryPolicy::PerStep).
//!
//! Sub-steps: a communication step is cut into `ceil(h / MAX_SUBSTEP)` equal RK4 sub-steps.
//! [`MAX_SUBSTEP`] is the report's own MADLOT step (1e-5 s). The model is not smooth (its
//! history is a max/min memory committed per step, its force law switches on signs), so a
//! truncation-error controller buys little; a fixed ceiling keeps the result independent of
//! how a master chops time (h = 1 ms and h = 10 us run the same sub-step grid) and makes the
//! FMU reproduce the library's drop test at its default step.
//!
//! State serialization ([`Line::to_bytes`], [`Line::from_bytes`]) is pointer-free and
//! versioned: magic, version, then little-endian fields, then an FNV-1a 64 checksum. The
//! material is stored as the JSON text it was read from, so another process restores the
//! same material bit for bit without access to the original file.

use crate::core::material::{Factors, Material, MaterialError};
use crate::core::model::{Evaluation, History, HistoryPolicy, Inputs, Model, Options, Sample, TurnTest, Warnings};
use crate::core::units::{DEFAULT_FABRIC_WIDTH_IN, M_PER_FT, M_PER_IN, N_PER_LBF};
use crate::sim::rk4;

/// Largest internal RK4 sub-step, s.
pub const MAX_SUBSTEP: f64 = 1e-5;

/// Largest communication step a unit accepts, s: ten million sub-steps (about ten seconds of
/// wall time per line). A longer step is refused rather than run for hours, or, at
/// `h = 1e300`, for ever (the sub-step count saturates; found while writing the fuzz targets).
pub const MAX_COMMUNICATION_STEP: f64 = 1e7 * MAX_SUBSTEP;

/// Magic at the start of a serialized line.
pub const LINE_MAGIC: &[u8; 8] = b"MDLTLINE";
/// Version of the serialized layout.
pub const LINE_VERSION: u16 = 1;

/// Parameters of a line, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineParams {
    /// Unstretched length LO, m.
    pub unstretched_length: f64,
    /// Sample width, m (fabrics only; a cord uses the listing's 1).
    pub width: f64,
    /// KRL, KCR, KDP (override those of the material file).
    pub factors: Factors,
    /// Opt-in rupture strain.
    pub rupture_strain: Option<f64>,
}

impl Default for LineParams {
    fn default() -> Self {
        LineParams {
            unstretched_length: 1.0,
            width: DEFAULT_FABRIC_WIDTH_IN * M_PER_IN,
            factors: Factors::default(),
            rupture_strain: None,
        }
    }
}

/// What the line reports, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Total tension, N.
    pub tension: f64,
    /// Engineering strain on the original length (EL).
    pub strain: f64,
    /// Creep strain EC.
    pub creep_strain: f64,
    /// Residual strain ELR.
    pub residual_strain: f64,
    /// Largest strain ELO of the history (ELM).
    pub max_strain: f64,
}

/// The dynamic state of a line (plain data).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineState {
    pub history: History,
    /// EC.
    pub creep_strain: f64,
    /// Time since the start of the history, s.
    pub t: f64,
    /// Length at `t`, ft.
    pub length_ft: f64,
    /// Relative velocity used for the last step, ft/s.
    pub velocity_ftps: f64,
    /// EL, ELR, FTR (lbf) of the last evaluation.
    pub el: f64,
    pub elr: f64,
    pub ftr: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum LineError {
    #[error(transparent)]
    Material(#[from] MaterialError),
    #[error("parameter {0} must be a positive finite number, found {1}")]
    Parameter(&'static str, f64),
    #[error("input {0} must be finite, found {1}")]
    Input(&'static str, f64),
}

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum StateError {
    #[error("serialized state too short ({0} bytes)")]
    TooShort(usize),
    #[error("not a serialized NylonLine state (bad magic)")]
    Magic,
    #[error("serialized state version {found} is not supported (this build reads version {supported})")]
    Version { found: u16, supported: u16 },
    #[error("serialized state is corrupt (checksum mismatch)")]
    Checksum,
    #[error("serialized state is malformed: {0}")]
    Malformed(String),
}

/// A line: the model cut to its sample, and its state.
#[derive(Debug, Clone)]
pub struct Line {
    source: String,
    params: LineParams,
    model: Model,
    state: LineState,
}

fn positive(name: &'static str, v: f64) -> Result<(), LineError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(LineError::Parameter(name, v))
    }
}

impl Line {
    /// A line from material JSON text, at rest history, with the given length and velocity at
    /// time 0 (the outputs are those of that first evaluation, whose history is kept).
    pub fn new(source: &str, origin: &str, params: LineParams, length: f64, velocity: f64) -> Result<Line, LineError> {
        let mut material = Material::from_json(source, origin)?;
        positive("unstretchedLength", params.unstretched_length)?;
        positive("width", params.width)?;
        for (n, v) in [
            ("KRL", params.factors.krl),
            ("KCR", params.factors.kcr),
            ("KDP", params.factors.kdp),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(LineError::Parameter(n, v));
            }
        }
        if let Some(r) = params.rupture_strain {
            positive("ruptureStrain", r)?;
        }
        for (n, v) in [("length", length), ("relativeVelocity", velocity)] {
            if !v.is_finite() {
                return Err(LineError::Input(n, v));
            }
        }
        material.factors = params.factors;
        let width = if material.is_fabric() {
            params.width / M_PER_IN
        } else {
            1.0
        };
        let sample = Sample {
            length: params.unstretched_length / M_PER_FT,
            width,
        };
        let model = Model::new(
            material,
            sample,
            Options {
                rupture_strain: params.rupture_strain,
                temperature_degf: None,
            },
        );
        let mut line = Line {
            source: source.to_string(),
            params,
            model,
            state: LineState {
                history: History::initial(0.0),
                creep_strain: 0.0,
                t: 0.0,
                length_ft: length / M_PER_FT,
                velocity_ftps: velocity / M_PER_FT,
                el: 0.0,
                elr: 0.0,
                ftr: 0.0,
            },
        };
        let start = Self::inputs(0.0, line.state.length_ft, line.state.velocity_ftps, 0.0);
        let (e, h) = line.eval(&History::initial(0.0), &start);
        line.state.history = h;
        line.set_eval(&e);
        Ok(line)
    }

    pub fn params(&self) -> &LineParams {
        &self.params
    }

    pub fn model(&self) -> &Model {
        &self.model
    }

    pub fn state(&self) -> &LineState {
        &self.state
    }

    /// Time since the start, s.
    pub fn time(&self) -> f64 {
        self.state.t
    }

    fn eval(&self, hist: &History, inputs: &Inputs) -> (Evaluation, History) {
        self.model.evaluate(hist, inputs, TurnTest::StrainRateHistory)
    }

    fn inputs(t: f64, length_ft: f64, velocity_ftps: f64, ec: f64) -> Inputs {
        Inputs {
            t,
            velocity: velocity_ftps,
            length: length_ft,
            creep_strain: ec,
        }
    }

    fn set_eval(&mut self, e: &Evaluation) {
        self.state.el = e.el;
        self.state.elr = e.elr;
        self.state.ftr = e.ftr;
    }

    /// The number of internal sub-steps for a communication step `h`.
    pub fn substeps(h: f64) -> usize {
        let n = (h / MAX_SUBSTEP * (1.0 - 1e-12)).ceil();
        if n < 1.0 { 1 } else { n as usize }
    }

    /// Advance by `h` s from a length `length` m that moves at `velocity` m/s. Returns the union
    /// of the model's warnings over the step. A step whose result is not finite leaves the line
    /// as it was and returns `Err` with the warnings.
    pub fn do_step(&mut self, length: f64, velocity: f64, h: f64) -> Result<Warnings, Warnings> {
        let x0 = length / M_PER_FT;
        let v = velocity / M_PER_FT;
        let n = Line::substeps(h);
        let dt = h / n as f64;
        let t0 = self.state.t;
        let mut hist = self.state.history;
        let mut ec = self.state.creep_strain;
        let mut warn = Warnings::default();
        let mut last = None;
        let inputs_at = |tau: f64, ec: f64| Self::inputs(t0 + tau, x0 + v * tau, v, ec);
        let rate = |hist: &History, tau: f64, ec: f64| self.eval(hist, &inputs_at(tau, ec)).0.creep_rate;
        // Only the creep strain is integrated (the kinematics are the inputs'), committing the
        // history once per sub-step.
        let stage = |tau: f64, [ec]: [f64; 1], hist: &History| ([rate(hist, tau, ec)], *hist);
        // the next sub-step's first stage, where the committing call already gave its load
        // (exact: `Model::repeated_creep_rate`)
        let mut repeated = None;
        for i in 0..n {
            let tau = i as f64 * dt;
            let tau1 = if i + 1 == n { h } else { (i + 1) as f64 * dt };
            let d = tau1 - tau;
            let k1 = repeated.take().unwrap_or_else(|| rate(&hist, tau, ec));
            [ec] = rk4::step([ec], [k1], d, tau + d / 2.0, tau1, &hist, HistoryPolicy::PerStep, stage).0;
            let at = inputs_at(tau1, ec);
            let (e, h_out) = self.eval(&hist, &at);
            repeated = self.model.repeated_creep_rate(&hist, &e, &h_out, &at);
            hist = h_out;
            warn.strain_rate_exceeded |= e.warnings.strain_rate_exceeded;
            warn.elo_out_of_range |= e.warnings.elo_out_of_range;
            warn.elot_out_of_range |= e.warnings.elot_out_of_range;
            warn.ruptured |= e.warnings.ruptured;
            last = Some(e);
        }
        let Some(e) = last else { return Err(warn) };
        if !(e.ftr.is_finite() && e.el.is_finite() && e.elr.is_finite() && ec.is_finite() && hist.elm.is_finite()) {
            return Err(warn);
        }
        self.state.history = hist;
        self.state.creep_strain = ec;
        self.state.t = t0 + h;
        self.state.length_ft = x0 + v * h;
        self.state.velocity_ftps = v;
        self.set_eval(&e);
        Ok(warn)
    }

    pub fn outputs(&self) -> Outputs {
        let s = &self.state;
        Outputs {
            tension: s.ftr * N_PER_LBF,
            strain: s.el,
            creep_strain: s.creep_strain,
            residual_strain: s.elr,
            max_strain: s.history.elm,
        }
    }

    /// The versioned, pointer-free byte form of the whole line (material included).
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut w = Writer::new(LINE_MAGIC, LINE_VERSION);
        w.bytes(self.source.as_bytes());
        let p = &self.params;
        for v in [
            p.unstretched_length,
            p.width,
            p.factors.krl,
            p.factors.kcr,
            p.factors.kdp,
        ] {
            w.f64(v);
        }
        w.u8(p.rupture_strain.is_some() as u8);
        w.f64(p.rupture_strain.unwrap_or(0.0));
        let s = &self.state;
        let h = &s.history;
        for v in [h.elm, h.elm1, h.rmaxd2, h.delomax, h.tf, h.tt, h.ftr] {
            w.f64(v);
        }
        w.u8(h.ruptured as u8);
        w.u8(h.slack_since_peak as u8);
        w.bytes(&h.loading_cycle.to_le_bytes());
        for v in [s.creep_strain, s.t, s.length_ft, s.velocity_ftps, s.el, s.elr, s.ftr] {
            w.f64(v);
        }
        w.finish()
    }

    /// Restore a line written by [`Line::to_bytes`].
    pub fn from_bytes(data: &[u8]) -> Result<Line, StateError> {
        let mut r = Reader::new(data, LINE_MAGIC, LINE_VERSION)?;
        let source = String::from_utf8(r.bytes()?.to_vec())
            .map_err(|_| StateError::Malformed("material text is not UTF-8".into()))?;
        let unstretched_length = r.f64()?;
        let width = r.f64()?;
        let factors = Factors {
            krl: r.f64()?,
            kcr: r.f64()?,
            kdp: r.f64()?,
        };
        let has_rupture = r.bool()?;
        let rs = r.f64()?;
        let params = LineParams {
            unstretched_length,
            width,
            factors,
            rupture_strain: has_rupture.then_some(rs),
        };
        let history = History {
            elm: r.f64()?,
            elm1: r.f64()?,
            rmaxd2: r.f64()?,
            delomax: r.f64()?,
            tf: r.f64()?,
            tt: r.f64()?,
            ftr: r.f64()?,
            ruptured: r.bool()?,
            slack_since_peak: r.bool()?,
            loading_cycle: {
                let b = r.bytes()?;
                let a: [u8; 4] = b
                    .try_into()
                    .map_err(|_| StateError::Malformed("loading cycle".into()))?;
                u32::from_le_bytes(a)
            },
        };
        let state = LineState {
            history,
            creep_strain: r.f64()?,
            t: r.f64()?,
            length_ft: r.f64()?,
            velocity_ftps: r.f64()?,
            el: r.f64()?,
            elr: r.f64()?,
            ftr: r.f64()?,
        };
        r.end()?;
        let mut line = Line::new(
            &source,
            "serialized line state",
            params,
            state.length_ft * M_PER_FT,
            state.velocity_ftps * M_PER_FT,
        )
        .map_err(|e| StateError::Malformed(e.to_string()))?;
        line.state = state;
        Ok(line)
    }
}

/// FNV-1a, 64 bit: the checksum of serialized states.
pub fn fnv1a64(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Little-endian writer for the serialized layouts: magic, u16 version, fields, u64 checksum.
#[derive(Debug)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Writer {
    pub fn new(magic: &[u8; 8], version: u16) -> Writer {
        let mut buf = Vec::with_capacity(256);
        buf.extend_from_slice(magic);
        buf.extend_from_slice(&version.to_le_bytes());
        Writer { buf }
    }
    pub fn f64(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    /// A u32 length, then the bytes.
    pub fn bytes(&mut self, b: &[u8]) {
        self.buf.extend_from_slice(&(b.len() as u32).to_le_bytes());
        self.buf.extend_from_slice(b);
    }
    pub fn finish(mut self) -> Vec<u8> {
        let c = fnv1a64(&self.buf);
        self.buf.extend_from_slice(&c.to_le_bytes());
        self.buf
    }
}

/// Reader for the layouts of [`Writer`]; checks magic, version and checksum up front.
#[derive(Debug)]
pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(data: &'a [u8], magic: &[u8; 8], version: u16) -> Result<Reader<'a>, StateError> {
        if data.len() < 18 {
            return Err(StateError::TooShort(data.len()));
        }
        if &data[..8] != magic {
            return Err(StateError::Magic);
        }
        let v = u16::from_le_bytes([data[8], data[9]]);
        if v != version {
            return Err(StateError::Version {
                found: v,
                supported: version,
            });
        }
        let (body, sum) = data.split_at(data.len() - 8);
        let mut c = [0u8; 8];
        c.copy_from_slice(sum);
        if fnv1a64(body) != u64::from_le_bytes(c) {
            return Err(StateError::Checksum);
        }
        Ok(Reader { data: body, pos: 10 })
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], StateError> {
        if self.data.len() - self.pos < n {
            return Err(StateError::Malformed(format!("truncated at byte {}", self.pos)));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    pub fn f64(&mut self) -> Result<f64, StateError> {
        let mut b = [0u8; 8];
        b.copy_from_slice(self.take(8)?);
        Ok(f64::from_bits(u64::from_le_bytes(b)))
    }
    pub fn u8(&mut self) -> Result<u8, StateError> {
        Ok(self.take(1)?[0])
    }
    pub fn bool(&mut self) -> Result<bool, StateError> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(StateError::Malformed(format!("flag byte {b} at {}", self.pos - 1))),
        }
    }
    pub fn bytes(&mut self) -> Result<&'a [u8], StateError> {
        let mut b = [0u8; 4];
        b.copy_from_slice(self.take(4)?);
        let n = u32::from_le_bytes(b) as usize;
        self.take(n)
    }
    pub fn end(&self) -> Result<(), StateError> {
        if self.pos == self.data.len() {
            Ok(())
        } else {
            Err(StateError::Malformed(format!(
                "{} trailing bytes",
                self.data.len() - self.pos
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::Source;

    fn cord() -> Line {
        let (src, origin) = Source::resolve("cord", &[]).unwrap().read().unwrap();
        Line::new(&src, &origin, LineParams::default(), 1.0, 0.0).unwrap()
    }

    #[test]
    fn bytes_round_trip_and_continuation_is_bitwise() {
        let mut a = cord();
        a.do_step(1.0, 1.5, 0.05).unwrap();
        let mut b = Line::from_bytes(&a.to_bytes()).unwrap();
        let l = 1.0 + 1.5 * 0.05;
        a.do_step(l, -0.5, 0.01).unwrap();
        b.do_step(l, -0.5, 0.01).unwrap();
        assert_eq!(a.state(), b.state());
        assert_eq!(a.to_bytes(), b.to_bytes());
    }

    #[test]
    fn corrupt_and_foreign_buffers_are_rejected() {
        let bytes = cord().to_bytes();
        let mut flipped = bytes.clone();
        flipped[40] ^= 1;
        assert_eq!(Line::from_bytes(&flipped).unwrap_err(), StateError::Checksum);
        let mut foreign = bytes.clone();
        foreign[0] = b'X';
        assert_eq!(Line::from_bytes(&foreign).unwrap_err(), StateError::Magic);
        assert_eq!(Line::from_bytes(&bytes[..5]).unwrap_err(), StateError::TooShort(5));
        let mut newer = bytes.clone();
        newer[8] = 9;
        assert_eq!(
            Line::from_bytes(&newer).unwrap_err(),
            StateError::Version {
                found: 9,
                supported: LINE_VERSION
            }
        );
    }

    #[test]
    fn substeps_cover_the_step() {
        assert_eq!(Line::substeps(1e-3), 100);
        assert_eq!(Line::substeps(1e-5), 1);
        assert_eq!(Line::substeps(1.5e-5), 2);
        assert_eq!(Line::substeps(1e-9), 1);
    }
}
