//! Variables: names interned once per process so that a variable is a small copyable index.
//!
//! The interner only grows; a program meets a bounded vocabulary of names (the formula
//! language limits names to identifiers of at most [`Var::MAX_NAME_LEN`] bytes).

use std::collections::HashMap;
use std::fmt;
use std::sync::{Mutex, OnceLock};

/// An interned variable. Ordering is by interning order, which is stable within one process;
/// printing sorts by name where output must not depend on that order.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Var(u32);

struct Interner {
    names: Vec<&'static str>,
    ids: HashMap<&'static str, u32>,
}

fn interner() -> &'static Mutex<Interner> {
    static I: OnceLock<Mutex<Interner>> = OnceLock::new();
    I.get_or_init(|| Mutex::new(Interner { names: Vec::new(), ids: HashMap::new() }))
}

impl Var {
    /// A placeholder for unused slots of fixed-size storage (never read as a variable).
    pub(crate) const FILLER: Var = Var(u32::MAX);

    pub const MAX_NAME_LEN: usize = crate::syntax::MAX_NAME_LEN;

    /// The variable called `name` (created on first use).
    pub fn new(name: &str) -> Var {
        let mut g = interner().lock().unwrap_or_else(|e| e.into_inner());
        if let Some(&id) = g.ids.get(name) {
            return Var(id);
        }
        let id = g.names.len() as u32;
        let leaked: &'static str = Box::leak(name.to_string().into_boxed_str());
        g.names.push(leaked);
        g.ids.insert(leaked, id);
        Var(id)
    }
    /// The variable's name. Names are only ever appended (and leaked), so each thread keeps
    /// a copy of the table and takes the lock only for a variable newer than its copy
    /// (printing and sorting by name call this constantly).
    pub fn name(self) -> &'static str {
        thread_local! {
            static NAMES: std::cell::RefCell<Vec<&'static str>> = const { std::cell::RefCell::new(Vec::new()) };
        }
        NAMES.with(|n| {
            if let Some(&s) = n.borrow().get(self.0 as usize) {
                return s;
            }
            let g = interner().lock().unwrap_or_else(|e| e.into_inner());
            // Only the names added since the last copy (a full copy per new variable would be
            // quadratic in the number of variables).
            let mut n = n.borrow_mut();
            let have = n.len();
            n.extend_from_slice(&g.names[have..]);
            g.names[self.0 as usize]
        })
    }
    pub fn index(self) -> u32 {
        self.0
    }
}

impl fmt::Display for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
impl fmt::Debug for Var {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
