//! Time of one windowed-LSTM prediction (batch 1, one thread) with the shipped weights:
//! the f32 fast path (`forward_normalised`) and the f64 reference (`forward_reference`),
//! interleaved, best of `rounds` rounds of 20 predictions each.
//! `cargo run -p predictor_lstm --release --example forward_cost -- [rounds]`
use predictor_lstm::LstmNet;
use std::path::Path;
use std::time::Instant;

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("resources/lstm.safetensors");
    let net = match LstmNet::from_file(&file) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("forward_cost: {e}");
            std::process::exit(2);
        }
    };
    let x: Vec<[f64; 2]> = (0..net.window)
        .map(|k| {
            let t = k as f64 * net.dt_s;
            [(0.52 * t).sin(), 0.5 * (0.52 * t + 0.7).sin()]
        })
        .collect();
    let (mut fast, mut reference) = (f64::INFINITY, f64::INFINITY);
    let mut sink = 0.0;
    for _ in 0..rounds {
        let t0 = Instant::now();
        for _ in 0..20 {
            sink += net.forward_normalised(&x)[0];
        }
        fast = fast.min(t0.elapsed().as_secs_f64() / 20.0);
        let t0 = Instant::now();
        for _ in 0..20 {
            sink += net.forward_reference(&x)[0];
        }
        reference = reference.min(t0.elapsed().as_secs_f64() / 20.0);
    }
    std::hint::black_box(sink);
    println!(
        "windowed LSTM H {} window {} FC {}: f32 fast path {:.3} ms, f64 reference {:.3} ms per prediction (best of {rounds})",
        net.hidden,
        net.window,
        net.fc,
        fast * 1e3,
        reference * 1e3
    );
}
