//! Reading a predictor's safetensors weights file: the checks every network predictor needs
//! (file readable, header valid, `format` tag, bounded sizes, finite `dt_s`, tensor present with
//! the expected shape and dtype, finite values), each error naming the file, the metadata key
//! or tensor, and what was expected. Shared by `predictor_lstm` and `predictor_lstm_stream`.
//!
//! Tensors may be F32 or F16 (widened exactly, via the `half` crate); values are returned as
//! f32.

// Indexing here is in bounds by construction: byte chunks of exact width (chunks_exact) and set indices returned by the selection over the same list.
#![allow(clippy::indexing_slicing)]

use safetensors::{Dtype, SafeTensors};
use std::collections::HashMap;
use std::path::Path;

/// Largest size (`hidden`, `fc`, `window`, `horizon_steps`, ...) a weights file may declare:
/// bounded before any size arithmetic or allocation (an unbounded `hidden` overflowed
/// `4 * hidden`, found by the resource_readers fuzz target).
pub const MAX_SIZE: usize = 1 << 20;
/// Largest weights file read [bytes] (the shipped ones are below 1 MB).
pub const MAX_FILE_BYTES: u64 = 64 << 20;

/// A weights file problem, with the file and what was expected.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightsError(pub String);

impl std::fmt::Display for WeightsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for WeightsError {}

/// Read a whole weights file; the error names the path.
pub fn read(path: &Path) -> Result<Vec<u8>, WeightsError> {
    modeldesc::resource::read_bytes(path, MAX_FILE_BYTES)
        .map_err(|e| WeightsError(format!("{}: cannot read: {e}", path.display())))
}

/// A parsed safetensors file whose `format` tag has been checked.
pub struct WeightsFile<'a> {
    st: SafeTensors<'a>,
    meta: HashMap<String, String>,
    file: String,
}

impl<'a> WeightsFile<'a> {
    /// Parse `bytes` (`file` names the source in messages) and check `format` == `format`.
    pub fn parse(bytes: &'a [u8], file: &str, format: &str) -> Result<Self, WeightsError> {
        let st = SafeTensors::deserialize(bytes).map_err(|e| {
            WeightsError(format!(
                "{file}: not a valid safetensors file (truncated?): {e}"
            ))
        })?;
        let (_, md) = SafeTensors::read_metadata(bytes)
            .map_err(|e| WeightsError(format!("{file}: not a valid safetensors file: {e}")))?;
        let meta = md.metadata().clone().unwrap_or_default();
        match meta.get("format") {
            Some(f) if f == format => {}
            other => {
                return Err(WeightsError(format!(
                    "{file}: metadata 'format': expected \"{format}\", found {other:?}"
                )))
            }
        }
        Ok(WeightsFile {
            st,
            meta,
            file: file.to_string(),
        })
    }

    /// A size from the metadata: an unsigned integer in 1..=[`MAX_SIZE`].
    pub fn size(&self, key: &str) -> Result<usize, WeightsError> {
        let file = &self.file;
        let v = self
            .meta
            .get(key)
            .ok_or_else(|| WeightsError(format!("{file}: metadata '{key}' missing")))?;
        let n: usize = v.parse().map_err(|_| {
            WeightsError(format!(
                "{file}: metadata '{key}': expected an unsigned integer, found {v:?}"
            ))
        })?;
        if n == 0 {
            return Err(WeightsError(format!(
                "{file}: metadata '{key}': expected >= 1, found 0"
            )));
        }
        if n > MAX_SIZE {
            return Err(WeightsError(format!(
                "{file}: metadata '{key}': expected at most {MAX_SIZE}, found {n}"
            )));
        }
        Ok(n)
    }

    /// `dt_s` from the metadata: a finite positive number [s].
    pub fn dt_s(&self) -> Result<f64, WeightsError> {
        self.meta
            .get("dt_s")
            .and_then(|s| s.parse().ok())
            .filter(|d: &f64| d.is_finite() && *d > 0.0)
            .ok_or_else(|| {
                WeightsError(format!(
                    "{}: metadata 'dt_s': expected a finite positive number",
                    self.file
                ))
            })
    }

    /// A free-text metadata entry ("" when absent).
    pub fn text(&self, key: &str) -> String {
        self.meta.get(key).cloned().unwrap_or_default()
    }

    /// Tensor `name` with exactly `shape`, F32 or F16, all values finite.
    pub fn tensor(&self, name: &str, shape: &[usize]) -> Result<Vec<f32>, WeightsError> {
        let file = &self.file;
        let t = self.st.tensor(name).map_err(|_| {
            WeightsError(format!(
                "{file}: tensor '{name}' missing (expected shape {shape:?})"
            ))
        })?;
        if t.shape() != shape {
            return Err(WeightsError(format!(
                "{file}: tensor '{name}': expected shape {shape:?}, found {:?}",
                t.shape()
            )));
        }
        let v: Vec<f32> = match t.dtype() {
            Dtype::F32 => t
                .data()
                .chunks_exact(4)
                .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
                .collect(),
            Dtype::F16 => t
                .data()
                .chunks_exact(2)
                .map(|b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
                .collect(),
            other => {
                return Err(WeightsError(format!(
                    "{file}: tensor '{name}': expected dtype F16 or F32, found {other:?}"
                )))
            }
        };
        let n: usize = shape.iter().product();
        if v.len() != n || v.iter().any(|x| !x.is_finite()) {
            return Err(WeightsError(format!(
                "{file}: tensor '{name}': expected {n} finite values"
            )));
        }
        Ok(v)
    }

    /// `norm.scale`: the two positive input/output divisors (heave [m], pitch [rad]).
    /// The one LSTM layer (2 inputs, `hidden` units) under PyTorch's names:
    /// `[weight_ih, weight_hh, bias_ih, bias_hh]` (gate order i, f, g, o).
    pub fn lstm_layer(&self, hidden: usize) -> Result<[Vec<f32>; 4], WeightsError> {
        let h4 = 4 * hidden;
        Ok([
            self.tensor("lstm.weight_ih_l0", &[h4, 2])?,
            self.tensor("lstm.weight_hh_l0", &[h4, hidden])?,
            self.tensor("lstm.bias_ih_l0", &[h4])?,
            self.tensor("lstm.bias_hh_l0", &[h4])?,
        ])
    }

    pub fn scale(&self) -> Result<[f32; 2], WeightsError> {
        match self.tensor("norm.scale", &[2])?.as_slice() {
            [a, b] if *a > 0.0 && *b > 0.0 => Ok([*a, *b]),
            other => Err(WeightsError(format!(
                "{}: tensor 'norm.scale': expected two positive values, found {other:?}",
                self.file
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(meta: &str, tensors: &[(&str, &str, &[usize], Vec<u8>)]) -> Vec<u8> {
        let mut header = format!("{{\"__metadata__\":{{{meta}}}");
        let mut data = Vec::new();
        for (name, dtype, shape, bytes) in tensors {
            let (a, b) = (data.len(), data.len() + bytes.len());
            header += &format!(
                ",\"{name}\":{{\"dtype\":\"{dtype}\",\"shape\":{shape:?},\"data_offsets\":[{a},{b}]}}"
            );
            data.extend_from_slice(bytes);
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

    #[test]
    fn reads_f32_and_f16_and_names_every_problem() {
        let f32s: Vec<u8> = [1.5f32, -2.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let f16s: Vec<u8> = [1.5f32, -2.0]
            .iter()
            .flat_map(|v| half::f16::from_f32(*v).to_le_bytes())
            .collect();
        let b = file(
            "\"format\":\"x/1\",\"hidden\":\"3\",\"dt_s\":\"0.1\",\"zero\":\"0\",\"big\":\"2097152\"",
            &[
                ("a", "F32", &[2], f32s.clone()),
                ("h", "F16", &[2], f16s),
                ("i", "I32", &[2], f32s),
            ],
        );
        let w = WeightsFile::parse(&b, "w.st", "x/1").unwrap();
        assert_eq!(w.size("hidden").unwrap(), 3);
        assert_eq!(w.dt_s().unwrap(), 0.1);
        assert_eq!(w.tensor("a", &[2]).unwrap(), vec![1.5, -2.0]);
        assert_eq!(w.tensor("h", &[2]).unwrap(), vec![1.5, -2.0]);
        let msg = |r: Result<Vec<f32>, WeightsError>| r.unwrap_err().0;
        assert!(msg(w.tensor("a", &[3])).contains("'a': expected shape [3], found [2]"));
        assert!(msg(w.tensor("b", &[2])).contains("'b' missing"));
        assert!(msg(w.tensor("i", &[2])).contains("expected dtype F16 or F32"));
        assert!(w.size("zero").unwrap_err().0.contains("expected >= 1"));
        assert!(w.size("big").unwrap_err().0.contains("at most"));
        assert!(w.size("nope").unwrap_err().0.contains("'nope' missing"));
        let e = WeightsFile::parse(&b, "w.st", "y/1").err().unwrap().0;
        assert!(e.contains("w.st") && e.contains("expected \"y/1\""), "{e}");
        let e = WeightsFile::parse(&b[..b.len() - 3], "w.st", "x/1")
            .err()
            .unwrap()
            .0;
        assert!(e.contains("truncated"), "{e}");
    }

    /// A set's chain and target come from its metadata; a target other than 0 or 1, or a tag
    /// the entries contradict, is an error naming the file and the key.
    #[test]
    fn set_chain_reads_the_target_and_names_bad_entries() {
        let meta = |tag: &str, target: &str| {
            file(
                &format!(
                    "\"format\":\"x/1\",\"chain\":\"{tag}\",\"chain.noise_heave\":\"0.063\",\"chain.noise_pitch\":\"0.00239\",\"chain.input_filter\":\"1\",\"chain.omega_n\":\"0.8\"{target}"
                ),
                &[],
            )
        };
        let chain = |b: &[u8]| WeightsFile::parse(b, "w.st", "x/1").unwrap().chain();
        let b = meta("noisy_eq21_target_filtered", ",\"chain.target\":\"1\"");
        assert!(chain(&b).unwrap().chain.predicts_filtered());
        let b = meta("noisy_eq21", "");
        assert!(!chain(&b).unwrap().chain.target_filtered);
        let b = meta("noisy_eq21", ",\"chain.target\":\"2\"");
        let e = chain(&b).unwrap_err().0;
        assert!(
            e.contains("w.st") && e.contains("'chain.target': expected 0 or 1"),
            "{e}"
        );
        let b = meta("noisy_eq21", ",\"chain.target\":\"1\"");
        let e = chain(&b).unwrap_err().0;
        assert!(e.contains("metadata 'chain' is \"noisy_eq21\""), "{e}");
    }
}

/// The input chain a weight set was fitted for, from its metadata: `chain` (tag, see
/// [`crate::InputChain::tag`]), `chain.noise_heave` [m], `chain.noise_pitch` [rad],
/// `chain.input_filter` (0/1), `chain.omega_n` [rad/s], `chain.target` (0/1, absent = 0: the
/// set predicts the true motion). A file without `chain` was fitted on clean inputs.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SetChain {
    /// File the set was read from (for messages).
    pub file: String,
    pub chain: crate::InputChain,
}

/// Weight-set tags a network predictor may ship, in file order: `<stem>.safetensors` (clean),
/// `<stem>_noisy.safetensors`, `<stem>_noisy_eq21.safetensors`,
/// `<stem>_noisy_eq21_target_filtered.safetensors` (the paper's target: the filtered motion).
pub const SET_TAGS: [&str; 4] = ["clean", "noisy", "noisy_eq21", "noisy_eq21_target_filtered"];

/// A declared noise std is accepted by a noisy set fitted for σ when σ / 2 ≤ declared ≤ 2σ.
pub const NOISE_FACTOR: f64 = 2.0;
/// A declared ωn is accepted by an Eq. 21 set fitted for ωn₀ when |ωn − ωn₀| ≤ 1 % ωn₀.
pub const OMEGA_N_TOLERANCE: f64 = 0.01;

/// File name of the set `tag` of `stem`.
pub fn set_file(stem: &str, tag: &str) -> String {
    if tag == "clean" {
        format!("{stem}.safetensors")
    } else {
        format!("{stem}_{tag}.safetensors")
    }
}

impl WeightsFile<'_> {
    /// The chain this set was fitted for (see [`SetChain`]).
    pub fn chain(&self) -> Result<SetChain, WeightsError> {
        let file = &self.file;
        let tag = self.text("chain");
        if tag.is_empty() {
            return Ok(SetChain {
                file: file.clone(),
                chain: crate::InputChain::CLEAN,
            });
        }
        let num = |key: &str| -> Result<f64, WeightsError> {
            let v = self.text(key);
            v.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite() && *x >= 0.0)
                .ok_or_else(|| {
                    WeightsError(format!(
                        "{file}: metadata '{key}': expected a finite number >= 0, found {v:?}"
                    ))
                })
        };
        let target = match self.text("chain.target").as_str() {
            "" | "0" => false,
            "1" => true,
            other => {
                return Err(WeightsError(format!(
                    "{file}: metadata 'chain.target': expected 0 or 1, found {other:?}"
                )))
            }
        };
        let chain = crate::InputChain {
            noise_std: [num("chain.noise_heave")?, num("chain.noise_pitch")?],
            eq21: num("chain.input_filter")? == 1.0,
            omega_n: num("chain.omega_n")?,
            target_filtered: target,
        };
        if chain.tag() != tag {
            return Err(WeightsError(format!(
                "{file}: metadata 'chain' is {tag:?} but its noise/filter entries describe {:?}",
                chain.tag()
            )));
        }
        Ok(SetChain {
            file: file.clone(),
            chain,
        })
    }
}

/// The set of `sets` that `model` uses for the declared `chain`: the one with the same tag,
/// and (noisy sets) a declared noise within [`NOISE_FACTOR`] of the fitted one per channel and
/// (Eq. 21 sets) ωn within [`OMEGA_N_TOLERANCE`]. Otherwise the refusal, naming the contract
/// parameter and what the shipped sets accept.
pub fn select_set(
    model: &str,
    sets: &[SetChain],
    chain: &crate::InputChain,
) -> Result<usize, fmi2_export::ModelError> {
    let tags: Vec<&str> = sets.iter().map(|s| s.chain.tag()).collect();
    let Some(i) = tags.iter().position(|t| *t == chain.tag()) else {
        return Err(chain.refusal(model, &tags));
    };
    let fitted = &sets[i].chain;
    for (c, name, unit) in [(0, "noise_heave", "m"), (1, "noise_pitch", "rad")] {
        let (d, f) = (chain.noise_std[c], fitted.noise_std[c]);
        if f > 0.0 && !(d >= f / NOISE_FACTOR && d <= f * NOISE_FACTOR) {
            return Err(fmi2_export::ModelError::Error(format!(
                "{name}: {model}'s {} set ({}) was fitted for {f} {unit} and accepts {} .. {} {unit}, found {d} {unit}",
                chain.tag(),
                sets[i].file,
                f / NOISE_FACTOR,
                f * NOISE_FACTOR
            )));
        }
    }
    if chain.eq21 && (chain.omega_n - fitted.omega_n).abs() > OMEGA_N_TOLERANCE * fitted.omega_n {
        return Err(fmi2_export::ModelError::Error(format!(
            "omega_n: {model}'s {} set ({}) was fitted for the Eq. 21 filter at {} rad/s (±1 %), found {} rad/s",
            chain.tag(),
            sets[i].file,
            fitted.omega_n,
            chain.omega_n
        )));
    }
    Ok(i)
}

/// The resource directory of a network predictor `model`, whose default set is `file`.
pub fn resource_dir<'a>(
    ctx: &fmi2_export::InstantiateContext<'a>,
    model: &str,
    file: &str,
) -> Result<&'a Path, fmi2_export::ModelError> {
    ctx.resource_dir.ok_or_else(|| {
        fmi2_export::ModelError::Error(format!(
            "{model}: no resource directory given; {file} is needed"
        ))
    })
}

/// The sets beside the default one: each `<stem>_<tag>` of [`SET_TAGS`] present in `dir`, read
/// by `read_set`, whose metadata must name the chain its file name says.
pub fn optional_sets<N>(
    dir: &Path,
    stem: &str,
    read_set: impl Fn(&Path) -> Result<(SetChain, N), fmi2_export::ModelError>,
) -> Result<Vec<(SetChain, std::sync::Arc<N>)>, fmi2_export::ModelError> {
    let mut sets = Vec::new();
    for tag in SET_TAGS.iter().skip(1) {
        let f = dir.join(set_file(stem, tag));
        if !f.exists() {
            continue;
        }
        let (chain, net) = read_set(&f)?;
        if chain.chain.tag() != *tag {
            return Err(fmi2_export::ModelError::Error(format!(
                "{}: metadata 'chain' is {}, the file name says {tag}",
                f.display(),
                chain.chain.tag()
            )));
        }
        sets.push((chain, std::sync::Arc::new(net)));
    }
    Ok(sets)
}

/// The network of `sets` that `model` uses for the declared `chain` ([`select_set`]).
pub fn selected<N>(
    model: &str,
    sets: &[(SetChain, std::sync::Arc<N>)],
    chain: &crate::InputChain,
) -> Result<std::sync::Arc<N>, fmi2_export::ModelError> {
    let chains: Vec<SetChain> = sets.iter().map(|s| s.0.clone()).collect();
    let i = select_set(model, &chains, chain)?;
    sets.get(i)
        .map(|s| s.1.clone())
        .ok_or_else(|| fmi2_export::ModelError::Fatal(format!("{model}: weight set {i} missing")))
}

/// A network stored in weight files of one `format`: what the set loading, the chain selection
/// and the training checks below need of it.
pub trait TrainedNet: Sized {
    /// The `format` tag its files carry.
    const FORMAT: &'static str;
    /// What it is called in messages.
    const WHAT: &'static str;
    /// The network from a parsed file of [`Self::FORMAT`].
    fn from_weights(w: &WeightsFile) -> Result<Self, WeightsError>;
    /// Sample period it was trained at [s].
    fn trained_dt_s(&self) -> f64;
    /// Samples of the trajectory it predicts.
    fn trajectory_steps(&self) -> usize;

    /// Parse and validate; `file` names the source in messages.
    fn from_bytes(bytes: &[u8], file: &str) -> Result<Self, WeightsError> {
        Self::from_weights(&WeightsFile::parse(bytes, file, Self::FORMAT)?)
    }

    /// Read and validate a weights file.
    fn from_file(path: &Path) -> Result<Self, WeightsError> {
        let bytes = read(path)?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }
}

/// One weight set of `N` and the chain its metadata declares.
pub fn read_set<N: TrainedNet>(path: &Path) -> Result<(SetChain, N), fmi2_export::ModelError> {
    let err = |e: WeightsError| fmi2_export::ModelError::Error(e.to_string());
    let bytes = read(path).map_err(err)?;
    let w = WeightsFile::parse(&bytes, &path.display().to_string(), N::FORMAT).map_err(err)?;
    Ok((w.chain().map_err(err)?, N::from_weights(&w).map_err(err)?))
}

/// Every set `model` ships in its resource directory: `<stem>.safetensors` (required; clean
/// input) first, then the optional ones of [`optional_sets`]; with the first, the network in
/// use until the FMU is configured.
pub fn load_sets<N: TrainedNet>(
    ctx: &fmi2_export::InstantiateContext,
    model: &str,
    stem: &str,
) -> Result<WeightSets<N>, fmi2_export::ModelError> {
    let file = set_file(stem, SET_TAGS[0]);
    let dir = resource_dir(ctx, model, &file)?;
    let (chain, net) = read_set::<N>(&dir.join(&file))?;
    let net = std::sync::Arc::new(net);
    let mut sets = vec![(chain, net.clone())];
    sets.extend(optional_sets(dir, stem, read_set::<N>)?);
    Ok((net, sets))
}

/// A network predictor's default network and all its sets with their chains.
pub type WeightSets<N> = (std::sync::Arc<N>, Vec<(SetChain, std::sync::Arc<N>)>);

/// The set of `sets` for the declared chain, refused unless it was trained at the configured
/// sample period for at least the configured horizon.
pub fn configured<N: TrainedNet, X>(
    model: &str,
    sets: &[(SetChain, std::sync::Arc<N>)],
    cfg: &crate::Config<X>,
) -> Result<std::sync::Arc<N>, fmi2_export::ModelError> {
    let net = selected(model, sets, &cfg.chain)?;
    check_trained_for(
        N::WHAT,
        net.trained_dt_s(),
        net.trajectory_steps(),
        cfg.sample_period_s,
        cfg.horizon_s,
    )?;
    Ok(net)
}

/// A network (`what`, for messages) trained at `dt_s` with a trajectory of `steps` samples
/// serves only that sample period, and horizons up to `steps · dt_s`.
pub fn check_trained_for(
    what: &str,
    dt_s: f64,
    steps: usize,
    sample_period_s: f64,
    horizon_s: f64,
) -> Result<(), fmi2_export::ModelError> {
    if (sample_period_s - dt_s).abs() > 1e-9 {
        return Err(fmi2_export::ModelError::Error(format!(
            "sample_period: the {what} was trained at {dt_s} s, found {sample_period_s} s"
        )));
    }
    let max_h = steps as f64 * dt_s;
    if horizon_s > max_h + 1e-9 {
        return Err(fmi2_export::ModelError::Error(format!(
            "horizon: the {what} predicts at most {max_h} s, found {horizon_s} s"
        )));
    }
    Ok(())
}
