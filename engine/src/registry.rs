//! Plugins by name: skills and roles register a factory under the name their command or spec
//! carries, so the engine never names a concrete skill or role and a crate of its own can add or
//! replace one (a factory is a closure: it may share state, such as `gp_move`'s policies).

use std::collections::BTreeMap;
use std::sync::Arc;

/// A name nobody registered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("unknown {kind} {name:?} (known: {known})")]
pub struct UnknownName {
    pub kind: &'static str,
    pub name: String,
    pub known: String,
}

/// Factories of type `F` (a `dyn Fn`) by name.
pub struct Registry<F: ?Sized> {
    kind: &'static str,
    factories: BTreeMap<&'static str, Arc<F>>,
}

impl<F: ?Sized> Clone for Registry<F> {
    fn clone(&self) -> Self {
        Registry {
            kind: self.kind,
            factories: self.factories.clone(),
        }
    }
}

impl<F: ?Sized> Registry<F> {
    /// An empty registry of `kind` ("skill", "role"; it names them in errors).
    pub fn new(kind: &'static str) -> Registry<F> {
        Registry {
            kind,
            factories: BTreeMap::new(),
        }
    }

    /// Adds `factory` under `name`, replacing an earlier one.
    pub fn register(&mut self, name: &'static str, factory: Arc<F>) {
        self.factories.insert(name, factory);
    }

    pub fn names(&self) -> Vec<&'static str> {
        self.factories.keys().copied().collect()
    }

    pub fn get(&self, name: &str) -> Result<&F, UnknownName> {
        self.factories
            .get(name)
            .map(|f| &**f)
            .ok_or_else(|| self.unknown(name))
    }

    /// Every one of `names` that is not registered, as one error (a team checks its command
    /// type's names when it is made, so no frame ever meets a missing plugin).
    pub fn require(&self, names: &[&str]) -> Result<(), UnknownName> {
        match names.iter().find(|n| !self.factories.contains_key(**n)) {
            Some(missing) => Err(self.unknown(missing)),
            None => Ok(()),
        }
    }

    fn unknown(&self, name: &str) -> UnknownName {
        UnknownName {
            kind: self.kind,
            name: name.to_string(),
            known: self.names().join(", "),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_looked_up_and_the_unknown_ones_listed_with_what_is_known() {
        let mut r: Registry<dyn Fn() -> u32 + Send + Sync> = Registry::new("skill");
        r.register("one", Arc::new(|| 1));
        r.register("two", Arc::new(|| 2));
        assert_eq!(r.get("two").map(|f| f()), Ok(2));
        let e = r.get("three").err().expect("unknown");
        assert_eq!(e.to_string(), "unknown skill \"three\" (known: one, two)");
        assert!(r.require(&["one", "two"]).is_ok());
        assert_eq!(
            r.require(&["one", "six"]).err().map(|e| e.name),
            Some("six".into())
        );
    }
}
