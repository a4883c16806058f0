//! Locating fields in the JSON text of `campaign.json`: the line and path an error names, and the
//! number literals as written (for bit-exact floats).

use super::error::{CampaignError, ErrorKind};
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Seg {
    Key(String),
    Index(usize),
}

fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Where things are in a JSON text: the byte offset of every key (and of every object), by path,
/// and every number literal as written. Tolerant: on broken JSON it records what it can.
#[derive(Debug, Default)]
pub(super) struct JsonMap {
    /// (byte offset, path) of every key and every object start, in document order.
    keys: Vec<(usize, Vec<Seg>)>,
    /// Path string -> first byte offset.
    at: BTreeMap<String, usize>,
    numbers: Vec<(Vec<Seg>, String)>,
    /// (start, end) byte offsets and path of every object (end = text length if unclosed).
    objects: Vec<(usize, usize, Vec<Seg>)>,
}

enum Frame {
    Obj {
        path: Vec<Seg>,
        key: Option<String>,
        expect_key: bool,
        start: usize,
    },
    Arr {
        path: Vec<Seg>,
        index: usize,
    },
}

/// The path of the value that starts next: under the open object's current key, or at the open
/// array's current index.
fn value_path(stack: &[Frame]) -> Vec<Seg> {
    match stack.last() {
        None => Vec::new(),
        Some(Frame::Obj { path, key, .. }) => {
            let mut p = path.clone();
            p.push(Seg::Key(key.clone().unwrap_or_default()));
            p
        }
        Some(Frame::Arr { path, index }) => {
            let mut p = path.clone();
            p.push(Seg::Index(*index));
            p
        }
    }
}

impl JsonMap {
    pub(super) fn scan(text: &str) -> JsonMap {
        let b = text.as_bytes();
        let mut map = JsonMap::default();
        let mut stack: Vec<Frame> = Vec::new();
        let mut i = 0;
        while i < b.len() {
            match b[i] {
                b'"' => i = map.string(text, i, &mut stack),
                b',' => {
                    match stack.last_mut() {
                        Some(Frame::Obj { expect_key, .. }) => *expect_key = true,
                        Some(Frame::Arr { index, .. }) => *index += 1,
                        None => {}
                    }
                    i += 1;
                }
                b'{' => {
                    let path = value_path(&stack);
                    map.record(i, path.clone());
                    stack.push(Frame::Obj {
                        path,
                        key: None,
                        expect_key: true,
                        start: i,
                    });
                    i += 1;
                }
                b'[' => {
                    let path = value_path(&stack);
                    stack.push(Frame::Arr { path, index: 0 });
                    i += 1;
                }
                b'}' | b']' => {
                    if let Some(Frame::Obj { path, start, .. }) = stack.pop() {
                        map.objects.push((start, i, path));
                    }
                    i += 1;
                }
                c if c == b'-' || c.is_ascii_digit() => i = map.number(text, i, &stack),
                _ => i += 1,
            }
        }
        while let Some(frame) = stack.pop() {
            if let Frame::Obj { path, start, .. } = frame {
                map.objects.push((start, b.len(), path));
            }
        }
        map
    }

    /// The string starting at `start`, recorded if it is the key the open object expects; returns
    /// the offset after it.
    fn string(&mut self, text: &str, start: usize, stack: &mut [Frame]) -> usize {
        let b = text.as_bytes();
        let mut i = start + 1;
        while i < b.len() && b[i] != b'"' {
            i += if b[i] == b'\\' { 2 } else { 1 };
        }
        let end = (i + 1).min(b.len());
        if let Some(Frame::Obj {
            path, key, expect_key, ..
        }) = stack.last_mut()
        {
            if *expect_key {
                let raw = &text[start..end];
                let k = serde_json::from_str::<String>(raw).unwrap_or_else(|_| raw.trim_matches('"').to_string());
                let mut p = path.clone();
                p.push(Seg::Key(k.clone()));
                self.record(start, p);
                *key = Some(k);
                *expect_key = false;
            }
        }
        end
    }

    /// The number literal starting at `start`, kept as written; returns the offset after it.
    fn number(&mut self, text: &str, start: usize, stack: &[Frame]) -> usize {
        let b = text.as_bytes();
        let mut i = start;
        while i < b.len() && matches!(b[i], b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E') {
            i += 1;
        }
        self.numbers.push((value_path(stack), text[start..i].to_string()));
        i
    }

    fn record(&mut self, offset: usize, path: Vec<Seg>) {
        self.at.entry(path_string(&path)).or_insert(offset);
        self.keys.push((offset, path));
    }

    /// The path of the innermost object around `offset` (serde reports a missing field at the
    /// object's end).
    fn object_around(&self, offset: usize) -> Option<&[Seg]> {
        self.objects
            .iter()
            .filter(|(s, e, _)| *s < offset && offset <= e + 1)
            .max_by_key(|(s, _, _)| *s)
            .map(|(_, _, p)| p.as_slice())
    }

    /// The field a serde error is about: for `missing field `x``, the enclosing object's path
    /// plus `x`; otherwise the last key before the error.
    pub(super) fn field_of_error(&self, offset: usize, message: &str) -> String {
        if let Some(rest) = message.strip_prefix("missing field `") {
            let name = rest.split('`').next().unwrap_or_default();
            let mut path = self.object_around(offset).map(<[Seg]>::to_vec).unwrap_or_default();
            path.push(Seg::Key(name.to_string()));
            return path_string(&path);
        }
        self.field_before(offset)
    }

    /// The path of the last key at or before `offset` (for serde's errors, which give a position).
    fn field_before(&self, offset: usize) -> String {
        self.keys
            .iter()
            .rev()
            .find(|(o, _)| *o <= offset)
            .map(|(_, p)| path_string(p))
            .unwrap_or_default()
    }

    /// Replace every float of `value` by the correctly rounded parse of its literal (serde_json
    /// without `float_roundtrip` may be one ulp off), so a written campaign reads back bit for bit.
    pub(super) fn exact_floats(&self, value: &mut serde_json::Value) {
        for (path, lit) in &self.numbers {
            let Ok(x) = lit.parse::<f64>() else { continue };
            let target = path.iter().try_fold(&mut *value, |v, seg| match seg {
                Seg::Key(k) => v.get_mut(k.as_str()),
                Seg::Index(i) => v.get_mut(*i),
            });
            if let Some(serde_json::Value::Number(n)) = target {
                if n.is_f64() {
                    if let Some(exact) = serde_json::Number::from_f64(x) {
                        *n = exact;
                    }
                }
            }
        }
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    1 + text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
}

pub(super) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let mut off = 0;
    for (n, l) in text.split_inclusive('\n').enumerate() {
        if n + 1 == line {
            return off + column.saturating_sub(1).min(l.len());
        }
        off += l.len();
    }
    text.len()
}

/// Context for errors in `campaign.json`.
pub(super) struct JsonCtx<'a> {
    pub(super) file: PathBuf,
    pub(super) text: &'a str,
    pub(super) map: JsonMap,
}

impl JsonCtx<'_> {
    /// Error at `field` (a path like `tests[3].drop_height`); if that key is absent, at the line
    /// of its nearest enclosing object that is present.
    pub(super) fn err(&self, field: &str, kind: ErrorKind, reason: impl Into<String>) -> CampaignError {
        let mut probe = field.to_string();
        let offset = loop {
            if let Some(o) = self.map.at.get(&probe) {
                break *o;
            }
            match probe.rfind(['.', '[']) {
                Some(cut) => probe.truncate(cut),
                None => break 0,
            }
        };
        CampaignError::Invalid {
            file: self.file.clone(),
            line: line_of(self.text, offset),
            field: field.to_string(),
            kind,
            reason: reason.into(),
        }
    }
}
