//! The envelope of a checkpoint file: magic, format version, body length and a SHA-256 of
//! all of it, around the postcard body that [`crate::execution`] writes. A checkpoint with
//! any byte changed, truncated or extended is refused before its body is decoded.

/// First bytes of a checkpoint file.
pub const MAGIC: &[u8; 8] = b"SAHCCKPT";
/// Version of the envelope and the body layout.
pub const FORMAT: u32 = 2;
const HEAD: usize = 8 + 4 + 8;
const SUM: usize = 32;

fn sha256(head: &[u8], body: &[u8]) -> [u8; 32] {
    use sha2::Digest;
    let mut h = sha2::Sha256::new();
    h.update(head);
    h.update(body);
    h.finalize().into()
}

/// Wrap `body`: magic, format (u32 LE), body length (u64 LE), SHA-256, body.
pub fn seal(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEAD + SUM + body.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    let sum = sha256(&out, body);
    out.extend_from_slice(&sum);
    out.extend_from_slice(body);
    out
}

/// The body of a sealed checkpoint; a message saying what is wrong otherwise.
pub fn open(bytes: &[u8]) -> Result<&[u8], String> {
    if bytes.len() < HEAD + SUM {
        return Err(format!(
            "not a checkpoint file: {} bytes, shorter than the {} of its header",
            bytes.len(),
            HEAD + SUM
        ));
    }
    if &bytes[..8] != MAGIC {
        return Err("not a checkpoint file of sahc-master (bad magic)".into());
    }
    let mut f = [0u8; 4];
    f.copy_from_slice(&bytes[8..12]);
    let format = u32::from_le_bytes(f);
    if format != FORMAT {
        return Err(format!("checkpoint format {format}, expected {FORMAT}"));
    }
    let mut l = [0u8; 8];
    l.copy_from_slice(&bytes[12..20]);
    let len = u64::from_le_bytes(l);
    let body = &bytes[HEAD + SUM..];
    if body.len() as u64 != len {
        return Err(format!(
            "checkpoint body of {} bytes, the header says {len} (truncated or extended)",
            body.len()
        ));
    }
    if sha256(&bytes[..HEAD], body) != bytes[HEAD..HEAD + SUM] {
        return Err("checkpoint is damaged: checksum (SHA-256) mismatch".into());
    }
    Ok(body)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_single_byte_flip_of_a_sealed_body_is_refused() {
        let sealed = seal(b"a checkpoint body of some length");
        assert_eq!(open(&sealed).unwrap(), b"a checkpoint body of some length");
        for i in 0..sealed.len() {
            for bit in 0..8 {
                let mut b = sealed.clone();
                b[i] ^= 1 << bit;
                assert!(open(&b).is_err(), "byte {i} bit {bit} accepted");
            }
        }
        assert!(open(&sealed[..sealed.len() - 1]).is_err());
        let mut longer = sealed.clone();
        longer.push(0);
        assert!(open(&longer).is_err());
    }
}
