//! `canBeInstantiatedOnlyOncePerProcess`: an FMU flagged so keeps global state in its shared
//! library, so a second live instance in the same process (another component of the system,
//! or a parallel sweep case) is refused instead of corrupting the first.

use std::collections::BTreeMap;
use std::sync::Mutex;

/// Live instances of flagged FMUs, by GUID: the instance name.
static LIVE: Mutex<BTreeMap<String, String>> = Mutex::new(BTreeMap::new());

/// Held by the one live instance of a flagged FMU; released on drop.
pub(crate) struct OnlyOnce {
    guid: String,
}

impl OnlyOnce {
    /// Claim the FMU `guid` for `instance`; `Err(name)` names the instance that holds it.
    pub(crate) fn acquire(guid: &str, instance: &str) -> Result<OnlyOnce, String> {
        let mut live = LIVE.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(other) = live.get(guid) {
            return Err(other.clone());
        }
        live.insert(guid.to_string(), instance.to_string());
        Ok(OnlyOnce {
            guid: guid.to_string(),
        })
    }
}

impl Drop for OnlyOnce {
    fn drop(&mut self) {
        LIVE.lock()
            .unwrap_or_else(|p| p.into_inner())
            .remove(&self.guid);
    }
}
