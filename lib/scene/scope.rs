//! Per-stage fingerprints: each checkpoint records, per scope, the hash of the scene tables that
//! scope's stage reads, so that a downstream stage accepts an upstream file whose keys match its
//! own (a new wind speed keeps the mesh and the bed; a new bin width keeps the run), and refuses
//! one whose keys do not, naming each key that differs with both values.

use super::Scene;
use sha2::{Digest, Sha256};

/// What a file's content depends on, from the mesh to the coupled run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// mesh.h5.
    Mesh,
    /// The settled bed (and the settle stage's restarts).
    Bed,
    /// The no-snow air, run/flow0.h5.
    Flow,
    /// The coupled run's checkpoints and snapshots.
    Run,
}

impl Scope {
    pub const ALL: [Scope; 4] = [Scope::Mesh, Scope::Bed, Scope::Flow, Scope::Run];

    pub fn name(self) -> &'static str {
        match self {
            Scope::Mesh => "mesh",
            Scope::Bed => "bed",
            Scope::Flow => "flow",
            Scope::Run => "run",
        }
    }

    pub fn from_name(s: &str) -> Option<Scope> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }

    /// The scene tables the scope's stage reads.
    pub fn tables(self) -> &'static [&'static str] {
        match self {
            Scope::Mesh => &["geometry", "mesh"],
            // lib/stages/settle.rs: the fill from [geometry], [particles], [settle]; the contact
            // laws and the step from [materials], [particles], [dem]; gravity from [air]; the
            // walls from [mesh].
            Scope::Bed => &[
                "geometry",
                "mesh",
                "materials",
                "particles",
                "air",
                "dem",
                "settle",
            ],
            // lib/stages/air.rs: the steady solve on the mesh with the [air] models and the
            // [inlet] profile.
            Scope::Flow => &["geometry", "mesh", "air", "inlet"],
            // Everything but [scene] (name, description) and [profile] (read after the run).
            Scope::Run => &[
                "geometry",
                "mesh",
                "materials",
                "particles",
                "air",
                "inlet",
                "dem",
                "settle",
                "couple",
            ],
        }
    }

    /// The root attribute of a checkpoint that holds this scope's hash.
    pub fn attribute(self) -> String {
        format!("keys_{}", self.name())
    }
}

/// One key that differs between two scenes within a scope.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyDifference {
    /// `table.key`.
    pub key: String,
    /// The value in the first scene and in the second, or "absent".
    pub a: String,
    pub b: String,
}

impl KeyDifference {
    /// `table.key = a`.
    pub fn key_and_file_value(&self) -> String {
        format!("{} = {}", self.key, self.a)
    }
}

impl std::fmt::Display for KeyDifference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} = {} vs {}", self.key, self.a, self.b)
    }
}

impl Scene {
    /// SHA-256 of the canonical serialisation of the scope's tables: comments, key order and
    /// the other tables do not change it.
    pub fn scope_hash(&self, scope: Scope) -> String {
        let v = toml::Value::try_from(self).expect("a scene always serialises");
        let mut t = toml::Table::new();
        for name in scope.tables() {
            if let Some(x) = v.get(*name) {
                t.insert((*name).to_string(), x.clone());
            }
        }
        let canonical = toml::to_string(&t).expect("a table always serialises");
        Sha256::digest(canonical.as_bytes())
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// Every key of `tables` whose value differs between `self` and `other`, in table order.
    pub fn differences(&self, other: &Scene, tables: &[&str]) -> Vec<KeyDifference> {
        let (Ok(va), Ok(vb)) = (toml::Value::try_from(self), toml::Value::try_from(other)) else {
            return vec![];
        };
        let empty = toml::Table::new();
        let mut out = vec![];
        for t in tables {
            let ta = va.get(*t).and_then(|v| v.as_table()).unwrap_or(&empty);
            let tb = vb.get(*t).and_then(|v| v.as_table()).unwrap_or(&empty);
            let mut keys: Vec<&String> = ta.keys().chain(tb.keys()).collect();
            keys.sort();
            keys.dedup();
            let show = |v: Option<&toml::Value>| v.map_or("absent".into(), |v| v.to_string());
            for k in keys {
                let (x, y) = (ta.get(k), tb.get(k));
                if x != y {
                    out.push(KeyDifference {
                        key: format!("{t}.{k}"),
                        a: show(x),
                        b: show(y),
                    });
                }
            }
        }
        out
    }
}
