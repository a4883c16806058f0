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

/// `documentation/index.html`.
fn documentation() -> String {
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
            esc(v.name),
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
    let cats: Vec<String> = LOG_CATEGORIES
        .iter()
        .map(|c| format!("<li><code>{}</code>: {}</li>", c.name(), esc(c.description)))
        .collect();
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>NylonLine.fmu</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px}}tr.d td{{border-top:none;color:#444;font-size:90%}}</style>
</head><body>
<h1>NylonLine.fmu</h1>
<p>FMI 2.0 Co-Simulation unit: one nylon parachute suspension line or fabric strip, after the
empirical dynamic tensile model of R. E. McCarty (1978). GUID <code>{guid}</code>, version {version}.</p>

<h2>The model in short</h2>
<p>The tension follows the report's force law (Appendix B): a static loading curve FS(strain) as a
piecewise cubic spline, reloading along a transformed strain after the first loading, an unloading
decrement that depends on the normalized strain during unloading, the largest strain and strain
rate of the history and the current strain rate, a residual strain ELR that grows with the largest
strain and relaxes at zero load, and a creep strain EC integrated from a creep-rate table
CSR(time under load, load). Three materials are built in: <code>cord</code> (MIL-C-5040E Type II,
400 lb), <code>warp</code> and <code>fill</code> (1.1 oz nylon rip-stop fabric, loads per inch of
width). Their data are in <code>resources/</code> as JSON files.</p>
<p>Each <code>fmi2DoStep(t, h)</code> moves the line's length as <code>length + relativeVelocity*tau</code>
for tau in [0, h], integrates the creep strain with fixed RK4 sub-steps of at most 10 us (the
report's MADLOT step) and commits the model's history at the end of each sub-step. The outputs are
those at t+h. Inputs are held over the step (no input interpolation).</p>

<h2>Variables</h2>
<table><tr><th>#</th><th>name</th><th>vr</th><th>type</th><th>causality</th><th>variability</th><th>unit</th><th>display unit</th><th>start</th></tr>
{rows}</table>
<p>Units (SI inside the FMU; the report's British units for display):</p><ul>
{units}</ul>
<p>The <code>material</code> parameter is <code>cord</code>, <code>warp</code>, <code>fill</code>, or the path of
a material file (format <code>madlot-material/1</code>), absolute or relative to this FMU's
<code>resources/</code> folder (for example <code>cord.json</code>). KRL, KCR, KDP override the
factors of the material file.</p>
<p>Log categories (see <code>fmi2SetDebugLogging</code>; errors are logged even with logging off,
unless <code>logStatusError</code> is switched off):</p><ul>{cats}</ul>
<p>Capabilities: variable communication step size, get/set and serialize FMU state (a versioned,
pointer-free byte layout that another process can restore), no memory management callbacks
used, any number of instances per process.</p>

<h2>Limits</h2>
<ul>
<li>The model was fitted to drop-weight tests at strain rates of about 1 to 7 1/s and loads up to
the materials' breaking strengths; outside the loading spline's strain range or above the
material's strain-rate limit it extrapolates. The unit then logs a warning once per kind
(<code>logStatusWarning</code>) and returns <code>fmi2Warning</code> from that step.</li>
<li>The report does not model rupture. The opt-in <code>rupture</code> parameter sets the tension to
zero for good once the strain reaches <code>ruptureStrain</code> (logged under <code>logEvents</code>).</li>
<li>One line, one degree of freedom: no mass, no bending, no temperature or humidity effects.</li>
<li>The continuous-loading test uses the strain-rate history (the FMU knows no mass), the
equivalent of the listing's acceleration test for a drop test.</li>
</ul>

<h2>How to cite</h2>
<p>R. E. McCarty, <i>Simulation of the Dynamic Tensile Characteristics of Nylon Parachute
Materials</i>, Final Report for the period 1 November 1973 - 1 November 1976, Recovery and Crew
Station Branch, Air Force Flight Dynamics Laboratory (AFFDL/FER), Wright-Patterson Air Force Base,
Ohio, released March 1978.</p>
<p>Implementation: the <code>madlot</code> Rust crate (MIT OR Apache-2.0).</p>
</body></html>
"#,
        guid = description::guid(),
        version = env!("CARGO_PKG_VERSION"),
        rows = rows,
        units = units,
        cats = cats.join("\n"),
    )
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
