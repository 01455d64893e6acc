//! `paper`: run every experiment of the paper through the Rust master and write a results folder
//! (plots, CSV, `summary.json`, `report.md`). See `examples/paper/README.md`.

use anyhow::{Context, Result};
use clap::Parser;
use paper::cases::{cases, CaseSpec, Durations, Plan};
use paper::runner::{self, CaseResult};
use std::path::PathBuf;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "paper",
    about = "Reproduce Zhang et al. 2023 (Figs. 9-15) through the Rust master"
)]
struct Cli {
    /// Results folder.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Directory of the packaged FMUs (`cargo xtask package`).
    #[arg(long)]
    fmu_dir: Option<PathBuf>,
    /// Directory of the salvage system files.
    #[arg(long, default_value = "examples/salvage")]
    salvage: PathBuf,
    /// Worker threads (default: available cores).
    #[arg(long)]
    threads: Option<usize>,
    /// All nine Fig. 4 sea states (× `--seeds`), in addition to the test sea.
    #[arg(long)]
    all_seas: bool,
    /// Seeds per sea state with `--all-seas` (1, 2, ... N).
    #[arg(long, default_value_t = 1)]
    seeds: i64,
    /// Analysed length of the headline cases (Figs. 13, 15, swap) [s]: the paper's 2000 s;
    /// shorter for a quicker look.
    #[arg(long, default_value_t = 2000.0)]
    headline: f64,
    /// Analysed length of the sweep cases (Fig. 12, horizon sweeps, estimators, seas) [s]: the
    /// paper's 2000 s.
    #[arg(long, default_value_t = 2000.0)]
    sweep: f64,
    /// Warm-up before the statistics [s].
    #[arg(long, default_value_t = 50.0)]
    warmup: f64,
    /// Base communication step [s] (default: the system files').
    #[arg(long)]
    step: Option<f64>,
    /// Run only the cases whose name starts with one of these prefixes (comma-separated).
    #[arg(long, value_delimiter = ',')]
    only: Option<Vec<String>>,
    /// Lead sweep step [s] (Fig. 12).
    #[arg(long, default_value_t = 0.1)]
    lead_step: f64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Write the selected cases as `<out>/sweep_cluster.toml` for `sahc-master slurm submit`
    /// (every base step of the columns the metrics need) and exit without running them.
    #[arg(long, conflicts_with = "from_gathered")]
    cluster_sweep: bool,
    /// Build the results folder from the gathered cluster output `<out>/cluster-runs` (after
    /// `sahc-master sweep gather`) instead of running the cases; same case options as for
    /// `--cluster-sweep`.
    #[arg(long)]
    from_gathered: bool,
}

fn main() -> Result<()> {
    let cli = Cli::parse();
    // The master's unpack directory and temporary outputs go away at exit and on signals.
    let _cleanup = orchestrator::scratch::CleanupGuard;
    orchestrator::scratch::install_signal_cleanup()?;
    let t0 = Instant::now();
    std::fs::create_dir_all(&cli.out).with_context(|| format!("creating {}", cli.out.display()))?;
    let plan = plan(&cli);
    let mut list = cases(&plan);
    if let Some(p) = &cli.only {
        list.retain(|c| p.iter().any(|x| c.name.starts_with(x.as_str())));
    }
    let systems = runner::prepare_systems(&cli.salvage, &fmu_dir(&cli), &cli.out)?;
    for (v, why) in &systems.missing {
        eprintln!("paper: system {v:?} not available: {why}");
    }
    if cli.cluster_sweep {
        return cluster_sweep(&cli, &systems, &list);
    }
    let opts = runner::write_sweep(&cli.out, &systems, &list, cli.step)?;
    let threads = cli.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    eprintln!(
        "paper: {} cases on {threads} thread(s), {:.0} simulated s in all ({:.0} full-system s; progress in those); results in {}",
        list.len(),
        list.iter().map(|c| c.stop_s).sum::<f64>(),
        list.iter().map(|c| c.cost()).sum::<f64>(),
        cli.out.display()
    );
    if cli.from_gathered {
        return from_gathered(&cli, &plan, &systems, &list);
    }
    let mut results = runner::run_all(&list, &systems, &opts, threads, cli.quiet);
    results.extend(beyond(&cli, &plan, &systems, &results, threads)?);
    let wall = t0.elapsed().as_secs_f64();
    paper::report::write_all(&cli.out, &plan, &results, &systems, wall, threads)?;
    let failed = results.iter().filter(|r| r.failed_unexpectedly()).count();
    let refused = results.iter().filter(|r| r.refused_as_expected()).count();
    eprintln!(
        "paper: {} cases, {failed} failed, {refused} refused by their predictor as planned, \
         {wall:.1} s wall; see {}/report.md",
        results.len(),
        cli.out.display()
    );
    Ok(())
}

/// `--fmu-dir`, else `$CARGO_TARGET_DIR/fmu`, else `target/fmu`.
fn fmu_dir(cli: &Cli) -> PathBuf {
    match &cli.fmu_dir {
        Some(d) => d.clone(),
        None => std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("target"))
            .join("fmu"),
    }
}

/// The plan of the options: durations, lead step, sea states.
fn plan(cli: &Cli) -> Plan {
    let durations = Durations {
        headline_s: cli.headline,
        sweep_s: cli.sweep,
        warmup_s: cli.warmup,
    };
    let mut plan = Plan::default_with(durations);
    if (cli.lead_step - 0.1).abs() > 1e-12 {
        let n = (2.0 / cli.lead_step).round() as i64;
        plan.leads_s = (-n..=n)
            .map(|i| (i as f64 * cli.lead_step * 1e6).round() / 1e6)
            .collect();
    }
    if cli.all_seas {
        plan.seas_seeds = (1..=cli.seeds.max(1)).collect();
    }
    plan
}

/// `--cluster-sweep`: write the cases as a cluster sweep and say how to run it.
fn cluster_sweep(cli: &Cli, systems: &runner::Systems, list: &[CaseSpec]) -> Result<()> {
    let (p, n) = paper::cluster::write_cluster_sweep(&cli.out, systems, list, cli.step)?;
    eprintln!(
        "paper: {n} cases -> {}\n  sahc-master slurm submit {}\n  sahc-master slurm wait <job> && sahc-master sweep gather {}\n  then this command with --from-gathered instead of --cluster-sweep",
        p.display(),
        p.display(),
        cli.out.join(paper::cluster::RUNS_DIR).display()
    );
    Ok(())
}

/// `--from-gathered`: the results folder from the gathered cluster output.
fn from_gathered(
    cli: &Cli,
    plan: &Plan,
    systems: &runner::Systems,
    list: &[CaseSpec],
) -> Result<()> {
    // the cases ran elsewhere: wall time = the tasks' own, summed (as on one thread)
    let results = paper::cluster::results_from_gathered(&cli.out, systems, list, cli.step)?;
    let wall: f64 = results.iter().map(|r| r.wall_s).sum();
    paper::report::write_all(&cli.out, plan, &results, systems, wall, 1)?;
    eprintln!(
        "paper: {} gathered cases (the second phase, beyond_*, is not part of a cluster sweep); see {}/report.md",
        results.len(),
        cli.out.display()
    );
    Ok(())
}

/// Beyond the paper, second phase: the noise-level cases with the best Kalman configuration
/// of the first phase (unless `--only` leaves them out).
fn beyond(
    cli: &Cli,
    plan: &Plan,
    systems: &runner::Systems,
    results: &[CaseResult],
    threads: usize,
) -> Result<Vec<CaseResult>> {
    let want_beyond = cli.only.as_ref().is_none_or(|p| {
        p.iter()
            .any(|x| "beyond".starts_with(x.as_str()) || x.starts_with("beyond"))
    });
    if !want_beyond {
        return Ok(Vec::new());
    }
    let Some((var, h)) = paper::cases::best_kalman(results) else {
        eprintln!("paper: beyond the paper skipped: no Kalman estimator case succeeded");
        return Ok(Vec::new());
    };
    let extra = paper::cases::beyond_cases(plan, var, h);
    eprintln!(
        "paper: beyond the paper: {} noise-level cases with Kalman + {} {h} s",
        extra.len(),
        var.key()
    );
    let o2 = runner::write_sweep_named(&cli.out, "sweep_beyond.toml", systems, &extra, cli.step)?;
    Ok(runner::run_all(&extra, systems, &o2, threads, cli.quiet))
}
