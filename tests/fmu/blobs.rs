//! Serialized FMU states, edited: every byte flip, truncation, extension and splice of valid
//! blobs (of three materials, at several points of a line's life) is either refused with a
//! logged reason, or restores a state that then steps exactly as the instance it came from,
//! bit for bit. The same harness serves the fuzz target `fuzz/fuzz_targets/state_blobs.rs`
//! (which includes this file) and the property test below.
#![allow(dead_code)]

use crate::support::*;
use arbitrary::{Arbitrary, Unstructured};
use madlot::fmi::ffi::*;
use madlot::fmi::variables::vr;

/// An edit of a blob.
#[derive(Debug, Clone, Arbitrary)]
pub enum Edit {
    Flip {
        at: u16,
        mask: u8,
    },
    Set {
        at: u16,
        value: u8,
    },
    Truncate(u16),
    Extend(Vec<u8>),
    Insert {
        at: u16,
        bytes: Vec<u8>,
    },
    /// The head of this blob and the tail of the second original (another material or moment), cut at `at`.
    Splice {
        at: u16,
    },
}

/// Where a blob comes from: a line of one material, initialized and moved some steps.
#[derive(Debug, Clone, Copy, Arbitrary)]
pub struct Origin {
    pub material: u8,
    pub steps: u8,
}

const MATERIALS: [&str; 3] = ["cord", "warp", "fill"];
/// Steps the harness compares a restored state over, s each.
const COMPARE_STEPS: usize = 8;
const H: f64 = 1e-4;

/// A line of `o`'s material moved by `o.steps` steps of the triangle motion.
fn source(o: Origin) -> Slave {
    let s = Slave::new("source");
    let m = MATERIALS[o.material as usize % 3];
    assert_eq!(s.set_string(&[vr::MATERIAL], &[m]), fmi2OK);
    s.init();
    drive(&s, o.steps as usize % 24, H, 0.05, 1.5);
    s
}

/// The outputs of `s` over the next steps of the triangle motion from time `t0`.
fn continue_from(s: &Slave, t0_steps: usize) -> Vec<Vec<u64>> {
    (0..COMPARE_STEPS)
        .map(|i| {
            let t = (t0_steps + i) as f64 * H;
            let (l, v) = triangle(t, 1.0, 0.05, 1.5);
            s.set_real(&[vr::LENGTH, vr::RELATIVE_VELOCITY], &[l, v]);
            s.step(t, H);
            s.outputs().iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

/// Runs one edited blob decoded from `data`; `Err` names the broken invariant.
pub fn run_bytes(data: &[u8]) -> Result<(), String> {
    let mut u = Unstructured::new(data);
    let (Ok(origin), Ok(other)) = (Origin::arbitrary(&mut u), Origin::arbitrary(&mut u)) else {
        return Ok(());
    };
    let mut edits = Vec::new();
    while edits.len() < 4 && !u.is_empty() {
        match Edit::arbitrary(&mut u) {
            Ok(e) => edits.push(e),
            Err(_) => break,
        }
    }
    run(origin, other, &edits)
}

pub fn run(origin: Origin, other: Origin, edits: &[Edit]) -> Result<(), String> {
    let src = source(origin);
    let original = src.snapshot();
    let second = source(other).snapshot();
    let mut b = original.clone();
    for e in edits {
        match e {
            Edit::Flip { at, mask } if !b.is_empty() => {
                let k = *at as usize % b.len();
                b[k] ^= (*mask).max(1);
            }
            Edit::Set { at, value } if !b.is_empty() => {
                let k = *at as usize % b.len();
                b[k] = *value;
            }
            Edit::Flip { .. } | Edit::Set { .. } => {}
            Edit::Truncate(n) => b.truncate(*n as usize % (b.len() + 1)),
            Edit::Extend(x) => b.extend_from_slice(x),
            Edit::Insert { at, bytes } => {
                let k = *at as usize % (b.len() + 1);
                b.splice(k..k, bytes.iter().copied());
            }
            Edit::Splice { at, .. } => {
                let k = (*at as usize).min(b.len()).min(second.len());
                b.truncate(k);
                b.extend_from_slice(&second[k..]);
            }
        }
    }
    // restore into a fresh cord line, as another instance (or process) would
    let dst = Slave::new("restored");
    dst.init();
    dst.clear_log();
    let (st, state) = dst.deserialize(&b);
    if st != fmi2OK {
        if !state.is_null() {
            return Err(format!("refused ({st}) but returned a state"));
        }
        if dst.errors().is_empty() {
            return Err(format!("refused ({st}) without a logged reason"));
        }
        return Ok(());
    }
    let set = dst.set_state(state);
    dst.free_state(state);
    if set != fmi2OK {
        return Err(format!("deserialized but not restored: {set} {:?}", dst.errors()));
    }
    // accepted: it must be one of the two originals and step exactly as that instance does
    let steps = if b == original {
        origin.steps
    } else if b == second {
        other.steps
    } else {
        return Err(format!("an edited blob ({} bytes) was accepted", b.len()));
    } as usize
        % 24;
    let from = if b == original { src } else { source(other) };
    let (want, got) = (continue_from(&from, steps), continue_from(&dst, steps));
    if want != got {
        return Err("the restored state steps differently from its instance".into());
    }
    Ok(())
}

#[cfg(test)]
mod property {
    use proptest::prelude::*;

    proptest! {
        // A few hundred per commit; the fuzz target runs the same harness for millions.
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
        #[test]
        fn edited_state_blobs_are_refused_or_step_as_their_instance(data in proptest::collection::vec(any::<u8>(), 0..256)) {
            super::run_bytes(&data).map_err(TestCaseError::fail)?;
        }

        #[test]
        fn unedited_blobs_of_any_material_step_as_their_instance(material in 0u8..3, steps in 0u8..24) {
            let o = super::Origin { material, steps };
            super::run(o, o, &[]).map_err(TestCaseError::fail)?;
        }
    }
}
