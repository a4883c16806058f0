//! `fmu-build`: packages `NylonLine.fmu` from the release cdylib (run through `./fmu-build`,
//! which builds the library first).
//!
//! The zip is reproducible: entries in a fixed order, all dated 1980-01-01 00:00, fixed
//! permissions, deflated, no directories or links.
//!
//! Usage: `fmu-build [--library PATH] [--output PATH]`, or `fmu-build --write-model-description`
//! to refresh the committed `modelDescription/modelDescription.xml`.

use madlot::core::material::BUILTIN;
use madlot::fmi::description::{self, MODEL_IDENTIFIER};
use madlot::fmi::logging::LOG_CATEGORIES;
use madlot::fmi::variables::{Start, UNITS, VARIABLES};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

const COMMITTED_XML: &str = "modelDescription/modelDescription.xml";

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: the page's text (src/bin/fmu_doc.html) with the tables filled in
/// from the variable table.
fn documentation() -> String {
    include_str!("doc/NylonLine.html")
        .replace("{guid}", &description::guid())
        .replace("{version}", env!("CARGO_PKG_VERSION"))
        .replace("{rows}", &variable_rows())
        .replace("{units}", &unit_items())
        .replace("{cats}", &category_items())
}

/// One table row per variable, and one for its description.
fn variable_rows() -> String {
    let mut rows = String::new();
    for (i, v) in VARIABLES.iter().enumerate() {
        let (ty, start) = match v.start {
            Start::Real(Some(s)) => ("Real", format!("{s}")),
            Start::Real(None) => ("Real", "(calculated)".to_string()),
            Start::Boolean(b) => ("Boolean", b.to_string()),
            Start::String(s) => ("String", s.to_string()),
        };
        let unit = v.unit.unwrap_or("-");
        let display = v.display_unit.unwrap_or("");
        rows.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            i + 1,
            esc(&v.name),
            v.vr,
            ty,
            v.causality.as_str(),
            v.variability.as_str(),
            esc(unit),
            esc(display),
            esc(&start)
        ));
        rows.push_str(&format!(
            "<tr class=\"d\"><td></td><td colspan=\"8\">{}</td></tr>\n",
            esc(v.description)
        ));
    }
    rows
}

fn unit_items() -> String {
    let mut units = String::new();
    for u in &UNITS {
        let d: Vec<String> = u
            .display
            .iter()
            .map(|(n, f)| format!("{n} (1 {} = {} {n})", u.name, f))
            .collect();
        units.push_str(&format!(
            "<li><code>{}</code>: display units {}</li>\n",
            esc(u.name),
            esc(&d.join(", "))
        ));
    }
    units
}

fn category_items() -> String {
    let cats: Vec<String> = LOG_CATEGORIES
        .iter()
        .map(|c| format!("<li><code>{}</code>: {}</li>", c.name(), esc(c.description)))
        .collect();
    cats.join("\n")
}

struct Args {
    library: PathBuf,
    output: PathBuf,
    write_xml: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        library: PathBuf::from("target/release/libmadlot.so"),
        output: PathBuf::from("NylonLine.fmu"),
        write_xml: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--library" => a.library = it.next().ok_or("--library needs a path")?.into(),
            "--output" | "-o" => a.output = it.next().ok_or("--output needs a path")?.into(),
            "--write-model-description" => a.write_xml = true,
            "--help" | "-h" => {
                println!(
                    "fmu-build [--library target/release/libmadlot.so] [--output NylonLine.fmu] [--write-model-description]"
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

fn build(a: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let xml = description::model_description();
    if a.write_xml {
        std::fs::create_dir_all("modelDescription")?;
        std::fs::write(COMMITTED_XML, &xml)?;
        eprintln!("fmu-build: wrote {COMMITTED_XML}");
        return Ok(());
    }
    if let Ok(committed) = std::fs::read_to_string(COMMITTED_XML) {
        if committed != xml {
            eprintln!(
                "fmu-build: warning: {COMMITTED_XML} differs from the table; run `./fmu-build --write-model-description`"
            );
        }
    }
    let so = std::fs::read(&a.library).map_err(|e| {
        format!(
            "cannot read the library {}: {e} (run `cargo build --release` first)",
            a.library.display()
        )
    })?;
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        ("modelDescription.xml".into(), xml.into_bytes(), 0o644),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), so, 0o755),
        ("documentation/index.html".into(), documentation().into_bytes(), 0o644),
    ];
    let mut materials: Vec<(String, Vec<u8>, u32)> = BUILTIN
        .iter()
        .map(|(n, text)| (format!("resources/{n}.json"), text.as_bytes().to_vec(), 0o644))
        .collect();
    materials.sort();
    entries.extend(materials);
    let tmp = a.output.with_extension("fmu.tmp");
    {
        let file = std::fs::File::create(&tmp)?;
        let mut zip = ZipWriter::new(file);
        for (name, data, mode) in &entries {
            let opts = SimpleFileOptions::default()
                .compression_method(CompressionMethod::Deflated)
                .last_modified_time(DateTime::default())
                .unix_permissions(*mode);
            zip.start_file(name.as_str(), opts)?;
            zip.write_all(data)?;
        }
        zip.finish()?;
    }
    std::fs::rename(&tmp, &a.output)?;
    eprintln!("fmu-build: wrote {} ({} entries)", a.output.display(), entries.len());
    Ok(())
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            return ExitCode::from(2);
        }
    };
    match build(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: error: {e}");
            ExitCode::FAILURE
        }
    }
}
