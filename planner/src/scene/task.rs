//! The `task` section, read loosely: an ordered list of steps, each a mapping with a `kind`
//! and free parameters. A later issue defines each kind's parameters; until then they are
//! kept as YAML values.

use std::collections::BTreeMap;

use schemars::JsonSchema;
use serde::Deserialize;

/// One step of the task.
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
pub struct TaskStep {
    /// What the step does (`grasp`, `insert`, `sample`, `retract`, `tube`, `break`, `release`, `park`, `move`, `dwell`).
    pub kind: String,
    /// Every other key of the step, unchecked for now.
    #[serde(flatten)]
    #[schemars(with = "BTreeMap<String, serde_json::Value>")]
    pub params: BTreeMap<String, serde_yaml::Value>,
}
