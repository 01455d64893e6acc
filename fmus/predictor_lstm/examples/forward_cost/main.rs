//! Time of one windowed-LSTM prediction (batch 1, one thread) with the shipped weights, against
//! PyTorch in the same run: the FMU's f32 pass ([`FastNet::forward_normalised`], weights packed
//! once), the same pass packing per call ([`LstmNet::forward_normalised`]), the f64 reference
//! ([`LstmNet::forward_reference`]) and PyTorch (`scripts/bench_torch.py --serve`: the same
//! file's weights, the same window, 1 thread, batch 1, `torch.inference_mode`). Each round
//! times `reps` predictions of each in turn (after one uncounted round); printed: best and
//! median of the rounds, the ratio to PyTorch and the load average before and after.
//!
//! `cargo run -p predictor_lstm --release --example forward_cost -- [--rounds N] [--reps R]
//! [--python PATH]` (default `python3`). Without an importable torch it says so and prints its
//! own figures only.
mod torch;

use predictor_common::weights::TrainedNet as _;
use predictor_lstm::{FastNet, LstmNet};
use std::path::{Path, PathBuf};
use std::time::Instant;
use torch::Torch;

struct Options {
    rounds: usize,
    reps: usize,
    python: String,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        rounds: 10,
        reps: 20,
        python: "python3".into(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{a} needs a value"));
        let count = |v: String| match v.parse::<usize>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(format!("{a}: '{v}' is not a positive count")),
        };
        match a.as_str() {
            "--rounds" => o.rounds = count(value()?)?,
            "--reps" => o.reps = count(value()?)?,
            "--python" => o.python = value()?,
            _ => {
                return Err(format!(
                    "unknown argument '{a}' (--rounds N, --reps R, --python PATH)"
                ))
            }
        }
    }
    Ok(o)
}

fn main() {
    if let Err(e) = run() {
        eprintln!("forward_cost: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let o = options()?;
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let file = dir.join("resources/lstm.safetensors");
    let net = LstmNet::from_file(&file).map_err(|e| e.to_string())?;
    let fast = FastNet::new(net.clone().into());
    let x = window(&net);
    let script: PathBuf = dir.join("../../scripts/bench_torch.py");
    let mut torch = match Torch::start(&o.python, &script, &file) {
        Ok(t) => Some(t),
        Err(e) => {
            println!("no PyTorch figure: {e}");
            None
        }
    };
    if let Some(t) = torch.as_mut() {
        let theirs = t.outputs(&x)?;
        println!(
            "{} agrees: {}",
            t.version,
            agreement(&fast.forward_normalised(&x), &theirs)
        );
    }
    let load0 = load_average();
    let (mut ours, mut per_call, mut reference, mut theirs) = (vec![], vec![], vec![], vec![]);
    let mut sink = 0.0;
    // Round 0 warms caches, allocators and PyTorch's dispatch up; it is not counted.
    for round in 0..=o.rounds {
        let a = timed(o.reps, || sink += fast.forward_normalised(&x)[0]);
        let b = timed(o.reps, || sink += net.forward_normalised(&x)[0]);
        let c = timed(o.reps, || sink += net.forward_reference(&x)[0]);
        let d = torch.as_mut().map(|t| t.time(o.reps)).transpose()?;
        if round > 0 {
            ours.push(a);
            per_call.push(b);
            reference.push(c);
            theirs.extend(d);
        }
    }
    std::hint::black_box(sink);
    println!(
        "windowed LSTM H {} window {} FC {}, batch 1, 1 thread: {} rounds of {} predictions \
         each, interleaved",
        net.hidden, net.window, net.fc, o.rounds, o.reps
    );
    println!("load average before {load0}, after {}", load_average());
    println!("| pass | best µs | median µs |\n|---|---:|---:|");
    row("this FMU: f32 pass, weights packed at load", &ours);
    row("f32 pass packing per call", &per_call);
    row("f64 reference pass", &reference);
    if let Some(t) = &torch {
        row(&t.version, &theirs);
        println!(
            "ratio FMU / PyTorch: best {:.2}, median {:.2}",
            best(&ours) / best(&theirs),
            median(&ours) / median(&theirs)
        );
    }
    Ok(())
}

/// A normalised test window of the network's length (two incommensurate sines).
fn window(net: &LstmNet) -> Vec<[f64; 2]> {
    (0..net.window)
        .map(|k| {
            let t = k as f64 * net.dt_s;
            [(0.52 * t).sin(), 0.5 * (0.52 * t + 0.7).sin()]
        })
        .collect()
}

/// Mean seconds per call over `reps` calls.
fn timed(reps: usize, mut f: impl FnMut()) -> f64 {
    let t0 = Instant::now();
    for _ in 0..reps {
        f();
    }
    t0.elapsed().as_secs_f64() / reps as f64
}

/// Largest output difference, absolute and relative to the largest output.
fn agreement(ours: &[f64], theirs: &[f64]) -> String {
    if ours.len() != theirs.len() {
        return format!("NO: {} outputs against {}", ours.len(), theirs.len());
    }
    let diff = ours
        .iter()
        .zip(theirs)
        .fold(0f64, |a, (u, v)| a.max((u - v).abs()));
    let big = theirs.iter().fold(0f64, |a, v| a.max(v.abs()));
    format!(
        "max |Δ| {diff:.2e} ({:.1e} of the largest output)",
        diff / big
    )
}

fn best(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    match s.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => s[n / 2],
        n => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

fn row(what: &str, v: &[f64]) {
    println!("| {what} | {:.1} | {:.1} |", best(v) * 1e6, median(v) * 1e6);
}

/// `/proc/loadavg`'s three averages, or "unknown".
fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .map(|s| s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|| "unknown".into())
}
