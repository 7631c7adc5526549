//! The learned move policies a process has loaded, shared by every `gp_move` skill: a file is
//! read once (not per robot or per skill), reloaded when a new version is announced on
//! `POLICY`, and a file that cannot be used is remembered with its error so that the skills
//! fall back to `pd_move` without reading it again every frame. Announced files come only from
//! the team's policy folders and are read off the control loop (`crate::policy_files`).

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use learn::policy_file::{self, Expected};

use crate::policy_files::PolicyFolders;
use learn::presets::{ACTION_NAMES, STATE_NAMES};
use learn::MultiGpPolicy;
use msgs::stp::PolicyAnnouncement;
use tracing::{info, warn};

/// The shipped policy (`policies/move.ron` as compiled in): what `gp_move` drives with when
/// neither its parameters nor its team name a file, from any working directory.
pub const BUILTIN_POLICY: &str = "policies/move.ron (built in)";
const BUILTIN_POLICY_TEXT: &str = include_str!("../../policies/move.ron");

/// The most files a store remembers (loaded or failed).
const MAX_ENTRIES: usize = 64;

#[derive(Debug, Clone)]
struct Entry {
    loaded: Result<Arc<MultiGpPolicy>, String>,
    /// The checksum of the file it was read from (an announcement of the same is no news).
    checksum: Option<String>,
    /// Bumped on every (re)load, so skills notice a new policy.
    generation: u64,
}

#[derive(Debug, Default)]
struct Inner {
    default_path: Option<PathBuf>,
    /// No default file until one is announced (a trainer starting from scratch).
    awaiting_announcement: bool,
    entries: HashMap<PathBuf, Entry>,
    next_generation: u64,
    /// Where announced files may come from.
    folders: PolicyFolders,
    /// A background load is running; the newest announcement that came meanwhile.
    loading: bool,
    pending: Option<PolicyAnnouncement>,
    /// Rate limit of the fallback warnings (each new path that fails is one).
    fallback_logged: vocab::log_gate::LogGate,
}

/// Cheap to clone; every clone sees the same policies.
#[derive(Debug, Clone, Default)]
pub struct PolicyStore {
    inner: Arc<Mutex<Inner>>,
}

/// A loaded policy and its generation, or why there is none.
pub type Lookup = (Result<Arc<MultiGpPolicy>, String>, u64);

/// Reads a policy file for this state layout (`BUILTIN_POLICY`: the compiled-in text), with
/// its checksum.
fn read_with_checksum(path: &Path) -> Result<(Arc<MultiGpPolicy>, String), String> {
    let expected = Expected {
        state_names: Some(&STATE_NAMES),
        action_names: Some(&ACTION_NAMES),
    };
    let read = if path == Path::new(BUILTIN_POLICY) {
        policy_file::parse_with_checksum(BUILTIN_POLICY_TEXT, BUILTIN_POLICY, &expected)
            .map_err(|e| e.to_string())
    } else {
        crate::policy_files::read(path, &expected)
    };
    read.map(|(policy, sum)| (Arc::new(policy), sum))
}

fn read(path: &Path) -> Result<Arc<MultiGpPolicy>, String> {
    read_with_checksum(path).map(|(policy, _)| policy)
}

impl PolicyStore {
    /// A store whose default file is `default_path` (the built-in policy when None); that
    /// file's folder is a policy folder.
    pub fn new(default_path: Option<PathBuf>) -> PolicyStore {
        let store = PolicyStore::default();
        if let Ok(mut inner) = store.inner.lock() {
            if let Some(dir) = default_path.as_deref().and_then(Path::parent) {
                // A folder that does not exist yet holds no file to announce.
                let _ = inner.folders.allow(dir);
            }
            inner.default_path = default_path;
        }
        store
    }

    /// Lets announcements name files in `dir` too.
    pub fn allow_folder(&self, dir: &Path) -> Result<(), String> {
        match self.inner.lock() {
            Ok(mut inner) => inner.folders.allow(dir),
            Err(_) => Err("policy store poisoned".into()),
        }
    }

    /// Loads the default file now (a 500-point policy takes ~0.15 s to parse), so that the
    /// first frame that uses `gp_move` does not pay for it. The result is kept either way.
    pub fn preload(&self) -> Result<(), String> {
        self.get(None).0.map(|_| ())
    }

    /// A store with no default file: until a `POLICY` announcement names one, `get(None)`
    /// reports that there is none (silently: a trainer then explores with the PD law).
    pub fn awaiting_announcement() -> PolicyStore {
        let store = PolicyStore::default();
        if let Ok(mut inner) = store.inner.lock() {
            inner.awaiting_announcement = true;
        }
        store
    }

    /// The policy of `path` (the default file when None), loaded on first use.
    pub fn get(&self, path: Option<&Path>) -> Lookup {
        let Ok(mut inner) = self.inner.lock() else {
            return (Err("policy store poisoned".into()), 0);
        };
        let path = match (path, &inner.default_path) {
            (Some(p), _) => p.to_path_buf(),
            (None, Some(p)) => p.clone(),
            (None, None) if inner.awaiting_announcement => {
                return (Err("no policy announced yet".into()), 0);
            }
            (None, None) => PathBuf::from(BUILTIN_POLICY),
        };
        if let Some(e) = inner.entries.get(&path) {
            return (e.loaded.clone(), e.generation);
        }
        let loaded = read(&path);
        if let Err(e) = &loaded {
            vocab::warn_limited!(
                inner.fallback_logged,
                "gp_move: {}; falling back to pd_move",
                vocab::log_gate::shorten(e)
            );
        }
        Self::install(&mut inner, &path, loaded.clone());
        (loaded, inner.next_generation)
    }

    /// Puts a policy held in memory under `path` (a trainer evaluating its latest policy
    /// without writing a file); skills naming that path use it from their next frame.
    pub fn insert(&self, path: &Path, policy: Arc<MultiGpPolicy>) {
        if let Ok(mut inner) = self.inner.lock() {
            Self::install(&mut inner, path, Ok(policy));
        }
    }

    /// Records what loading `path` gave, under a new generation.
    fn install(inner: &mut Inner, path: &Path, loaded: Result<Arc<MultiGpPolicy>, String>) {
        Self::install_checked(inner, path, loaded, None);
    }

    fn install_checked(
        inner: &mut Inner,
        path: &Path,
        loaded: Result<Arc<MultiGpPolicy>, String>,
        checksum: Option<String>,
    ) {
        // Paths come from outside (skill requests, announcements): the store keeps at most
        // MAX_ENTRIES, forgetting failures first, then the oldest that is not the default.
        if !inner.entries.contains_key(path) && inner.entries.len() >= MAX_ENTRIES {
            let default = inner.default_path.clone();
            let victim = inner
                .entries
                .iter()
                .filter(|(p, _)| Some(*p) != default.as_ref())
                .min_by_key(|(_, e)| (e.loaded.is_ok(), e.generation))
                .map(|(p, _)| p.clone());
            if let Some(victim) = victim {
                inner.entries.remove(&victim);
            }
        }
        inner.next_generation += 1;
        let generation = inner.next_generation;
        inner.entries.insert(
            path.to_path_buf(),
            Entry {
                loaded,
                checksum,
                generation,
            },
        );
    }

    /// Reads `path` again (after a new file was written there). A file that fails now keeps
    /// the last good policy in use and reports why.
    pub fn reload(&self, path: &Path) -> Result<(), String> {
        let loaded = read(path);
        let Ok(mut inner) = self.inner.lock() else {
            return Err("policy store poisoned".into());
        };
        let keep_old = matches!(
            (&loaded, inner.entries.get(path)),
            (Err(_), Some(Entry { loaded: Ok(_), .. }))
        );
        if keep_old {
            return loaded.map(|_| ());
        }
        let result = loaded.as_ref().map(|_| ()).map_err(Clone::clone);
        Self::install(&mut inner, path, loaded);
        result
    }

    /// A `POLICY` announcement, now: reloads the file it names when it is for `gp_move` and
    /// lies in a policy folder, after checking that the file on disk is the one announced (its
    /// checksum), and makes it the default, so every `gp_move` (and trainer) that names no file
    /// drives with it from now. The same file with the same checksum again is no news.
    pub fn announce(&self, message: &PolicyAnnouncement) -> Result<(), String> {
        if message.skill != "gp_move" {
            return Ok(());
        }
        let path = self.admit(message)?;
        if let Ok(inner) = self.inner.lock() {
            let current = inner.entries.get(&path);
            if inner.default_path.as_ref() == Some(&path)
                && current.is_some_and(|e| e.checksum.as_deref() == Some(&message.checksum))
            {
                return Ok(());
            }
        }
        // One read: the file's checksum is verified while it loads.
        let (on_disk, checksum) = read_with_checksum(&path)?;
        if checksum != message.checksum {
            return Err(format!(
                "POLICY version {}: {} has checksum {checksum}, the announcement says {}",
                message.version,
                path.display(),
                message.checksum
            ));
        }
        if let Ok(mut inner) = self.inner.lock() {
            Self::install_checked(&mut inner, &path, Ok(on_disk), Some(checksum));
            inner.default_path = Some(path.clone());
        }
        info!(
            "gp_move: policy version {} from {}",
            message.version,
            path.display()
        );
        Ok(())
    }
}

impl PolicyStore {
    /// The announced file's canonical path, if it may be read (see `crate::policy_files`).
    fn admit(&self, message: &PolicyAnnouncement) -> Result<PathBuf, String> {
        let folders = match self.inner.lock() {
            Ok(inner) => inner.folders.clone(),
            Err(_) => return Err("policy store poisoned".into()),
        };
        folders
            .admit(&message.path)
            .map_err(|e| format!("POLICY version {}: {e}", message.version))
    }

    /// A `POLICY` announcement from outside: a file outside the policy folders (or not a
    /// regular file, or too big) is refused at once; a good one is read and checked on a
    /// thread of its own, so the team keeps driving with the policy it has meanwhile. While one
    /// loads, only the newest announcement that comes is kept for next.
    pub fn announce_in_background(&self, message: &PolicyAnnouncement) -> Result<(), String> {
        if message.skill != "gp_move" {
            return Ok(());
        }
        self.admit(message)?;
        let Ok(mut inner) = self.inner.lock() else {
            return Err("policy store poisoned".into());
        };
        if inner.loading {
            inner.pending = Some(message.clone());
            return Ok(());
        }
        inner.loading = true;
        drop(inner);
        let store = self.clone();
        let first = message.clone();
        let spawned = std::thread::Builder::new()
            .name("policy-loader".into())
            .spawn(move || {
                let mut next = Some(first);
                while let Some(message) = next {
                    if let Err(e) = store.announce(&message) {
                        warn!("{}", e.chars().take(300).collect::<String>());
                    }
                    next = match store.inner.lock() {
                        Ok(mut inner) => {
                            let pending = inner.pending.take();
                            inner.loading = pending.is_some();
                            pending
                        }
                        Err(_) => None,
                    };
                }
            });
        if let Err(e) = spawned {
            if let Ok(mut inner) = self.inner.lock() {
                inner.loading = false;
            }
            return Err(format!("POLICY: cannot start the loader: {e}"));
        }
        Ok(())
    }

    /// Waits until no announced file is loading (tests, and callers that must know the policy
    /// in use).
    pub fn wait_for_loads(&self) {
        while self.inner.lock().is_ok_and(|inner| inner.loading) {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
    }
}

/// One user's view of a store's policy: an evaluator of its own (buffers, no sharing), rebuilt
/// when the store holds a newer version of the file.
pub struct CurrentPolicy {
    store: PolicyStore,
    /// None: the store's default file.
    path: Option<PathBuf>,
    evaluator: Option<(u64, learn::SharedEvaluator)>,
}

impl CurrentPolicy {
    pub fn new(store: PolicyStore, path: Option<PathBuf>) -> CurrentPolicy {
        CurrentPolicy {
            store,
            path,
            evaluator: None,
        }
    }

    /// Another file (None: the default).
    pub fn set_path(&mut self, path: Option<PathBuf>) {
        if path != self.path {
            self.path = path;
            self.evaluator = None;
        }
    }

    /// The evaluator of the newest policy, or why there is none.
    pub fn get(&mut self) -> Result<&mut learn::SharedEvaluator, String> {
        let (loaded, generation) = self.store.get(self.path.as_deref());
        let policy = loaded?;
        let stale = self
            .evaluator
            .as_ref()
            .is_none_or(|(g, _)| *g != generation);
        if stale {
            self.evaluator = Some((generation, learn::SharedEvaluator::new(policy)));
        }
        match self.evaluator.as_mut() {
            Some((_, e)) => Ok(e),
            None => Err("no policy".into()),
        }
    }

    /// The version the samples of this policy are marked with: its iteration + 1, 0 for none.
    pub fn version(&self) -> i64 {
        self.evaluator
            .as_ref()
            .map_or(0, |(_, e)| e.policy().metadata.iteration as i64 + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_store_remembers_a_bounded_number_of_files_keeping_the_default() {
        let store = PolicyStore::new(None);
        assert!(store.get(None).0.is_ok(), "the built-in policy");
        for k in 0..10_000 {
            let missing = PathBuf::from(format!("/nonexistent/policy-{k}.ron"));
            assert!(store.get(Some(&missing)).0.is_err());
        }
        let inner = store.inner.lock().expect("lock");
        assert!(
            inner.entries.len() <= MAX_ENTRIES,
            "{}",
            inner.entries.len()
        );
        assert!(inner.entries.contains_key(Path::new(BUILTIN_POLICY)));
    }
}
