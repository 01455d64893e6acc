//! Build automation for the workspace (the `cargo xtask` pattern; alias in `.cargo/config.toml`).
//!
//! ```text
//! cargo xtask package [--debug] [<crate>...]   build and pack <target-dir>/fmu/<id>.fmu
//! cargo xtask list                             FMU crates found under fmus/
//! cargo xtask describe <crate> [--debug]       build one and print its modelDescription.xml
//! ```
//!
//! An FMU crate is any workspace package under `fmus/` with a cargo feature `export`. xtask
//! depends on no FMU crate (no dependency cycle, no list to maintain): it builds the cdylib with
//! `cargo build --profile fmu-release -p <crate> --features <crate>/export --lib` (profile
//! `fmu-release` = release settings in its own folder, see the root Cargo.toml), loads the built `.so` and calls the
//! non-FMI symbol `sahc_model_description_xml` that `fmi2_export::export_fmu!` emits, which
//! returns the complete `modelDescription.xml` (GUID filled) from the crate's own table.

mod archive;
mod describe;

use xtask::workspace;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(name = "xtask", about = "Workspace automation: package the FMUs")]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build every FMU crate (or the named ones) and write <target-dir>/fmu/<id>.fmu.
    Package {
        /// Build in profile fmu-debug (= dev settings) instead of fmu-release (= release settings).
        #[arg(long)]
        debug: bool,
        /// Crates to package (default: every crate under fmus/ with an `export` feature).
        crates: Vec<String>,
    },
    /// List the FMU crates.
    List,
    /// Build one FMU crate and print its modelDescription.xml.
    Describe {
        crate_name: String,
        #[arg(long)]
        debug: bool,
    },
}

fn main() {
    if let Err(e) = run() {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    let ws = workspace::Workspace::load()?;
    match cli.cmd {
        Cmd::List => {
            for c in &ws.fmu_crates {
                println!("{}\t{}", c.name, c.dir.display());
            }
        }
        Cmd::Describe { crate_name, debug } => {
            let c = ws.find(&crate_name)?;
            let so = ws.build(c, debug)?;
            let d = describe::describe(&so, c)?;
            print!("{}", d.xml);
        }
        Cmd::Package { debug, crates } => {
            let selected = if crates.is_empty() {
                ws.fmu_crates.iter().collect::<Vec<_>>()
            } else {
                crates
                    .iter()
                    .map(|n| ws.find(n))
                    .collect::<Result<Vec<_>>>()?
            };
            if selected.is_empty() {
                bail!(
                    "no FMU crate found under {}/fmus (a crate with a cargo feature `export`)",
                    ws.root.display()
                );
            }
            let out_dir = ws.fmu_dir();
            std::fs::create_dir_all(&out_dir)
                .with_context(|| format!("creating {}", out_dir.display()))?;
            let mut written: Vec<PathBuf> = Vec::new();
            let mut failed: Vec<String> = Vec::new();
            // One batched build; if it fails, build crate by crate so the others still get packaged.
            let built = match ws.build_many(&selected, debug) {
                Ok(b) => b.into_iter().map(|(_, so)| Ok(so)).collect::<Vec<_>>(),
                Err(e) if selected.len() > 1 => {
                    eprintln!("xtask: {e:#}; building one crate at a time");
                    selected.iter().map(|c| ws.build(c, debug)).collect()
                }
                Err(e) => vec![Err(e)],
            };
            for (c, so) in selected.iter().zip(built) {
                match so.and_then(|so| package_one(c, &so, &out_dir)) {
                    Ok(p) => written.push(p),
                    Err(e) => {
                        eprintln!("xtask: {}: {e:#}", c.name);
                        failed.push(c.name.clone());
                    }
                }
            }
            if crates.is_empty() {
                remove_stale(&out_dir, &written)?;
            }
            println!(
                "packaged {} FMU(s) into {}",
                written.len(),
                out_dir.display()
            );
            for p in &written {
                println!("  {}", p.display());
            }
            if !failed.is_empty() {
                bail!("packaging failed for: {}", failed.join(", "));
            }
        }
    }
    Ok(())
}

fn package_one(
    c: &workspace::FmuCrate,
    so: &std::path::Path,
    out_dir: &std::path::Path,
) -> Result<PathBuf> {
    let d = describe::describe(so, c)?;
    for p in modeldesc::validate(&d.md) {
        eprintln!("xtask: warning: {}: {p}", c.name);
    }
    let id = d.md.model_identifier().to_string();
    let fmu = out_dir.join(format!("{id}.fmu"));
    archive::write_fmu(&fmu, &d, so, c)?;
    Ok(fmu)
}

/// Remove `.fmu` files of crates that no longer exist (only after packaging everything).
fn remove_stale(out_dir: &std::path::Path, keep: &[PathBuf]) -> Result<()> {
    for e in std::fs::read_dir(out_dir)? {
        let p = e?.path();
        let is_fmu = p.extension().is_some_and(|x| x == "fmu");
        if is_fmu && !keep.contains(&p) {
            eprintln!("xtask: removing stale {}", p.display());
            std::fs::remove_file(&p)?;
        }
    }
    Ok(())
}
