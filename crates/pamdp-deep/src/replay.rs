//! The replay memory of the deep agents (`docs/deep.md` §2.1) and its file format.
//!
//! A ring buffer of capacity C over transitions `(s, u, r, s', terminal)`, all float32 (the
//! reference's `Memory`): `s` and `s'` have the state dimension S, the action row `u` has a
//! width fixed per agent (P-DQN family: `[k, x₁ … x_P]`, 1 + P; PA-DDPG: `[scores, x]`, A + P),
//! `terminal` is stored as 0.0 or 1.0. When full, a push overwrites the oldest entry.
//!
//! Indices are the reference's ring indices: 0 is the oldest entry still held, `len − 1` the
//! newest. Sampling draws `batch_size` indices uniformly over `0..len`, with replacement, one
//! [`Draws::index`] draw per row in row order.
//!
//! # File format (version 1)
//!
//! Everything little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `PAMDPRPL` |
//! | 4 | format version (`u32`, 1) |
//! | 5 × 8 | state dim S, action width W, capacity C, fill `len`, write position (`u64` each) |
//! | 8 | FNV-1a 64 of all bytes above |
//! | payload | the `len` filled slots in storage order: states `len·S`, actions `len·W`, rewards `len`, next states `len·S`, terminals `len` (`f32` each) |
//! | 8 | FNV-1a 64 of the payload |
//!
//! The header has its own checksum so that a damaged header is reported before anything is
//! allocated from it. Slots are stored as they lie in the ring (the write position says where
//! the oldest is), so writing a loaded memory gives the same bytes again.

use std::fmt;
use std::io::{self, Read, Write};

use thiserror::Error;

use crate::explore::Draws;

/// The file format's magic bytes.
pub const REPLAY_MAGIC: [u8; 8] = *b"PAMDPRPL";
/// The file format version this code writes and reads.
pub const REPLAY_FORMAT_VERSION: u32 = 1;
/// The most numbers (f32) a replay memory file may describe: capacity × (2·state dim + action
/// width + 2), 2³⁰ (4 GiB). The largest memory a preset allows with the references' small
/// observations stays well below it.
pub const MAX_FILE_NUMBERS: usize = 1 << 30;

/// A replay memory or batch used with inputs that do not fit it.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum ReplayError {
    /// A memory of capacity 0.
    #[error("a replay memory needs a capacity of at least 1")]
    ZeroCapacity,
    /// The storage would not fit in the address space.
    #[error("a replay memory of {capacity} transitions of {width} values is too large")]
    TooLarge {
        /// The capacity asked for.
        capacity: usize,
        /// The widest row.
        width: usize,
    },
    /// A slice of the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// What was measured.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// Sampling from a memory that holds nothing.
    #[error("cannot sample from an empty replay memory")]
    Empty,
    /// More rows asked for than the batch has room for.
    #[error("a batch of {requested} rows does not fit a batch buffer of {capacity} rows")]
    BatchTooLarge {
        /// The rows asked for.
        requested: usize,
        /// The batch buffer's rows.
        capacity: usize,
    },
    /// The batch buffer was made for other dimensions.
    #[error("the batch has state dim {batch_state} and action width {batch_action}, the memory {state} and {action}")]
    BatchShape {
        /// The batch's state dimension.
        batch_state: usize,
        /// The batch's action width.
        batch_action: usize,
        /// The memory's state dimension.
        state: usize,
        /// The memory's action width.
        action: usize,
    },
    /// An index beyond the filled part.
    #[error("replay index {index} is out of range: the memory holds {len} transitions")]
    IndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of transitions held.
        len: usize,
    },
}

/// A replay file that cannot be read.
#[derive(Debug, Error)]
pub enum ReplayFileError {
    /// Reading or writing failed (other than the file ending early).
    #[error("replay file I/O failed: {0}")]
    Io(#[from] io::Error),
    /// The file ends inside `section`.
    #[error("the replay file is truncated: it ends inside the {section}")]
    Truncated {
        /// The part being read (`magic`, `version`, `header`, `header checksum`, `states`, …).
        section: &'static str,
    },
    /// The file does not start with [`REPLAY_MAGIC`].
    #[error("not a replay file: the magic bytes are {found:?}, expected {REPLAY_MAGIC:?}")]
    BadMagic {
        /// The first 8 bytes found.
        found: [u8; 8],
    },
    /// A format version this code cannot read.
    #[error("replay file format version {found} is not supported (this build reads version {supported})")]
    UnsupportedVersion {
        /// The version in the file.
        found: u32,
        /// The version this code reads.
        supported: u32,
    },
    /// The header's checksum does not match: the header is damaged.
    #[error("the replay file's header is corrupted: checksum {stored:#018x} stored, {computed:#018x} computed")]
    HeaderChecksum {
        /// The checksum in the file.
        stored: u64,
        /// The checksum of the header read.
        computed: u64,
    },
    /// The header's values are inconsistent.
    #[error("the replay file's header is invalid: {reason}")]
    BadHeader {
        /// What is wrong.
        reason: String,
    },
    /// The payload's checksum does not match: the data is damaged.
    #[error("the replay file's data is corrupted: checksum {stored:#018x} stored, {computed:#018x} computed")]
    PayloadChecksum {
        /// The checksum in the file.
        stored: u64,
        /// The checksum of the data read.
        computed: u64,
    },
}

/// FNV-1a, 64 bits.
#[derive(Debug, Clone, Copy)]
struct Fnv1a(u64);

impl Fnv1a {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 ^ u64::from(b)).wrapping_mul(Self::PRIME);
        }
    }
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), ReplayError> {
    if expected == got { Ok(()) } else { Err(ReplayError::LengthMismatch { what, expected, got }) }
}

/// One stored transition, borrowed from a [`ReplayMemory`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition<'a> {
    /// The state s.
    pub state: &'a [f32],
    /// The action row u.
    pub action: &'a [f32],
    /// The reward r (as stored: Goal's scripts store reward/50).
    pub reward: f32,
    /// The next state s'.
    pub next_state: &'a [f32],
    /// Whether s' ended the episode (stored as 1.0).
    pub terminal: bool,
}

/// A ring buffer of transitions (see the [module documentation](self)).
///
/// Two memories are equal when they have the same dimensions, capacity, fill and write position
/// and the same filled slots (stale slots after [`clear`](Self::clear) do not count).
#[derive(Clone)]
pub struct ReplayMemory {
    capacity: usize,
    state_dim: usize,
    action_width: usize,
    len: usize,
    /// The storage slot the next push writes (the oldest entry once full).
    next: usize,
    states: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    next_states: Vec<f32>,
    terminals: Vec<f32>,
}

impl fmt::Debug for ReplayMemory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ReplayMemory")
            .field("capacity", &self.capacity)
            .field("state_dim", &self.state_dim)
            .field("action_width", &self.action_width)
            .field("len", &self.len)
            .field("write_position", &self.next)
            .finish_non_exhaustive()
    }
}

impl PartialEq for ReplayMemory {
    fn eq(&self, other: &Self) -> bool {
        let same_shape = (self.capacity, self.state_dim, self.action_width, self.len, self.next)
            == (other.capacity, other.state_dim, other.action_width, other.len, other.next);
        same_shape
            && self
                .sections()
                .iter()
                .zip(other.sections())
                .all(|((a, w), (b, _))| a[..self.len * w] == b[..self.len * w])
    }
}

impl ReplayMemory {
    /// An empty memory of `capacity` transitions with states of `state_dim` values and action
    /// rows of `action_width` values. All storage is allocated here.
    ///
    /// # Errors
    /// [`ReplayError::ZeroCapacity`], or [`ReplayError::TooLarge`] if the storage size overflows.
    pub fn new(capacity: usize, state_dim: usize, action_width: usize) -> Result<Self, ReplayError> {
        if capacity == 0 {
            return Err(ReplayError::ZeroCapacity);
        }
        let width = state_dim.max(action_width).max(1);
        if capacity.checked_mul(width).and_then(|n| n.checked_mul(4)).is_none() {
            return Err(ReplayError::TooLarge { capacity, width });
        }
        Ok(Self {
            capacity,
            state_dim,
            action_width,
            len: 0,
            next: 0,
            states: vec![0.0; capacity * state_dim],
            actions: vec![0.0; capacity * action_width],
            rewards: vec![0.0; capacity],
            next_states: vec![0.0; capacity * state_dim],
            terminals: vec![0.0; capacity],
        })
    }

    /// The capacity C.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The state dimension S.
    pub fn state_dim(&self) -> usize {
        self.state_dim
    }

    /// The action row width.
    pub fn action_width(&self) -> usize {
        self.action_width
    }

    /// The number of transitions held (at most C).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the memory holds nothing.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Forgets every transition (the storage is kept).
    pub fn clear(&mut self) {
        self.len = 0;
        self.next = 0;
    }

    /// Appends a transition, overwriting the oldest when full. Allocates nothing.
    ///
    /// # Errors
    /// [`ReplayError::LengthMismatch`] if a slice has the wrong length (nothing is stored).
    pub fn push(
        &mut self,
        state: &[f32],
        action: &[f32],
        reward: f32,
        next_state: &[f32],
        terminal: bool,
    ) -> Result<(), ReplayError> {
        check_len("state", self.state_dim, state.len())?;
        check_len("action row", self.action_width, action.len())?;
        check_len("next state", self.state_dim, next_state.len())?;
        let (s, w, slot) = (self.state_dim, self.action_width, self.next);
        self.states[slot * s..(slot + 1) * s].copy_from_slice(state);
        self.actions[slot * w..(slot + 1) * w].copy_from_slice(action);
        self.rewards[slot] = reward;
        self.next_states[slot * s..(slot + 1) * s].copy_from_slice(next_state);
        self.terminals[slot] = if terminal { 1.0 } else { 0.0 };
        self.next = (slot + 1) % self.capacity;
        self.len = (self.len + 1).min(self.capacity);
        Ok(())
    }

    /// The storage slot of ring index `i` (0 = oldest).
    #[inline]
    fn slot(&self, i: usize) -> usize {
        let start = if self.len < self.capacity { 0 } else { self.next };
        (start + i) % self.capacity
    }

    /// The transition at ring index `i` (0 = oldest), if held.
    pub fn get(&self, i: usize) -> Option<Transition<'_>> {
        if i >= self.len {
            return None;
        }
        let (slot, s, w) = (self.slot(i), self.state_dim, self.action_width);
        Some(Transition {
            state: &self.states[slot * s..(slot + 1) * s],
            action: &self.actions[slot * w..(slot + 1) * w],
            reward: self.rewards[slot],
            next_state: &self.next_states[slot * s..(slot + 1) * s],
            terminal: self.terminals[slot] != 0.0,
        })
    }

    fn check_batch(&self, rows: usize, out: &Batch) -> Result<(), ReplayError> {
        if out.state_dim != self.state_dim || out.action_width != self.action_width {
            return Err(ReplayError::BatchShape {
                batch_state: out.state_dim,
                batch_action: out.action_width,
                state: self.state_dim,
                action: self.action_width,
            });
        }
        if rows > out.capacity {
            return Err(ReplayError::BatchTooLarge { requested: rows, capacity: out.capacity });
        }
        Ok(())
    }

    fn copy_row(&self, row: usize, i: usize, out: &mut Batch) {
        let (slot, s, w) = (self.slot(i), self.state_dim, self.action_width);
        out.indices[row] = i;
        out.states[row * s..(row + 1) * s].copy_from_slice(&self.states[slot * s..(slot + 1) * s]);
        out.actions[row * w..(row + 1) * w].copy_from_slice(&self.actions[slot * w..(slot + 1) * w]);
        out.rewards[row] = self.rewards[slot];
        out.next_states[row * s..(row + 1) * s].copy_from_slice(&self.next_states[slot * s..(slot + 1) * s]);
        out.terminals[row] = self.terminals[slot];
    }

    /// Draws `batch_size` ring indices uniformly over `0..len` with replacement (one
    /// [`Draws::index`] per row, in row order) and gathers them into `out`. Allocates nothing.
    ///
    /// # Errors
    /// [`ReplayError::Empty`], [`ReplayError::BatchShape`] or [`ReplayError::BatchTooLarge`];
    /// nothing is drawn then.
    pub fn sample(
        &self,
        batch_size: usize,
        draws: &mut (impl Draws + ?Sized),
        out: &mut Batch,
    ) -> Result<(), ReplayError> {
        if self.len == 0 {
            return Err(ReplayError::Empty);
        }
        self.check_batch(batch_size, out)?;
        for row in 0..batch_size {
            let i = draws.index(self.len);
            self.copy_row(row, i, out);
        }
        out.len = batch_size;
        Ok(())
    }

    /// Gathers the transitions at the ring indices `indices` (0 = oldest) into `out`, e.g. the
    /// indices a reference recording sampled. Allocates nothing.
    ///
    /// # Errors
    /// [`ReplayError::IndexOutOfRange`], [`ReplayError::BatchShape`] or
    /// [`ReplayError::BatchTooLarge`]; `out` is unchanged then.
    pub fn gather(&self, indices: &[usize], out: &mut Batch) -> Result<(), ReplayError> {
        self.check_batch(indices.len(), out)?;
        if let Some(&index) = indices.iter().find(|&&i| i >= self.len) {
            return Err(ReplayError::IndexOutOfRange { index, len: self.len });
        }
        for (row, &i) in indices.iter().enumerate() {
            self.copy_row(row, i, out);
        }
        out.len = indices.len();
        Ok(())
    }

    /// Writes the whole memory in the [file format](self#file-format-version-1).
    ///
    /// # Errors
    /// [`ReplayFileError::Io`] if writing fails.
    pub fn write_to(&self, w: &mut impl Write) -> Result<(), ReplayFileError> {
        let mut header = Vec::with_capacity(HEADER_BYTES);
        header.extend_from_slice(&REPLAY_MAGIC);
        header.extend_from_slice(&REPLAY_FORMAT_VERSION.to_le_bytes());
        for v in [self.state_dim, self.action_width, self.capacity, self.len, self.next] {
            header.extend_from_slice(&(v as u64).to_le_bytes());
        }
        let mut hash = Fnv1a::new();
        hash.update(&header);
        w.write_all(&header)?;
        w.write_all(&hash.0.to_le_bytes())?;

        let mut hash = Fnv1a::new();
        for (data, width) in self.sections() {
            write_f32s(w, &data[..self.len * width], &mut hash)?;
        }
        w.write_all(&hash.0.to_le_bytes())?;
        Ok(())
    }

    /// The five storage arrays in file order, with their values per slot.
    fn sections(&self) -> [(&[f32], usize); 5] {
        [
            (&self.states, self.state_dim),
            (&self.actions, self.action_width),
            (&self.rewards, 1),
            (&self.next_states, self.state_dim),
            (&self.terminals, 1),
        ]
    }

    /// Reads a memory written by [`write_to`](Self::write_to); the result equals the memory
    /// that was written (unfilled slots are zero).
    ///
    /// # Errors
    /// [`ReplayFileError::Truncated`] naming the section the file ends in,
    /// [`ReplayFileError::BadMagic`], [`ReplayFileError::UnsupportedVersion`],
    /// [`ReplayFileError::HeaderChecksum`], [`ReplayFileError::BadHeader`],
    /// [`ReplayFileError::PayloadChecksum`] or [`ReplayFileError::Io`]. A header describing more
    /// than [`MAX_FILE_NUMBERS`] stored numbers is refused (`BadHeader`) before anything is
    /// allocated.
    pub fn read_from(r: &mut impl Read) -> Result<Self, ReplayFileError> {
        let mut header = [0u8; HEADER_BYTES];
        read_exact(r, &mut header[..8], "magic")?;
        let magic: [u8; 8] = header[..8].try_into().expect("8 bytes");
        if magic != REPLAY_MAGIC {
            return Err(ReplayFileError::BadMagic { found: magic });
        }
        read_exact(r, &mut header[8..12], "version")?;
        let version = u32::from_le_bytes(header[8..12].try_into().expect("4 bytes"));
        if version != REPLAY_FORMAT_VERSION {
            return Err(ReplayFileError::UnsupportedVersion { found: version, supported: REPLAY_FORMAT_VERSION });
        }
        read_exact(r, &mut header[12..], "header")?;
        let mut stored = [0u8; 8];
        read_exact(r, &mut stored, "header checksum")?;
        let mut hash = Fnv1a::new();
        hash.update(&header);
        let stored = u64::from_le_bytes(stored);
        if stored != hash.0 {
            return Err(ReplayFileError::HeaderChecksum { stored, computed: hash.0 });
        }
        let field = |i: usize| u64::from_le_bytes(header[12 + 8 * i..20 + 8 * i].try_into().expect("8 bytes"));
        let [state_dim, action_width, capacity, len, next] = std::array::from_fn(field);
        let bad = |reason: String| ReplayFileError::BadHeader { reason };
        let size =
            |v: u64, what: &str| usize::try_from(v).map_err(|_| bad(format!("{what} {v} does not fit in memory")));
        let (state_dim, action_width) = (size(state_dim, "state dim")?, size(action_width, "action width")?);
        let (capacity, len, next) = (size(capacity, "capacity")?, size(len, "fill")?, size(next, "write position")?);
        if capacity == 0 {
            return Err(bad("capacity 0".into()));
        }
        if len > capacity {
            return Err(bad(format!("fill {len} exceeds capacity {capacity}")));
        }
        if next >= capacity || (len < capacity && next != len) {
            return Err(bad(format!("write position {next} is impossible with fill {len} and capacity {capacity}")));
        }
        let numbers = state_dim
            .checked_mul(2)
            .and_then(|n| n.checked_add(action_width)?.checked_add(2)?.checked_mul(capacity))
            .filter(|&n| n <= MAX_FILE_NUMBERS);
        if numbers.is_none() {
            return Err(bad(format!(
                "capacity {capacity} with state dim {state_dim} and action width {action_width} would hold more than \
                 {MAX_FILE_NUMBERS} numbers"
            )));
        }
        let mut memory = Self::new(capacity, state_dim, action_width).map_err(|e| bad(e.to_string()))?;
        memory.len = len;
        memory.next = next;
        let mut hash = Fnv1a::new();
        let (s, w) = (state_dim, action_width);
        read_f32s(r, &mut memory.states[..len * s], &mut hash, "states")?;
        read_f32s(r, &mut memory.actions[..len * w], &mut hash, "actions")?;
        read_f32s(r, &mut memory.rewards[..len], &mut hash, "rewards")?;
        read_f32s(r, &mut memory.next_states[..len * s], &mut hash, "next states")?;
        read_f32s(r, &mut memory.terminals[..len], &mut hash, "terminals")?;
        let mut stored = [0u8; 8];
        read_exact(r, &mut stored, "payload checksum")?;
        let stored = u64::from_le_bytes(stored);
        if stored != hash.0 {
            return Err(ReplayFileError::PayloadChecksum { stored, computed: hash.0 });
        }
        Ok(memory)
    }
}

/// Magic, version and the five `u64` header fields.
const HEADER_BYTES: usize = 8 + 4 + 5 * 8;
/// Values converted per chunk when reading or writing.
const CHUNK: usize = 1024;

fn read_exact(r: &mut impl Read, buf: &mut [u8], section: &'static str) -> Result<(), ReplayFileError> {
    r.read_exact(buf).map_err(|e| match e.kind() {
        io::ErrorKind::UnexpectedEof => ReplayFileError::Truncated { section },
        _ => ReplayFileError::Io(e),
    })
}

fn write_f32s(w: &mut impl Write, data: &[f32], hash: &mut Fnv1a) -> Result<(), ReplayFileError> {
    let mut buf = [0u8; 4 * CHUNK];
    for chunk in data.chunks(CHUNK) {
        let bytes = &mut buf[..4 * chunk.len()];
        for (b, v) in bytes.chunks_exact_mut(4).zip(chunk) {
            b.copy_from_slice(&v.to_le_bytes());
        }
        hash.update(bytes);
        w.write_all(bytes)?;
    }
    Ok(())
}

fn read_f32s(
    r: &mut impl Read,
    data: &mut [f32],
    hash: &mut Fnv1a,
    section: &'static str,
) -> Result<(), ReplayFileError> {
    let mut buf = [0u8; 4 * CHUNK];
    for chunk in data.chunks_mut(CHUNK) {
        let bytes = &mut buf[..4 * chunk.len()];
        read_exact(r, bytes, section)?;
        hash.update(bytes);
        for (v, b) in chunk.iter_mut().zip(bytes.chunks_exact(4)) {
            *v = f32::from_le_bytes(b.try_into().expect("4 bytes"));
        }
    }
    Ok(())
}

/// A minibatch, row-major, with preallocated buffers for up to `capacity` rows.
///
/// The accessors return the first [`len`](Self::len) rows: `states()` and `next_states()` are
/// `[len, S]`, `actions()` is `[len, W]`, `rewards()` and `terminals()` (0.0/1.0) are `[len]`,
/// and `indices()` are the ring indices the rows came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Batch {
    capacity: usize,
    state_dim: usize,
    action_width: usize,
    len: usize,
    states: Vec<f32>,
    actions: Vec<f32>,
    rewards: Vec<f32>,
    next_states: Vec<f32>,
    terminals: Vec<f32>,
    indices: Vec<usize>,
}

impl Batch {
    /// An empty batch with room for `capacity` rows of the given dimensions.
    pub fn new(capacity: usize, state_dim: usize, action_width: usize) -> Self {
        Self {
            capacity,
            state_dim,
            action_width,
            len: 0,
            states: vec![0.0; capacity * state_dim],
            actions: vec![0.0; capacity * action_width],
            rewards: vec![0.0; capacity],
            next_states: vec![0.0; capacity * state_dim],
            terminals: vec![0.0; capacity],
            indices: vec![0; capacity],
        }
    }

    /// An empty batch with room for `capacity` rows of `memory`'s dimensions.
    pub fn for_memory(memory: &ReplayMemory, capacity: usize) -> Self {
        Self::new(capacity, memory.state_dim, memory.action_width)
    }

    /// The rows filled by the last [`ReplayMemory::sample`] or [`ReplayMemory::gather`].
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no rows are filled.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The most rows the batch can hold.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The states, `[len, S]`.
    pub fn states(&self) -> &[f32] {
        &self.states[..self.len * self.state_dim]
    }

    /// The action rows, `[len, W]`.
    pub fn actions(&self) -> &[f32] {
        &self.actions[..self.len * self.action_width]
    }

    /// The rewards, `[len]`.
    pub fn rewards(&self) -> &[f32] {
        &self.rewards[..self.len]
    }

    /// The next states, `[len, S]`.
    pub fn next_states(&self) -> &[f32] {
        &self.next_states[..self.len * self.state_dim]
    }

    /// The terminal flags as 0.0/1.0, `[len]`.
    pub fn terminals(&self) -> &[f32] {
        &self.terminals[..self.len]
    }

    /// The ring indices of the rows, `[len]`.
    pub fn indices(&self) -> &[usize] {
        &self.indices[..self.len]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pamdp_core::seed::rng_from_seed;

    /// Draws that return given indices in turn (and fail on anything else).
    struct Indices(std::vec::IntoIter<usize>);

    impl Draws for Indices {
        fn uniform(&mut self) -> f64 {
            unreachable!("replay sampling draws indices only")
        }
        fn index(&mut self, n: usize) -> usize {
            let i = self.0.next().expect("an index left");
            assert!(i < n);
            i
        }
        fn normal(&mut self) -> f64 {
            unreachable!("replay sampling draws indices only")
        }
    }

    /// Transition `t` of a test stream: S = 2, W = 3, values derived from `t`.
    fn push_nth(m: &mut ReplayMemory, t: usize) {
        let x = t as f32;
        m.push(&[x, x + 0.5], &[x, -x, 0.25 * x], 10.0 + x, &[x + 1.0, x + 1.5], t % 3 == 2).unwrap();
    }

    fn filled(capacity: usize, pushes: usize) -> ReplayMemory {
        let mut m = ReplayMemory::new(capacity, 2, 3).unwrap();
        for t in 0..pushes {
            push_nth(&mut m, t);
        }
        m
    }

    fn bytes(m: &ReplayMemory) -> Vec<u8> {
        let mut out = Vec::new();
        m.write_to(&mut out).unwrap();
        out
    }

    /// Rewrites the header checksum after a deliberate header edit.
    fn reseal_header(file: &mut [u8]) {
        let mut hash = Fnv1a::new();
        hash.update(&file[..HEADER_BYTES]);
        file[HEADER_BYTES..HEADER_BYTES + 8].copy_from_slice(&hash.0.to_le_bytes());
    }

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        let hash = |s: &[u8]| {
            let mut h = Fnv1a::new();
            h.update(s);
            h.0
        };
        assert_eq!(hash(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(hash(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(hash(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn ring_indices_run_from_the_oldest_entry_after_wrapping() {
        let m = filled(3, 5);
        assert_eq!((m.len(), m.capacity()), (3, 3));
        let order: Vec<f32> = (0..3).map(|i| m.get(i).unwrap().state[0]).collect();
        assert_eq!(order, [2.0, 3.0, 4.0], "index 0 is the oldest");
        assert!(m.get(3).is_none());
        let t = m.get(0).unwrap();
        assert_eq!(
            t,
            Transition {
                state: &[2.0, 2.5],
                action: &[2.0, -2.0, 0.5],
                reward: 12.0,
                next_state: &[3.0, 3.5],
                terminal: true
            }
        );

        let mut batch = Batch::for_memory(&m, 4);
        m.gather(&[2, 0, 0], &mut batch).unwrap();
        assert_eq!(batch.len(), 3);
        assert_eq!(batch.indices(), &[2, 0, 0]);
        assert_eq!(batch.states(), &[4.0, 4.5, 2.0, 2.5, 2.0, 2.5]);
        assert_eq!(batch.actions(), &[4.0, -4.0, 1.0, 2.0, -2.0, 0.5, 2.0, -2.0, 0.5]);
        assert_eq!(batch.rewards(), &[14.0, 12.0, 12.0]);
        assert_eq!(batch.next_states(), &[5.0, 5.5, 3.0, 3.5, 3.0, 3.5]);
        assert_eq!(batch.terminals(), &[0.0, 1.0, 1.0]);

        // Before wrapping, index i is the i-th push.
        let m = filled(10, 4);
        assert_eq!((0..4).map(|i| m.get(i).unwrap().reward).collect::<Vec<_>>(), [10.0, 11.0, 12.0, 13.0]);
    }

    #[test]
    fn sampling_draws_one_index_per_row_over_the_filled_part() {
        let m = filled(8, 11);
        let mut batch = Batch::for_memory(&m, 5);
        m.sample(4, &mut Indices(vec![7, 0, 3, 3].into_iter()), &mut batch).unwrap();
        assert_eq!(batch.indices(), &[7, 0, 3, 3]);
        assert_eq!(batch.rewards(), &[20.0, 13.0, 16.0, 16.0]);

        let mut rng = rng_from_seed(3);
        let m = filled(100, 7);
        let mut batch = Batch::for_memory(&m, 64);
        m.sample(64, &mut rng, &mut batch).unwrap();
        assert!(batch.indices().iter().all(|&i| i < 7));
        for (row, &i) in batch.indices().iter().enumerate() {
            assert_eq!(batch.rewards()[row], m.get(i).unwrap().reward);
        }
    }

    #[test]
    fn misuse_is_a_typed_error() {
        assert_eq!(ReplayMemory::new(0, 2, 3).unwrap_err(), ReplayError::ZeroCapacity);
        assert!(matches!(ReplayMemory::new(usize::MAX, 2, 3), Err(ReplayError::TooLarge { .. })));
        let mut m = ReplayMemory::new(4, 2, 3).unwrap();
        assert_eq!(
            m.push(&[0.0; 2], &[0.0; 2], 0.0, &[0.0; 2], false),
            Err(ReplayError::LengthMismatch { what: "action row", expected: 3, got: 2 })
        );
        assert!(m.is_empty(), "nothing stored");
        let mut batch = Batch::for_memory(&m, 2);
        let mut rng = rng_from_seed(0);
        assert_eq!(m.sample(2, &mut rng, &mut batch), Err(ReplayError::Empty));
        push_nth(&mut m, 0);
        assert_eq!(m.sample(3, &mut rng, &mut batch), Err(ReplayError::BatchTooLarge { requested: 3, capacity: 2 }));
        assert_eq!(m.gather(&[0, 1], &mut batch), Err(ReplayError::IndexOutOfRange { index: 1, len: 1 }));
        let mut wrong = Batch::new(2, 3, 3);
        assert!(matches!(m.gather(&[0], &mut wrong), Err(ReplayError::BatchShape { .. })));
        assert!(batch.is_empty(), "the batch is untouched");
    }

    #[test]
    fn files_round_trip_byte_identically() {
        for (capacity, pushes) in [(5, 0), (5, 3), (5, 5), (5, 12), (1, 4)] {
            let m = filled(capacity, pushes);
            let file = bytes(&m);
            let back = ReplayMemory::read_from(&mut file.as_slice()).unwrap();
            assert_eq!(back, m, "capacity {capacity}, {pushes} pushes");
            assert_eq!(bytes(&back), file);
            assert_eq!(
                (0..back.len()).map(|i| back.get(i)).collect::<Vec<_>>(),
                (0..m.len()).map(|i| m.get(i)).collect::<Vec<_>>()
            );
            // It keeps working as the original would.
            let (mut a, mut b) = (m.clone(), back);
            push_nth(&mut a, 99);
            push_nth(&mut b, 99);
            assert_eq!(bytes(&a), bytes(&b));
        }
        // The payload has exactly the filled slots.
        let m = filled(5, 3);
        assert_eq!(bytes(&m).len(), HEADER_BYTES + 8 + 4 * 3 * (2 + 3 + 1 + 2 + 1) + 8);
        // A cleared memory equals a fresh one, whatever its stale slots hold.
        let mut cleared = filled(5, 3);
        cleared.clear();
        assert_eq!(cleared, ReplayMemory::new(5, 2, 3).unwrap());
    }

    #[test]
    fn a_truncated_file_names_the_section_it_ends_in() {
        let file = bytes(&filled(4, 6));
        let payload_start = HEADER_BYTES + 8;
        let section_at = |cut: usize| match cut {
            0..8 => "magic",
            8..12 => "version",
            12..HEADER_BYTES => "header",
            c if c < payload_start => "header checksum",
            c if c < payload_start + 4 * 4 * 2 => "states",
            c if c < payload_start + 4 * 4 * 5 => "actions",
            c if c < payload_start + 4 * 4 * 6 => "rewards",
            c if c < payload_start + 4 * 4 * 8 => "next states",
            c if c < payload_start + 4 * 4 * 9 => "terminals",
            _ => "payload checksum",
        };
        for cut in 0..file.len() {
            match ReplayMemory::read_from(&mut &file[..cut]) {
                Err(ReplayFileError::Truncated { section }) => assert_eq!(section, section_at(cut), "cut at {cut}"),
                other => panic!("cut at {cut}: {other:?}"),
            }
        }
    }

    #[test]
    fn damaged_files_are_refused_with_the_reason() {
        let good = bytes(&filled(4, 6));
        let read = |file: &[u8]| ReplayMemory::read_from(&mut &file[..]);

        let mut file = good.clone();
        file[..8].copy_from_slice(b"NOTRPLAY");
        assert!(matches!(read(&file), Err(ReplayFileError::BadMagic { found }) if &found == b"NOTRPLAY"));

        let mut file = good.clone();
        file[8..12].copy_from_slice(&2u32.to_le_bytes());
        assert!(matches!(read(&file), Err(ReplayFileError::UnsupportedVersion { found: 2, supported: 1 })));

        // One flipped bit anywhere in the header or its checksum, or in the payload or its
        // checksum, is caught by the matching checksum.
        for byte in 12..good.len() {
            for bit in [0, 3, 7] {
                let mut file = good.clone();
                file[byte] ^= 1 << bit;
                let err = read(&file).unwrap_err();
                let expected_header = byte < HEADER_BYTES + 8;
                match err {
                    ReplayFileError::HeaderChecksum { .. } => assert!(expected_header, "byte {byte}"),
                    ReplayFileError::PayloadChecksum { .. } => assert!(!expected_header, "byte {byte}"),
                    other => panic!("byte {byte} bit {bit}: {other:?}"),
                }
            }
        }

        // Consistently sealed but impossible headers.
        let field = |i: usize| 12 + 8 * i..20 + 8 * i;
        for (i, value, reason) in [
            (2, 0u64, "capacity 0"),
            (3, 5, "fill 5 exceeds capacity 4"),
            (4, 4, "write position 4 is impossible with fill 4 and capacity 4"),
        ] {
            let mut file = good.clone();
            file[field(i)].copy_from_slice(&value.to_le_bytes());
            reseal_header(&mut file);
            match read(&file) {
                Err(ReplayFileError::BadHeader { reason: r }) => assert_eq!(r, reason),
                other => panic!("{reason}: {other:?}"),
            }
        }
        let partial = bytes(&filled(4, 2));
        let mut file = partial.clone();
        file[field(4)].copy_from_slice(&3u64.to_le_bytes());
        reseal_header(&mut file);
        assert!(matches!(read(&file), Err(ReplayFileError::BadHeader { .. })), "a partial fill writes at its end");
        let mut file = partial.clone();
        file[field(0)].copy_from_slice(&u64::MAX.to_le_bytes());
        reseal_header(&mut file);
        assert!(matches!(read(&file), Err(ReplayFileError::BadHeader { .. })), "an impossible size");
        // A capacity of 2^40 with nothing stored would allocate terabytes: refused from the header.
        let mut file = bytes(&filled(4, 0));
        file[field(2)].copy_from_slice(&(1u64 << 40).to_le_bytes());
        reseal_header(&mut file);
        match read(&file) {
            Err(ReplayFileError::BadHeader { reason }) => {
                assert!(reason.contains("more than 1073741824 numbers"), "{reason}")
            }
            other => panic!("a huge capacity: {other:?}"),
        }
    }
}
