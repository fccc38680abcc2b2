//! [`FrameRecorder`]: the opt-in per-frame record of the last decision, shared by both domains.

/// Keeps the raw state of every simulated frame of the last decision, when switched on.
///
/// Off (the default) it holds an empty, unallocated buffer and each frame costs one branch.
#[derive(Debug, Clone, Default)]
pub(crate) struct FrameRecorder {
    on: bool,
    frames: Vec<f64>,
}

impl FrameRecorder {
    /// Switches recording on or off; switching off frees the buffer.
    pub(crate) fn set(&mut self, on: bool) {
        self.on = on;
        if !on {
            self.frames = Vec::new();
        }
    }

    /// Forgets the frames of the previous decision.
    #[inline]
    pub(crate) fn clear(&mut self) {
        self.frames.clear();
    }

    /// Appends one frame's raw state, if recording is on.
    #[inline]
    pub(crate) fn push<const N: usize>(&mut self, raw: impl FnOnce() -> [f64; N]) {
        if self.on {
            self.frames.extend_from_slice(&raw());
        }
    }

    /// The recorded frames, flattened.
    pub(crate) fn frames(&self) -> &[f64] {
        &self.frames
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_only_when_on_and_clears() {
        let mut recorder = FrameRecorder::default();
        recorder.push(|| [1.0, 2.0]);
        assert!(recorder.frames().is_empty());
        recorder.set(true);
        recorder.push(|| [1.0, 2.0]);
        recorder.push(|| [3.0, 4.0]);
        assert_eq!(recorder.frames(), &[1.0, 2.0, 3.0, 4.0]);
        recorder.clear();
        assert!(recorder.frames().is_empty());
        recorder.push(|| [5.0, 6.0]);
        recorder.set(false);
        assert!(recorder.frames().is_empty());
    }
}
