//! `sahc-master`: run a co-simulation from an SSP / OSP system structure, or a sweep of them;
//! pack an `.ssd` with its parameter sets and FMUs into an `.ssp`.
//!
//! Exit codes: 0 success, 2 bad input (arguments, system file, FMU, `--set`, checkpoint),
//! 3 simulation failure (an FMU error, a discarded step, non-convergence, writing results),
//! 4 `sweep gather`: cases missing, failed or torn (named, with the resubmit command).
//! A slave that asks to end the simulation (`fmi2Discard` with `fmi2Terminated`) ends the
//! run with exit code 0; the summary line and `<output>.stats.json` name it.

use anyhow::Context;
use clap::{Parser, Subcommand};
use orchestrator::algorithm::{AlgorithmKind, StrongCoupling};
use orchestrator::run::{parse_endpoint, parse_set, RunOptions};
use orchestrator::sweep;
use std::path::PathBuf;
use std::process::ExitCode;

#[path = "../cli/slurm.rs"]
mod slurm_cli;

#[derive(Parser)]
#[command(
    name = "sahc-master",
    version,
    about = "FMI 2.0 co-simulation master for the SAHC salvage system"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
    /// Change the limits on unpacked archives: bytes=N (one archive, uncompressed),
    /// entries=N, ratio=N (uncompressed/compressed per member), live=N (all archives unpacked
    /// at one time); sizes take K, M, G. Defaults: see the orchestrator README.
    #[arg(long, global = true, value_name = "KEY=N,...")]
    archive_limits: Option<String>,
    /// Accept FMUs that an .ssp names outside itself (absolute, `..`, or by name in
    /// $SAHC_FMU_DIR).
    #[arg(long, global = true)]
    allow_external_fmus: bool,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one system structure (.ssp, .ssd or OspSystemStructure.xml).
    Run {
        system: PathBuf,
        /// Stop time [s] (default: the system file's).
        #[arg(long)]
        stop: Option<f64>,
        /// Base communication step [s] (default: the system file's).
        #[arg(long)]
        step: Option<f64>,
        /// Start time [s] (default: the system file's, else 0).
        #[arg(long)]
        start: Option<f64>,
        /// jacobi or gauss-seidel (default: the system file's, else gauss-seidel).
        #[arg(long)]
        algorithm: Option<String>,
        /// Iterate coupled groups (cycles of connections) to convergence each step.
        #[arg(long)]
        strong_coupling: bool,
        /// Strong coupling: absolute and relative tolerance on each exchanged value.
        #[arg(long, default_value_t = 1e-9)]
        coupling_tol: f64,
        /// Strong coupling: most iterations per step.
        #[arg(long, default_value_t = 20)]
        max_iterations: u32,
        /// instance.variable=value (repeatable), applied after the system's values.
        #[arg(long = "set")]
        sets: Vec<String>,
        /// Result CSV (written atomically; statistics go to <output>.stats.json).
        #[arg(long)]
        output: PathBuf,
        /// Comma-separated instance.variable list to record (default: all outputs).
        #[arg(long, value_delimiter = ',')]
        record: Option<Vec<String>>,
        /// Record every k-th base step.
        #[arg(long, default_value_t = 1)]
        record_every: u64,
        /// Write a checkpoint at this time [s] (needs --checkpoint-file).
        #[arg(long)]
        checkpoint_at: Option<f64>,
        #[arg(long)]
        checkpoint_file: Option<PathBuf>,
        /// Restart from a checkpoint written by the same system.
        #[arg(long)]
        restart: Option<PathBuf>,
        /// When connected inputs get their initial values: after-initialization, or
        /// initialization-mode as libcosim does (for cross-checks).
        #[arg(long, default_value = "after-initialization")]
        init_transfer: String,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// FMU logging on (off by default): all categories, or the comma-separated ones given.
        /// Messages go to stderr (or --log-file) as they arrive, with the instance name.
        #[arg(long, num_args = 0..=1, default_missing_value = "", value_name = "CATEGORIES")]
        log: Option<String>,
        /// Write FMU log messages to this file instead of stderr (implies --log).
        #[arg(long)]
        log_file: Option<PathBuf>,
        /// Time `off`, `every` step, or every k-th step of each instance for the statistics.
        #[arg(long, default_value = "16")]
        step_timing: String,
    },
    /// Pack an .ssd, the .ssv files it binds and its FMUs into an .ssp archive.
    Pack {
        /// The .ssd (or a directory holding SystemStructure.ssd).
        ssd: PathBuf,
        /// Where FMUs not found beside the .ssd are taken from, by file name
        /// (default: $SAHC_FMU_DIR).
        #[arg(long)]
        fmu_dir: Option<PathBuf>,
        /// The .ssp to write (atomically).
        #[arg(long)]
        output: PathBuf,
    },
    /// Run the cases of a sweep file (TOML or JSON) in parallel, or one of them; or gather.
    #[command(args_conflicts_with_subcommands = true)]
    Sweep {
        #[command(subcommand)]
        sub: Option<slurm_cli::SweepSub>,
        file: Option<PathBuf>,
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Run only this case (0-based), or `env` for SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX.
        #[arg(long)]
        case_index: Option<String>,
        /// List the cases and exit.
        #[arg(long)]
        list: bool,
    },
    /// Run a sweep as a Slurm job array: submit, status, wait.
    Slurm {
        #[command(subcommand)]
        cmd: slurm_cli::SlurmCmd,
    },
}

/// Error with the exit code it maps to.
struct Fail(u8, anyhow::Error);

fn bad(e: impl Into<anyhow::Error>) -> Fail {
    Fail(2, e.into())
}

fn exec_fail(e: orchestrator::execution::ExecError) -> Fail {
    let code = if e.is_input_error() { 2 } else { 3 };
    Fail(code, anyhow::Error::new(e))
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return ExitCode::from(if e.use_stderr() { 2 } else { 0 });
        }
    };
    // Unpacked archives and temporary outputs go away on every exit path, and on SIGINT,
    // SIGTERM, SIGHUP.
    let _cleanup = orchestrator::scratch::CleanupGuard;
    if let Err(e) = orchestrator::scratch::install_signal_cleanup() {
        eprintln!("sahc-master: error: cannot install signal handlers: {e}");
        return ExitCode::from(3);
    }
    let mut policy = orchestrator::archive::policy();
    policy.allow_external_fmus = cli.allow_external_fmus;
    if let Some(spec) = &cli.archive_limits {
        match policy.limits.parse_overrides(spec) {
            Ok(l) => policy.limits = l,
            Err(e) => {
                eprintln!("sahc-master: error: --archive-limits: {e}");
                return ExitCode::from(2);
            }
        }
    }
    orchestrator::archive::set_policy(policy);
    match real_main(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail(code, e)) => {
            eprintln!("sahc-master: error: {e:#}");
            ExitCode::from(code)
        }
    }
}

fn real_main(cli: Cli) -> Result<(), Fail> {
    match cli.cmd {
        Cmd::Run {
            system,
            stop,
            step,
            start,
            algorithm,
            strong_coupling,
            coupling_tol,
            max_iterations,
            sets,
            output,
            record,
            record_every,
            checkpoint_at,
            checkpoint_file,
            restart,
            init_transfer,
            quiet,
            log,
            log_file,
            step_timing,
        } => {
            let mut o = RunOptions::new(system, output);
            o.stop = stop;
            o.step = step;
            o.start = start;
            o.algorithm = match algorithm {
                Some(a) => Some(
                    a.parse::<AlgorithmKind>()
                        .map_err(|e| bad(anyhow::anyhow!(e)))?,
                ),
                None => None,
            };
            o.strong_coupling = StrongCoupling {
                enabled: strong_coupling,
                abs_tol: coupling_tol,
                rel_tol: coupling_tol,
                max_iterations,
                ..StrongCoupling::default()
            };
            for s in &sets {
                o.sets
                    .push(parse_set(s).map_err(|e| bad(anyhow::anyhow!(e)))?);
            }
            if let Some(r) = record {
                o.record = Some(
                    r.iter()
                        .map(|s| parse_endpoint(s.trim()))
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|e| bad(anyhow::anyhow!("--record {e}")))?,
                );
            }
            o.record_every = record_every;
            o.checkpoint_at = checkpoint_at;
            o.checkpoint_file = checkpoint_file;
            o.restart = restart;
            o.init_transfer = init_transfer
                .parse()
                .map_err(|e: String| bad(anyhow::anyhow!("--init-transfer: {e}")))?;
            o.log.enabled = log.is_some() || log_file.is_some();
            o.log.categories = log
                .unwrap_or_default()
                .split(',')
                .map(|c| c.trim().to_string())
                .filter(|c| !c.is_empty())
                .collect();
            o.log.file = log_file;
            o.step_timing = step_timing
                .parse()
                .map_err(|e: String| bad(anyhow::anyhow!("--step-timing: {e}")))?;
            let bar = if quiet {
                indicatif::ProgressBar::hidden()
            } else {
                indicatif::ProgressBar::new(1000)
            };
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "{bar:40} {percent:>3}% t = {msg} [{elapsed_precise} / eta {eta}]",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            let mut progress = |t: f64, stop: f64| {
                if stop > 0.0 {
                    bar.set_position(((t / stop) * 1000.0).clamp(0.0, 1000.0) as u64);
                    bar.set_message(format!("{t:.1} s"));
                }
            };
            let r = orchestrator::run::run(&o, &mut progress);
            bar.finish_and_clear();
            let stats = r.map_err(exec_fail)?;
            eprintln!(
                "sahc-master: {} -> {} ({} steps, {:.2} s wall, real-time factor {:.1}, master overhead {:.2} µs/step){}",
                o.system.display(),
                o.output.display(),
                stats.base_steps,
                stats.wall_s,
                stats.real_time_factor,
                stats.master_overhead_per_step_us,
                stats.termination_note()
            );
            for line in stats.log_summary() {
                eprintln!("sahc-master: {line}");
            }
            Ok(())
        }
        Cmd::Pack {
            ssd,
            fmu_dir,
            output,
        } => {
            let dir = fmu_dir
                .or_else(|| std::env::var_os("SAHC_FMU_DIR").map(PathBuf::from))
                .unwrap_or_else(|| PathBuf::from("."));
            let p = orchestrator::system::ssp::pack(&ssd, &dir, &output).map_err(bad)?;
            eprintln!("sahc-master: {} -> {}", ssd.display(), p.display());
            Ok(())
        }
        Cmd::Slurm { cmd } => slurm_cli::slurm_main(cmd),
        Cmd::Sweep {
            sub,
            file,
            threads,
            case_index,
            list,
        } => {
            if let Some(sub) = sub {
                return slurm_cli::sweep_sub(sub);
            }
            let file = file.ok_or_else(|| {
                bad(anyhow::anyhow!(
                    "sweep: a sweep file (or `sweep gather <output folder>`) expected"
                ))
            })?;
            let sw = sweep::read(&file).map_err(bad)?;
            let cases = sweep::expand(&file, &sw).map_err(bad)?;
            if list {
                for (i, (n, o)) in cases.iter().enumerate() {
                    println!("{i}\t{n}\t{}", o.output.display());
                }
                return Ok(());
            }
            let selected: Vec<usize> = match case_index {
                Some(ci) => {
                    let i = sweep::case_index(&ci).map_err(|e| bad(anyhow::anyhow!(e)))?;
                    cases
                        .get(i)
                        .with_context(|| {
                            format!(
                                "case index {i}: the sweep has {} cases (0..{})",
                                cases.len(),
                                cases.len().saturating_sub(1)
                            )
                        })
                        .map_err(bad)?;
                    vec![i]
                }
                None => (0..cases.len()).collect(),
            };
            // the manifest, a record per case and (all cases) the summary, for `sweep gather`
            let results = orchestrator::gather::run_recorded(&file, &cases, &selected, threads)
                .map_err(|e| Fail(3, e.into()))?;
            let mut code = 0u8;
            for r in &results {
                match &r.error {
                    None => eprintln!(
                        "ok    {} -> {} ({:.2} s{})",
                        r.name,
                        r.output.display(),
                        r.wall_s,
                        r.termination_note()
                    ),
                    Some(e) => {
                        eprintln!("FAIL  {}: {e}", r.name);
                        code = code.max(if r.input_error { 2 } else { 3 });
                    }
                }
            }
            if code != 0 {
                let failed = results.iter().filter(|r| !r.ok).count();
                return Err(Fail(
                    code,
                    anyhow::anyhow!("{failed} of {} cases failed", results.len()),
                ));
            }
            Ok(())
        }
    }
}
