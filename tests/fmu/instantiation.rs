//! `fmi2Instantiate` with arbitrary arguments, then the exports that the call-sequence harness
//! (`sequences.rs`) does not reach: the platform strings, directional derivatives, and states
//! serialized into short, NULL and oversized buffers and read back from prefixes. Decoded from
//! raw bytes (`arbitrary`), so the same harness serves the fuzz target
//! (`fuzz/fuzz_targets/instantiation.rs`, which includes this file) and the property test below.
//!
//! Invariants:
//! - no panic reaches the caller;
//! - an instance is made exactly when the arguments are valid (callbacks given; a non-empty
//!   UTF-8 name; Co-Simulation; the GUID of NylonLine or of a Parachute of 1 to 64 lines);
//!   the resource location may be anything, a NULL one too;
//! - a refusal with a logger logs an error;
//! - on a made instance: the platform is "default" and the version "2.0";
//!   fmi2GetDirectionalDerivative returns fmi2Error (not provided), whatever its arguments;
//!   a buffer shorter than the state is refused and left as it was, a longer one gets the
//!   state's bytes and nothing past them; a NULL size or buffer is refused; a strict prefix
//!   of a blob is refused.
#![allow(dead_code)]

use crate::support::{Log, callbacks, resource_uri};
use arbitrary::{Arbitrary, Unstructured};
use madlot::fmi::description;
use madlot::fmi::exports::*;
use madlot::fmi::ffi::*;
use madlot::fmi::parachute_variables;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

/// A string argument: its bytes, or NULL. NULs inside are dropped (C cannot carry them).
#[derive(Debug, Clone, Arbitrary)]
pub enum Text {
    /// One of a few strings that matter here (by index).
    Known(u8),
    Bytes(Vec<u8>),
    Long(u16),
    Null,
}

/// The GUID argument.
#[derive(Debug, Clone, Arbitrary)]
pub enum Guid {
    NylonLine,
    /// A Parachute of `n % 70` lines (0 and 65 to 69 have no unit).
    Parachute(u8),
    Other(Text),
}

/// The fmuType argument.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Kind {
    CoSimulation,
    ModelExchange,
    Other(i32),
}

/// The callbacks argument.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub enum Callbacks {
    Logger,
    NoLogger,
    Null,
}

/// What is done with a made instance, in order.
#[derive(Debug, Clone, Arbitrary)]
pub enum Probe {
    Platform,
    DirectionalDerivative {
        unknowns: Vec<u32>,
        knowns: Vec<u32>,
        null_arrays: bool,
    },
    /// Serialize the current state into a buffer of `size % (2 n + 2)` bytes (n: the state's).
    Serialize {
        size: u16,
    },
    SerializeNull,
    SizeNull,
    /// Deserialize the first `len % n` bytes of the current state's blob.
    Prefix {
        len: u16,
    },
    Initialize,
}

#[derive(Debug, Clone, Arbitrary)]
pub struct Case {
    pub name: Text,
    pub kind: Kind,
    pub guid: Guid,
    pub resources: Text,
    pub callbacks: Callbacks,
    pub visible: bool,
    pub logging: bool,
    pub probes: Vec<Probe>,
}

const KNOWN: [&str; 6] = [
    "line",
    "",
    "file:///",
    "http://example.org/resources",
    "../materials",
    "\u{e9}t\u{e9}",
];

impl Text {
    fn bytes(&self) -> Option<Vec<u8>> {
        let b: Vec<u8> = match self {
            Text::Known(k) => match *k as usize % (KNOWN.len() + 1) {
                // the repository's materials, as a file: URI
                0 => resource_uri().into_bytes(),
                k => KNOWN[k - 1].as_bytes().to_vec(),
            },
            Text::Bytes(b) => b.clone(),
            Text::Long(n) => vec![b'r'; *n as usize],
            Text::Null => return None,
        };
        Some(b.into_iter().filter(|&c| c != 0).collect())
    }
}

fn guid_text(g: &Guid) -> Option<Vec<u8>> {
    match g {
        Guid::NylonLine => Some(description::guid().into_bytes()),
        Guid::Parachute(n) => Some(match parachute_variables::parachute(*n as usize % 70) {
            Some((_, g)) => g.clone().into_bytes(),
            // no unit of this many lines: a GUID in the form of one that is nobody's
            None => b"{00000000-0000-0000-0000-000000000000}".to_vec(),
        }),
        Guid::Other(t) => t.bytes(),
    }
}

/// Probes per case at most.
pub const MAX_PROBES: usize = 64;

/// Why a case broke an invariant.
pub type Broken = String;

/// What a case did, for the property test's check that both outcomes are reached.
#[derive(Debug, Default, Clone, Copy)]
pub struct Reached {
    pub made: usize,
    pub refused: usize,
    pub probes: usize,
}

pub fn run_bytes(data: &[u8]) -> Result<Reached, Broken> {
    let mut u = Unstructured::new(data);
    match Case::arbitrary(&mut u) {
        Ok(case) => run(&case),
        Err(_) => Ok(Reached::default()),
    }
}

pub fn run(case: &Case) -> Result<Reached, Broken> {
    let name = case.name.bytes();
    let guid = guid_text(&case.guid);
    let resources = case.resources.bytes();
    let c_string = |b: &Option<Vec<u8>>| b.as_ref().map(|b| CString::new(b.clone()).expect("no NUL"));
    let (name_c, guid_c, res_c) = (c_string(&name), c_string(&guid), c_string(&resources));
    let ptr = |c: &Option<CString>| c.as_ref().map_or(null(), |c| c.as_ptr());
    let kind = match case.kind {
        Kind::CoSimulation => fmi2CoSimulation,
        Kind::ModelExchange => fmi2ModelExchange,
        Kind::Other(k) => k,
    };
    let log = Box::new(Log::default());
    let mut cb = callbacks(&log);
    if matches!(case.callbacks, Callbacks::NoLogger) {
        cb.logger = None;
    }
    let cb_ptr: *const fmi2CallbackFunctions = if matches!(case.callbacks, Callbacks::Null) {
        null()
    } else {
        &cb
    };
    let c = unsafe {
        fmi2Instantiate(
            ptr(&name_c),
            kind,
            ptr(&guid_c),
            ptr(&res_c),
            cb_ptr,
            case.visible as i32,
            case.logging as i32,
        )
    };
    let utf8 = |b: &Option<Vec<u8>>| b.as_ref().and_then(|b| std::str::from_utf8(b).ok()).map(str::to_owned);
    let valid_guid =
        utf8(&guid).is_some_and(|g| g == description::guid() || parachute_variables::lines_of_guid(&g).is_some());
    let valid = !matches!(case.callbacks, Callbacks::Null)
        && utf8(&name).is_some_and(|n| !n.is_empty())
        && kind == fmi2CoSimulation
        && valid_guid;
    let errors = || log.0.lock().unwrap().iter().filter(|m| m.0 == fmi2Error).count();
    if c.is_null() {
        if valid {
            return Err(format!("valid arguments, but no instance: {case:?}"));
        }
        if matches!(case.callbacks, Callbacks::Logger) && errors() == 0 {
            return Err(format!("refused without logging why: {case:?}"));
        }
        return Ok(Reached {
            refused: 1,
            ..Reached::default()
        });
    }
    if !valid {
        unsafe { fmi2FreeInstance(c) };
        return Err(format!("invalid arguments, but an instance: {case:?}"));
    }
    let mut reached = Reached {
        made: 1,
        ..Reached::default()
    };
    let result = case.probes.iter().take(MAX_PROBES).try_for_each(|p| {
        reached.probes += 1;
        unsafe { probe(c, p) }.map_err(|why| format!("{p:?} on {case:?}: {why}"))
    });
    unsafe { fmi2FreeInstance(c) };
    result.map(|()| reached)
}

/// The serialized current state, or None if the instance gives none.
unsafe fn blob(c: fmi2Component) -> Result<Vec<u8>, String> {
    unsafe {
        let mut st: fmi2FMUstate = null_mut();
        if fmi2GetFMUstate(c, &mut st) != fmi2OK {
            return Err("fmi2GetFMUstate refused".into());
        }
        let mut n = 0usize;
        let mut out = Err("fmi2SerializedFMUstateSize refused".to_string());
        if fmi2SerializedFMUstateSize(c, st, &mut n) == fmi2OK {
            let mut b = vec![0u8; n];
            out = if fmi2SerializeFMUstate(c, st, b.as_mut_ptr() as *mut fmi2Byte, n) == fmi2OK {
                Ok(b)
            } else {
                Err("fmi2SerializeFMUstate refused the size it gave".into())
            };
        }
        fmi2FreeFMUstate(c, &mut st);
        out
    }
}

unsafe fn probe(c: fmi2Component, p: &Probe) -> Result<(), String> {
    unsafe {
        match p {
            Probe::Platform => {
                let platform = CStr::from_ptr(fmi2GetTypesPlatform())
                    .to_str()
                    .map_err(|e| e.to_string())?;
                let version = CStr::from_ptr(fmi2GetVersion()).to_str().map_err(|e| e.to_string())?;
                if platform != "default" || version != "2.0" {
                    return Err(format!("platform {platform:?}, version {version:?}"));
                }
            }
            Probe::DirectionalDerivative {
                unknowns,
                knowns,
                null_arrays,
            } => {
                let (u, k) = (&unknowns[..unknowns.len().min(32)], &knowns[..knowns.len().min(32)]);
                let dv = vec![1.0; k.len()];
                let mut out = vec![0.0; u.len()];
                let status = if *null_arrays {
                    fmi2GetDirectionalDerivative(c, null(), u.len(), null(), k.len(), null(), null_mut())
                } else {
                    fmi2GetDirectionalDerivative(
                        c,
                        u.as_ptr(),
                        u.len(),
                        k.as_ptr(),
                        k.len(),
                        dv.as_ptr(),
                        out.as_mut_ptr(),
                    )
                };
                if status != fmi2Error || out.iter().any(|&x| x != 0.0) {
                    return Err(format!("returned {status}, wrote {out:?}"));
                }
            }
            Probe::Serialize { size } => {
                let whole = blob(c)?;
                let n = whole.len();
                let size = *size as usize % (2 * n + 2);
                let mut st: fmi2FMUstate = null_mut();
                if fmi2GetFMUstate(c, &mut st) != fmi2OK {
                    return Err("fmi2GetFMUstate refused".into());
                }
                let mut buf = vec![0xA5u8; size.max(n) + 8];
                let status = fmi2SerializeFMUstate(c, st, buf.as_mut_ptr() as *mut fmi2Byte, size);
                fmi2FreeFMUstate(c, &mut st);
                let untouched = |from: usize| buf[from..].iter().all(|&b| b == 0xA5);
                if size < n {
                    if status != fmi2Error || !untouched(0) {
                        return Err(format!("a buffer of {size} bytes for a state of {n}: {status}"));
                    }
                } else if status != fmi2OK || buf[..n] != whole[..] || !untouched(n) {
                    return Err(format!(
                        "a buffer of {size} bytes for a state of {n}: {status}, bytes past the state written: {}",
                        !untouched(n)
                    ));
                }
            }
            Probe::SerializeNull => {
                let mut st: fmi2FMUstate = null_mut();
                if fmi2GetFMUstate(c, &mut st) != fmi2OK {
                    return Err("fmi2GetFMUstate refused".into());
                }
                let status = fmi2SerializeFMUstate(c, st, null_mut(), 1 << 20);
                fmi2FreeFMUstate(c, &mut st);
                if status != fmi2Error {
                    return Err(format!("a NULL buffer: {status}"));
                }
            }
            Probe::SizeNull => {
                let mut st: fmi2FMUstate = null_mut();
                if fmi2GetFMUstate(c, &mut st) != fmi2OK {
                    return Err("fmi2GetFMUstate refused".into());
                }
                let status = fmi2SerializedFMUstateSize(c, st, null_mut());
                fmi2FreeFMUstate(c, &mut st);
                if status != fmi2Error {
                    return Err(format!("a NULL size: {status}"));
                }
            }
            Probe::Prefix { len } => {
                let whole = blob(c)?;
                let k = *len as usize % whole.len().max(1);
                let mut st: fmi2FMUstate = null_mut();
                let status = fmi2DeSerializeFMUstate(c, whole.as_ptr() as *const fmi2Byte, k, &mut st);
                if !st.is_null() {
                    fmi2FreeFMUstate(c, &mut st);
                }
                if status != fmi2Error || !st.is_null() {
                    return Err(format!("the first {k} of {} bytes: {status}", whole.len()));
                }
            }
            Probe::Initialize => {
                // the state machine allows this only once; later attempts must be refused
                let _ = fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0);
                let _ = fmi2EnterInitializationMode(c);
                let _ = fmi2ExitInitializationMode(c);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod property {
    use super::Reached;
    use std::cell::Cell;

    /// A few hundred random instantiations per commit (the fuzz target runs the same harness);
    /// between them some must make an instance and some be refused, or the harness would test
    /// only one side of the door.
    #[test]
    fn random_instantiations_keep_the_invariants() {
        let total = Cell::new(Reached::default());
        crate::support::random_bytes_keep(256, 512, "instantiation-failure.bin", |data| {
            let r = super::run_bytes(data)?;
            let t = total.get();
            total.set(Reached {
                made: t.made + r.made,
                refused: t.refused + r.refused,
                probes: t.probes + r.probes,
            });
            Ok(())
        });
        let t = total.get();
        eprintln!("random instantiations: {t:?}");
        // about 8 % of random cases make an instance: 21 of 256 expected
        assert!(t.made > 5 && t.refused > 50, "{t:?}");
    }

    /// Every probe, on a NylonLine and on a Parachute, before and after initialization (random
    /// bytes make few instances, and fewer with probes).
    #[test]
    fn every_probe_on_both_units_keeps_the_invariants() {
        use super::*;
        let mut probes = vec![
            Probe::Platform,
            Probe::DirectionalDerivative {
                unknowns: vec![1, 2, 100, 1000, u32::MAX],
                knowns: vec![3, 4],
                null_arrays: false,
            },
            Probe::DirectionalDerivative {
                unknowns: vec![1],
                knowns: vec![2],
                null_arrays: true,
            },
            Probe::SerializeNull,
            Probe::SizeNull,
        ];
        probes.extend([0, 1, 17, 500, u16::MAX].map(|size| Probe::Serialize { size }));
        probes.extend([0, 1, 9, 300, u16::MAX].map(|len| Probe::Prefix { len }));
        let probes: Vec<Probe> = [probes.clone(), vec![Probe::Initialize], probes].concat();
        for guid in [Guid::NylonLine, Guid::Parachute(3)] {
            let case = Case {
                name: Text::Known(1),
                kind: Kind::CoSimulation,
                guid,
                resources: Text::Known(0),
                callbacks: Callbacks::Logger,
                visible: false,
                logging: true,
                probes: probes.clone(),
            };
            let r = run(&case).unwrap();
            assert_eq!((r.made, r.probes), (1, probes.len().min(MAX_PROBES)), "{r:?}");
        }
    }
}
