//! The layers of `src/` import only the layers below them (docs/architecture.md): the core
//! nothing, the time integration the core, the FMI glue and the campaign format those two, the
//! diagnosis the campaign format and below, the lab everything but the command line.

use std::path::{Path, PathBuf};

/// Each layer and the layers it may import, besides itself.
const MAY_IMPORT: [(&str, &[&str]); 6] = [
    ("core", &[]),
    ("sim", &["core"]),
    ("fmi", &["core", "sim"]),
    ("campaign", &["core", "sim"]),
    ("diagnose", &["core", "sim", "campaign"]),
    ("lab", &["core", "sim", "campaign", "diagnose"]),
];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The layers a file names in code (`crate::LAYER`), comments left out.
fn named_layers(text: &str) -> Vec<&'static str> {
    let mut found = Vec::new();
    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
        for (layer, _) in MAY_IMPORT {
            if line.contains(&format!("crate::{layer}::")) && !found.contains(&layer) {
                found.push(layer);
            }
        }
    }
    found
}

#[test]
fn no_layer_imports_one_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut bad = Vec::new();
    let mut checked = 0;
    for (layer, allowed) in MAY_IMPORT {
        let mut files = Vec::new();
        rust_files(&src.join(layer), &mut files);
        assert!(!files.is_empty(), "no files in src/{layer}");
        for f in files {
            checked += 1;
            for named in named_layers(&std::fs::read_to_string(&f).unwrap()) {
                if named != layer && !allowed.contains(&named) {
                    bad.push(format!("{} (layer {layer}) imports {named}", f.display()));
                }
            }
        }
    }
    assert!(checked > 30, "only {checked} files checked");
    assert!(bad.is_empty(), "imports against the layers:\n{}", bad.join("\n"));
}

#[test]
fn the_check_sees_an_import() {
    assert_eq!(
        named_layers("use crate::lab::table2;\n// crate::diagnose::x\n"),
        ["lab"]
    );
}
