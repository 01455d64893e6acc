//! Reading input files that someone else wrote: only regular files (a FIFO, a device such as
//! `/dev/zero` or a directory is refused before it is opened, so nothing blocks or grows
//! without end), and at most a given number of bytes.

pub use modeldesc::resource::{read_bytes, read_text};

/// Most bytes of a system file (`.ssd`, `.ssv`, `OspSystemStructure.xml`), a
/// `modelDescription.xml` or a sweep file.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;
/// Most bytes of a checkpoint file.
pub const MAX_CHECKPOINT_BYTES: u64 = 256 << 20;
