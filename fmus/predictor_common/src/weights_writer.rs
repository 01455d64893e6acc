//! Writing a predictor's safetensors weights file: named tensors and `__metadata__` strings,
//! every tensor stored as F32 or as F16 (rounded to nearest, ties to even, via the `half`
//! crate). The reader, with its checks, is [`crate::weights`]; the training tool and the FMUs'
//! tests write through here.

use crate::weights::WeightsError;
use safetensors::tensor::TensorView;
use safetensors::Dtype;
use std::collections::HashMap;

/// (name, shape, data) of one tensor.
pub type NamedTensor = (String, Vec<usize>, Vec<f32>);

/// The one LSTM layer (2 inputs, `hidden` units) under PyTorch's names, as
/// [`crate::weights::WeightsFile::lstm_layer`] reads it back.
pub fn lstm_layer_tensors(
    hidden: usize,
    [w_ih, w_hh, b_ih, b_hh]: [&[f32]; 4],
) -> Vec<NamedTensor> {
    let h4 = 4 * hidden;
    vec![
        ("lstm.weight_ih_l0".into(), vec![h4, 2], w_ih.to_vec()),
        ("lstm.weight_hh_l0".into(), vec![h4, hidden], w_hh.to_vec()),
        ("lstm.bias_ih_l0".into(), vec![h4], b_ih.to_vec()),
        ("lstm.bias_hh_l0".into(), vec![h4], b_hh.to_vec()),
    ]
}

/// Serialise tensors and metadata to safetensors bytes, storing every tensor as `dtype`
/// (`Dtype::F32`, or `Dtype::F16` rounded to nearest even); another dtype is an error naming
/// the tensor.
pub fn serialize(
    tensors: &[NamedTensor],
    metadata: &HashMap<String, String>,
    dtype: Dtype,
) -> Result<Vec<u8>, WeightsError> {
    let bytes: Vec<(String, Vec<usize>, Vec<u8>)> = tensors
        .iter()
        .map(|(n, s, d)| Ok((n.clone(), s.clone(), raw_bytes(n, d, dtype)?)))
        .collect::<Result<_, WeightsError>>()?;
    let views: Vec<(String, TensorView<'_>)> = bytes
        .iter()
        .map(|(n, s, d)| {
            TensorView::new(dtype, s.clone(), d)
                .map(|v| (n.clone(), v))
                .map_err(|e| WeightsError(format!("tensor '{n}': {e}")))
        })
        .collect::<Result<_, _>>()?;
    let bytes = safetensors::serialize(views, Some(metadata.clone()))
        .map_err(|e| WeightsError(format!("serialise: {e}")))?;
    sorted_header(&bytes)
}

/// `bytes` with the JSON header's keys in sorted order (safetensors writes the metadata in a
/// hash map's order, which differs from run to run), padded with spaces to 8 bytes as the
/// format asks: the same tensors and metadata give the same file. Tensor offsets are relative to
/// the data section, which is unchanged.
fn sorted_header(bytes: &[u8]) -> Result<Vec<u8>, WeightsError> {
    let bad = || WeightsError("serialise: header out of bounds".into());
    let len_bytes: [u8; 8] = bytes
        .get(..8)
        .and_then(|b| b.try_into().ok())
        .ok_or_else(bad)?;
    let n = usize::try_from(u64::from_le_bytes(len_bytes)).map_err(|_| bad())?;
    let (header, data) = (
        bytes.get(8..8 + n).ok_or_else(bad)?,
        bytes.get(8 + n..).ok_or_else(bad)?,
    );
    let value: serde_json::Value = serde_json::from_slice(header)
        .map_err(|e| WeightsError(format!("serialise: header: {e}")))?;
    let mut sorted =
        serde_json::to_vec(&value).map_err(|e| WeightsError(format!("serialise: header: {e}")))?;
    while sorted.len() % 8 != 0 {
        sorted.push(b' ');
    }
    let mut out = Vec::with_capacity(8 + sorted.len() + data.len());
    out.extend_from_slice(&(sorted.len() as u64).to_le_bytes());
    out.extend_from_slice(&sorted);
    out.extend_from_slice(data);
    Ok(out)
}

/// The little-endian bytes of tensor `name`'s values as `dtype`.
fn raw_bytes(name: &str, d: &[f32], dtype: Dtype) -> Result<Vec<u8>, WeightsError> {
    match dtype {
        Dtype::F32 => Ok(d.iter().flat_map(|v| v.to_le_bytes()).collect()),
        Dtype::F16 => Ok(d
            .iter()
            .flat_map(|v| f32_to_f16(*v).to_le_bytes())
            .collect()),
        other => Err(WeightsError(format!(
            "tensor '{name}': cannot store as {other:?} (F16 or F32)"
        ))),
    }
}

/// IEEE 754 binary16 bits to f32 (exact: every f16 value is an f32 value); the `half` crate.
pub fn f16_to_f32(bits: u16) -> f32 {
    half::f16::from_bits(bits).to_f32()
}

/// f32 to IEEE 754 binary16 bits, rounded to nearest, ties to even (overflow to infinity);
/// the `half` crate.
pub fn f32_to_f16(x: f32) -> u16 {
    half::f16::from_f32(x).to_bits()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f16_round_trip_and_rounding() {
        // Every f16 bit pattern (but NaNs) survives f16 -> f32 -> f16.
        for bits in 0..=u16::MAX {
            let x = f16_to_f32(bits);
            if !x.is_nan() {
                assert_eq!(f32_to_f16(x), bits, "bits {bits:#06x} -> {x}");
            }
        }
        assert_eq!(f16_to_f32(0x3c00), 1.0);
        assert_eq!(f16_to_f32(0xc000), -2.0);
        assert_eq!(f16_to_f32(0x0001), f32::powi(2.0, -24));
        assert_eq!(f16_to_f32(0x7bff), 65504.0);
        // Ties to even: 1 + 2^-11 lies halfway between 1 and 1 + 2^-10.
        assert_eq!(f32_to_f16(1.0 + f32::powi(2.0, -11)), 0x3c00);
        assert_eq!(f32_to_f16(1.0 + 3.0 * f32::powi(2.0, -11)), 0x3c02);
        assert_eq!(f32_to_f16(1e6), 0x7c00);
        assert_eq!(f32_to_f16(1e-9), 0);
        // Relative error of rounding <= 2^-11 for normal values.
        for x in [0.1f32, -0.337, 2.71, 1234.5, 7.0e-5] {
            let y = f16_to_f32(f32_to_f16(x));
            assert!(((y - x) / x).abs() <= f32::powi(2.0, -11), "{x} -> {y}");
        }
    }

    /// The same tensors and metadata give the same bytes, whatever order the metadata map
    /// iterates in.
    #[test]
    fn same_tensors_and_metadata_give_the_same_bytes() {
        let entries: Vec<(String, String)> = (0..24)
            .map(|i| (format!("key{i}"), format!("value {i}")))
            .chain([("format".to_string(), "t/1".to_string())])
            .collect();
        let forward: HashMap<String, String> = entries.iter().cloned().collect();
        let backward: HashMap<String, String> = entries.iter().rev().cloned().collect();
        let t: Vec<NamedTensor> = vec![
            ("b".into(), vec![2], vec![1.5, -2.0]),
            ("a".into(), vec![1], vec![0.25]),
        ];
        let x = serialize(&t, &forward, Dtype::F32).unwrap();
        let y = serialize(&t, &backward, Dtype::F32).unwrap();
        assert_eq!(x, y);
        let w = crate::weights::WeightsFile::parse(&x, "mem", "t/1").unwrap();
        assert_eq!(w.text("key7"), "value 7");
        assert_eq!(w.tensor("b", &[2]).unwrap(), vec![1.5, -2.0]);
        let header_len = u64::from_le_bytes(x[..8].try_into().unwrap());
        assert_eq!(header_len % 8, 0);
    }

    #[test]
    fn written_tensors_read_back_and_other_dtypes_are_refused() {
        let meta: HashMap<String, String> = [("format".to_string(), "t/1".to_string())].into();
        let t: Vec<NamedTensor> = vec![("a".into(), vec![2], vec![1.5, -2.0])];
        for dtype in [Dtype::F32, Dtype::F16] {
            let bytes = serialize(&t, &meta, dtype).unwrap();
            let w = crate::weights::WeightsFile::parse(&bytes, "mem", "t/1").unwrap();
            assert_eq!(w.tensor("a", &[2]).unwrap(), vec![1.5, -2.0]);
        }
        let e = serialize(&t, &meta, Dtype::BF16).unwrap_err().0;
        assert!(e.contains("'a'") && e.contains("BF16"), "{e}");
    }
}
