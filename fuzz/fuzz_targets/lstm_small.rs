//! A small LSTM weights file (H = 3, F = 4, window 30, 50 steps of 0.1 s, the FMU's
//! contract) written once into a private resources directory: the shipped network is
//! too slow for a fuzz loop and may not exist yet; the ABI paths are the same. Written by
//! hand in the safetensors layout (u64 LE header length, JSON header, f32 LE data) so that
//! it does not depend on the crate's own writer, which is still changing.
use std::sync::OnceLock;

pub fn weights() -> Vec<u8> {
    let (h, f, m) = (3usize, 4usize, 50usize);
    let tensors: [(&str, Vec<usize>); 11] = [
        ("lstm.weight_ih_l0", vec![4 * h, 2]),
        ("lstm.weight_hh_l0", vec![4 * h, h]),
        ("lstm.bias_ih_l0", vec![4 * h]),
        ("lstm.bias_hh_l0", vec![4 * h]),
        ("fc1.weight", vec![f, h]),
        ("fc1.bias", vec![f]),
        ("fc2.weight", vec![f, f]),
        ("fc2.bias", vec![f]),
        ("fc3.weight", vec![2 * m, f]),
        ("fc3.bias", vec![2 * m]),
        ("norm.scale", vec![2]),
    ];
    let mut data: Vec<u8> = Vec::new();
    let mut header = format!(
        "{{\"__metadata__\":{{\"format\":\"predictor_lstm/1\",\"hidden\":\"{h}\",\"fc\":\"{f}\",\"window\":\"30\",\"horizon_steps\":\"{m}\",\"dt_s\":\"0.1\",\"trained_by\":\"fuzz\",\"training\":\"none\"}}"
    );
    for (name, shape) in tensors.iter() {
        let n: usize = shape.iter().product();
        let begin = data.len();
        for k in 0..n {
            let v: f32 = if *name == "norm.scale" {
                [1.0, 0.05][k % 2]
            } else {
                ((k * 37 % 11) as f32 - 5.0) * 0.05
            };
            data.extend_from_slice(&v.to_le_bytes());
        }
        let dims: Vec<String> = shape.iter().map(|d| d.to_string()).collect();
        header.push_str(&format!(
            ",\"{name}\":{{\"dtype\":\"F32\",\"shape\":[{}],\"data_offsets\":[{begin},{}]}}",
            dims.join(","),
            data.len()
        ));
    }
    header.push('}');
    while header.len() % 8 != 0 {
        header.push(' ');
    }
    let mut out = (header.len() as u64).to_le_bytes().to_vec();
    out.extend_from_slice(header.as_bytes());
    out.extend_from_slice(&data);
    out
}

pub fn resources() -> &'static str {
    static D: OnceLock<String> = OnceLock::new();
    D.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("sahc-fuzz-lstm-{}", std::process::id()));
        let _ = std::fs::create_dir_all(&d);
        let _ = std::fs::write(d.join(predictor_lstm::WEIGHTS_FILE), weights());
        d.to_string_lossy().into_owned()
    })
}
