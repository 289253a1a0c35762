//! Named, interned variables.
//!
//! A [`Var`] is a small handle to a name held in a process-wide table, so
//! that monomials compare and hash as integers. The handle order is the
//! order of first use and is never shown to users: printing sorts by name.

use std::collections::HashMap;
use std::fmt;
use std::sync::{OnceLock, RwLock};

/// An interned variable name.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(u32);

struct Interner {
    ids: HashMap<&'static str, u32>,
    names: Vec<&'static str>,
}

fn interner() -> &'static RwLock<Interner> {
    static TABLE: OnceLock<RwLock<Interner>> = OnceLock::new();
    TABLE.get_or_init(|| RwLock::new(Interner { ids: HashMap::new(), names: Vec::new() }))
}

impl Var {
    /// The variable called `name` (created on first use).
    ///
    /// Names are identifiers: an ASCII letter or `_`, then letters, digits or `_`.
    /// Use [`Var::try_new`] for names that come from users.
    pub fn new(name: &str) -> Var {
        Var::try_new(name).unwrap_or_else(|| panic!("invalid variable name {name:?}"))
    }

    /// The variable called `name`, or `None` if `name` is not an identifier.
    pub fn try_new(name: &str) -> Option<Var> {
        if !is_identifier(name) {
            return None;
        }
        if let Some(&id) = interner().read().ok()?.ids.get(name) {
            return Some(Var(id));
        }
        let mut table = interner().write().ok()?;
        if let Some(&id) = table.ids.get(name) {
            return Some(Var(id));
        }
        let id = table.names.len() as u32;
        let leaked: &'static str = Box::leak(name.to_owned().into_boxed_str());
        table.names.push(leaked);
        table.ids.insert(leaked, id);
        Some(Var(id))
    }

    /// The variable's name.
    pub fn name(self) -> &'static str {
        interner().read().map(|t| t.names[self.0 as usize]).unwrap_or("?")
    }
}

/// True when `name` is a valid variable name.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

impl fmt::Debug for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl fmt::Display for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
