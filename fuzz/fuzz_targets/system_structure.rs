//! Fuzz the system-structure readers of the master (`orchestrator::system`): OSP
//! `OspSystemStructure.xml` (`osp::parse`, from text), SSP `.ssd` (`ssp::read_ssd`, through a
//! file in a private temp dir, with a fuzz `.ssv` beside it), `.ssv` (`ssp::parse_ssv`), `.ssp`
//! archives (`ssp::read_archive`, both with and without unpacking) and sweep files
//! (`sweep::read`, TOML and JSON).
//!
//! The first byte picks the reader. FMUs are not required (`require_fmus = false`) except in
//! the unpacking archive case, whose `$TMPDIR` is redirected to a private directory, and whose
//! scratch directory (`orchestrator::scratch`) is removed after every input. Checked: no panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use orchestrator::system::{osp, ssp, LoadOptions};
use std::path::PathBuf;
use std::sync::OnceLock;

fn dir() -> &'static PathBuf {
    static D: OnceLock<PathBuf> = OnceLock::new();
    D.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("sahc-fuzz-system-{}", std::process::id()));
        let _ = std::fs::create_dir_all(d.join("tmp"));
        // Archive unpacking goes to the scratch directory in $TMPDIR: keep it in here.
        std::env::set_var("TMPDIR", d.join("tmp"));
        d
    })
}

fn opts(require: bool) -> LoadOptions {
    LoadOptions {
        fmu_dirs: vec![],
        require_fmus: require,
    }
}

fuzz_target!(|data: &[u8]| {
    let d = dir();
    let Some((&sel, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    match sel % 6 {
        0 => {
            let _ = osp::parse("fuzz.xml", &text, d, &opts(false), d.join("fuzz.xml"));
        }
        1 => {
            // First half the .ssd, second half an .ssv it may reference as "p.ssv".
            let cut = text.find("\u{0}").unwrap_or(text.len());
            let (ssd, ssv) = text.split_at(cut);
            let p = d.join("s.ssd");
            if std::fs::write(&p, ssd).is_ok() && std::fs::write(d.join("p.ssv"), ssv).is_ok() {
                let _ = ssp::read_ssd(&p, &opts(false));
            }
        }
        2 => {
            let _ = ssp::parse_ssv("fuzz.ssv", &text);
        }
        3 | 4 => {
            let p = d.join("a.ssp");
            if std::fs::write(&p, rest).is_ok() {
                let _ = ssp::read_archive(&p, &opts(sel % 6 == 4));
            }
            // Unpacked into the process's scratch directory (below $TMPDIR): remove it.
            orchestrator::scratch::remove_all();
            orchestrator::scratch::reopen();
        }
        _ => {
            let json = rest.first().is_some_and(|b| b % 2 == 0);
            let p = d.join(if json { "s.json" } else { "s.toml" });
            if std::fs::write(&p, &*text).is_ok() {
                if let Ok(sw) = orchestrator::sweep::read(&p) {
                    let _ = orchestrator::sweep::expand(&p, &sw);
                }
            }
        }
    }
});
