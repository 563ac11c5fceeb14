//! Where a recording comes from, written as the MCAP metadata record `swabplan`: the scene
//! file and its SHA-256, the seed, the program's version and the task, so that a recording
//! found later says what made it.

use std::collections::BTreeMap;

use sha2::{Digest, Sha256};

/// The name of the metadata record.
pub const METADATA_NAME: &str = "swabplan";

/// The metadata record's fields (all strings, as MCAP metadata are).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RecordingInfo {
    /// The scene file as given on the command line.
    pub scene: String,
    /// SHA-256 of the scene file's bytes, lowercase hex.
    pub scene_sha256: String,
    /// The measured head file that replaced the scene's head (`--head`), if any.
    pub head: Option<String>,
    pub seed: u64,
    /// The program's version (`swabplan --version`).
    pub version: String,
    /// The task's step kinds, in order, comma-separated (`grasp,insert,...`).
    pub task: String,
}

impl RecordingInfo {
    /// The record's key-value pairs: `scene`, `scene_sha256`, `head` (when given), `seed`,
    /// `version`, `task`.
    pub fn to_map(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("scene".to_string(), self.scene.clone());
        m.insert("scene_sha256".to_string(), self.scene_sha256.clone());
        if let Some(h) = &self.head {
            m.insert("head".to_string(), h.clone());
        }
        m.insert("seed".to_string(), self.seed.to_string());
        m.insert("version".to_string(), self.version.clone());
        m.insert("task".to_string(), self.task.clone());
        m
    }
}

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}
