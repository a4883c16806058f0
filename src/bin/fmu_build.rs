//! `fmu-build`: packages `NylonLine.fmu` and `Parachute.fmu` from the release cdylib (run
//! through `./fmu-build`, which builds the library first). Both carry the same library, named
//! after each model identifier as FMI 2.0 requires; it tells them apart by the GUID.
//!
//! The zip is reproducible: entries in a fixed order, all dated 1980-01-01 00:00, fixed
//! permissions, deflated, no directories or links.
//!
//! Usage: `fmu-build [--library PATH] [--lines N] [--model NylonLine|Parachute] [--output PATH]`,
//! `fmu-build --system systems/X.json` to package a system as an SSP, or
//! `fmu-build --write-model-description` to refresh the committed descriptions in
//! `modelDescription/`.

use madlot::core::material::BUILTIN;
use madlot::fmi::description;
use madlot::fmi::logging::LOG_CATEGORIES;
use madlot::fmi::parachute_variables::{self, MAX_LINES};
use madlot::fmi::variables::{Interface, NYLON_LINE, Start, Unit};
use madlot::system::{System, ssd};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// The committed descriptions: NylonLine's, and the default Parachute's.
const COMMITTED_XML: &str = "modelDescription/modelDescription.xml";
const COMMITTED_PARACHUTE_XML: &str = "modelDescription/Parachute.xml";
/// Lines of the default Parachute.
const DEFAULT_LINES: usize = 8;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One FMU to package.
struct Package {
    unit: &'static Interface,
    guid: String,
    /// `documentation/index.html` before its tables are filled in.
    page: &'static str,
    lines: usize,
    /// Files under `resources/`.
    resources: Vec<(String, Vec<u8>)>,
}

impl Package {
    fn nylon_line() -> Package {
        let mut resources: Vec<(String, Vec<u8>)> = BUILTIN
            .iter()
            .map(|(n, text)| (format!("{n}.json"), text.as_bytes().to_vec()))
            .collect();
        resources.sort();
        Package {
            unit: &NYLON_LINE,
            guid: description::guid(),
            page: include_str!("doc/NylonLine.html"),
            lines: 1,
            resources,
        }
    }

    fn parachute(lines: usize) -> Result<Package, String> {
        let (unit, guid) = parachute_variables::parachute(lines)
            .ok_or_else(|| format!("--lines must be 1 to {MAX_LINES}, found {lines}"))?;
        Ok(Package {
            unit,
            guid: guid.clone(),
            page: include_str!("doc/Parachute.html"),
            lines,
            resources: Vec::new(),
        })
    }

    fn xml(&self) -> String {
        description::model_description_of(self.unit)
    }

    /// `documentation/index.html`: the page with the tables filled in from the variable table.
    fn documentation(&self) -> String {
        self.page
            .replace("{guid}", &self.guid)
            .replace("{version}", env!("CARGO_PKG_VERSION"))
            .replace("{lines}", &self.lines.to_string())
            .replace("{rows}", &variable_rows(self.unit))
            .replace("{units}", &unit_items(self.unit.units))
            .replace("{cats}", &category_items())
    }
}

/// One table row per variable, and one for its description.
fn variable_rows(unit: &Interface) -> String {
    let mut rows = String::new();
    for (i, v) in unit.variables.iter().enumerate() {
        let (ty, start) = match v.start {
            Start::Real(Some(s)) => ("Real", format!("{s}")),
            Start::Real(None) => ("Real", "(calculated)".to_string()),
            Start::Boolean(b) => ("Boolean", b.to_string()),
            Start::String(s) => ("String", s.to_string()),
        };
        let u = v.unit.unwrap_or("-");
        let display = v.display_unit.unwrap_or("");
        rows.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            i + 1,
            esc(&v.name),
            v.vr,
            ty,
            v.causality.as_str(),
            v.variability.as_str(),
            esc(u),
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

fn unit_items(units: &[Unit]) -> String {
    let mut items = String::new();
    for u in units {
        let d: Vec<String> = u
            .display
            .iter()
            .map(|(n, f)| format!("{n} (1 {} = {} {n})", u.name, f))
            .collect();
        let d = if d.is_empty() { "none".to_string() } else { d.join(", ") };
        items.push_str(&format!(
            "<li><code>{}</code>: display units {}</li>\n",
            esc(u.name),
            esc(&d)
        ));
    }
    items
}

fn category_items() -> String {
    let cats: Vec<String> = LOG_CATEGORIES
        .iter()
        .map(|c| format!("<li><code>{}</code>: {}</li>", c.name(), esc(c.description)))
        .collect();
    cats.join("\n")
}

#[derive(Clone, Copy, PartialEq)]
enum Model {
    NylonLine,
    Parachute,
}

struct Args {
    library: PathBuf,
    /// Both FMUs into the working directory, unless one is chosen.
    model: Option<Model>,
    output: Option<PathBuf>,
    lines: usize,
    /// A system file to package as an SSP.
    system: Option<PathBuf>,
    write_xml: bool,
}

const USAGE: &str = "fmu-build [--library target/release/libmadlot.so] [--lines N (Parachute, default 8)] \
[--model NylonLine|Parachute] [--output PATH (the one model; NylonLine unless --model)] [--write-model-description]
       fmu-build --system systems/X.json [--output X.ssp]   (the system as an SSP with both FMUs)
Without --model, --output and --system: NylonLine.fmu and Parachute.fmu in the working directory.";

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        library: PathBuf::from("target/release/libmadlot.so"),
        model: None,
        output: None,
        lines: DEFAULT_LINES,
        system: None,
        write_xml: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--library" => a.library = it.next().ok_or("--library needs a path")?.into(),
            "--output" | "-o" => a.output = Some(it.next().ok_or("--output needs a path")?.into()),
            "--lines" => {
                let v = it.next().ok_or("--lines needs a number")?;
                a.lines = v
                    .parse()
                    .map_err(|_| format!("--lines must be a whole number, found {v}"))?;
            }
            "--model" => {
                a.model = Some(match it.next().as_deref() {
                    Some("NylonLine") => Model::NylonLine,
                    Some("Parachute") => Model::Parachute,
                    other => return Err(format!("--model must be NylonLine or Parachute, found {other:?}")),
                })
            }
            "--system" => a.system = Some(it.next().ok_or("--system needs a system file")?.into()),
            "--write-model-description" => a.write_xml = true,
            "--help" | "-h" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument {other}\n{USAGE}")),
        }
    }
    Ok(a)
}

/// Writes the committed descriptions.
fn write_descriptions() -> Result<(), Box<dyn std::error::Error>> {
    std::fs::create_dir_all("modelDescription")?;
    std::fs::write(COMMITTED_XML, Package::nylon_line().xml())?;
    std::fs::write(COMMITTED_PARACHUTE_XML, Package::parachute(DEFAULT_LINES)?.xml())?;
    eprintln!("fmu-build: wrote {COMMITTED_XML} and {COMMITTED_PARACHUTE_XML}");
    Ok(())
}

/// Warns when a committed description no longer matches the tables.
fn check_committed(path: &str, xml: &str) {
    if let Ok(committed) = std::fs::read_to_string(path) {
        if committed != xml {
            eprintln!("fmu-build: warning: {path} differs from the table; run `./fmu-build --write-model-description`");
        }
    }
}

/// A reproducible zip of `entries` (name, bytes, mode).
fn zip_bytes(entries: &[(String, Vec<u8>, u32)]) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, data, mode) in entries {
        let opts = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .last_modified_time(DateTime::default())
            .unix_permissions(*mode);
        zip.start_file(name.as_str(), opts)?;
        zip.write_all(data)?;
    }
    Ok(zip.finish()?.into_inner())
}

/// The `.fmu` of `p` with the library `so`.
fn fmu_bytes(p: &Package, so: &[u8]) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    let id = p.unit.model_identifier;
    let mut entries: Vec<(String, Vec<u8>, u32)> = vec![
        ("modelDescription.xml".into(), p.xml().into_bytes(), 0o644),
        (format!("binaries/linux64/{id}.so"), so.to_vec(), 0o755),
        ("documentation/index.html".into(), p.documentation().into_bytes(), 0o644),
    ];
    for (name, data) in &p.resources {
        entries.push((format!("resources/{name}"), data.clone(), 0o644));
    }
    zip_bytes(&entries)
}

/// Writes `bytes` to `output` through a temporary file, so a failed run leaves no half file.
fn write_file(output: &Path, bytes: &[u8], what: &str) -> Result<(), Box<dyn std::error::Error>> {
    let tmp = output.with_extension("tmp");
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, output)?;
    eprintln!("fmu-build: wrote {} ({what})", output.display());
    Ok(())
}

fn write_fmu(p: &Package, so: &[u8], output: &Path) -> Result<(), Box<dyn std::error::Error>> {
    write_file(output, &fmu_bytes(p, so)?, p.unit.model_identifier)
}

/// The SSP of the system file `path`: its SystemStructure.ssd and both FMUs under resources/.
fn write_ssp(path: &Path, so: &[u8], output: Option<&Path>) -> Result<(), Box<dyn std::error::Error>> {
    let mut sys = System::load(path)?;
    let parachute = Package::parachute(sys.lines)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut nylon_line = Package::nylon_line();
    for (name, text) in sys.bundle_materials(base)? {
        if nylon_line.resources.iter().any(|(n, _)| *n == name) {
            return Err(format!(
                "{}: a material file may not be called {name}, the name of a built-in one",
                path.display()
            )
            .into());
        }
        nylon_line.resources.push((name, text.into_bytes()));
    }
    let entries = vec![
        ("SystemStructure.ssd".to_string(), ssd::ssd(&sys).into_bytes(), 0o644),
        (ssd::NYLON_LINE_SOURCE.to_string(), fmu_bytes(&nylon_line, so)?, 0o644),
        (ssd::PARACHUTE_SOURCE.to_string(), fmu_bytes(&parachute, so)?, 0o644),
    ];
    let out = output.map_or_else(|| path.with_extension("ssp"), Path::to_path_buf);
    write_file(&out, &zip_bytes(&entries)?, &format!("SSP, {} lines", sys.lines))
}

fn build(a: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if a.write_xml {
        return write_descriptions();
    }
    let parachute = Package::parachute(a.lines)?;
    let nylon_line = Package::nylon_line();
    check_committed(COMMITTED_XML, &nylon_line.xml());
    if a.lines == DEFAULT_LINES {
        check_committed(COMMITTED_PARACHUTE_XML, &parachute.xml());
    }
    let so = std::fs::read(&a.library).map_err(|e| {
        format!(
            "cannot read the library {}: {e} (run `cargo build --release` first)",
            a.library.display()
        )
    })?;
    if let Some(system) = &a.system {
        return write_ssp(system, &so, a.output.as_deref());
    }
    let one = match (a.model, &a.output) {
        (None, None) => None,
        (m, out) => Some((m.unwrap_or(Model::NylonLine), out.clone())),
    };
    match one {
        None => {
            write_fmu(&nylon_line, &so, Path::new("NylonLine.fmu"))?;
            write_fmu(&parachute, &so, Path::new("Parachute.fmu"))
        }
        Some((Model::NylonLine, out)) => write_fmu(&nylon_line, &so, &out.unwrap_or("NylonLine.fmu".into())),
        Some((Model::Parachute, out)) => write_fmu(&parachute, &so, &out.unwrap_or("Parachute.fmu".into())),
    }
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
