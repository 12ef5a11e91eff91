//! Where each variable's values sit: the offsets of the rows in the
//! model's four stores, computed from the table at compile time, their
//! value references, and the table expanded into the scalars of FMI 2.0
//! ([`scalars`], [`lookup`]).

use super::row::{Id, Spec, Start, Store};
use super::table::SPECS;
use crate::controller;

/// Index of `id` in [`SPECS`].
pub const fn row(id: Id) -> usize {
    let mut r = 0;
    while r < SPECS.len() {
        if SPECS[r].id as u8 == id as u8 {
            return r;
        }
        r += 1;
    }
    panic!("id missing from SPECS");
}

const fn same_store(a: Store, b: Store) -> bool {
    a as u8 == b as u8
}

/// Offset of `id`'s first element in its store.
pub const fn offset(id: Id) -> usize {
    let target = row(id);
    let store = SPECS[target].ty.store();
    let mut sum = 0;
    let mut r = 0;
    while r < target {
        if same_store(SPECS[r].ty.store(), store) {
            sum += SPECS[r].count;
        }
        r += 1;
    }
    sum
}

/// Number of values in `store`.
pub const fn store_len(store: Store) -> usize {
    let mut sum = 0;
    let mut r = 0;
    while r < SPECS.len() {
        if same_store(SPECS[r].ty.store(), store) {
            sum += SPECS[r].count;
        }
        r += 1;
    }
    sum
}

/// Number of Real values.
pub const N_REAL: usize = store_len(Store::Real);
/// Number of Integer (and Enumeration) values.
pub const N_INT: usize = store_len(Store::Int);
/// Number of Boolean values.
pub const N_BOOL: usize = store_len(Store::Bool);
/// Number of String values.
pub const N_STRING: usize = store_len(Store::String);

/// Value reference of element `j` (0-based) of row `id`.
pub const fn vr(id: Id, j: usize) -> u32 {
    SPECS[row(id)].ty.store().base() + (offset(id) + j) as u32
}

/// One scalar variable, expanded from a [`Spec`] row.
#[derive(Debug, Clone)]
pub struct Scalar {
    /// The row it comes from.
    pub spec: &'static Spec,
    /// Element index within the row (0 for scalars).
    pub element: usize,
    /// Value reference.
    pub vr: u32,
    /// Full name, e.g. `wind[3]`.
    pub name: String,
    /// Description, with the gate number for arrays.
    pub description: String,
    /// Start value, resolved (`None` for String variables: [`Scalar::text`]).
    pub start: Option<f64>,
    /// Start value of a String variable.
    pub text: Option<&'static str>,
}

/// Every scalar variable in model-description order (1-based index = position + 1).
pub fn scalars() -> &'static [Scalar] {
    static CELL: std::sync::OnceLock<Vec<Scalar>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let sigma = controller::default_sigma();
        let mut v = Vec::new();
        for spec in SPECS {
            for j in 0..spec.count {
                let (name, description) = if spec.count == 1 {
                    (spec.name.to_string(), spec.description.to_string())
                } else {
                    (format!("{}[{}]", spec.name, j + 1), format!("{} (gate {})", spec.description, j + 1))
                };
                let (start, text) = match spec.start {
                    Start::None => (None, None),
                    Start::Value(x) => (Some(x), None),
                    Start::Gates { first, spacing } => (Some(first + spacing * j as f64), None),
                    Start::Sigma(e) => (Some(sigma[e]), None),
                    Start::Text(t) => (None, Some(t)),
                };
                v.push(Scalar { spec, element: j, vr: vr(spec.id, j), name, description, start, text });
            }
        }
        v
    })
}

/// The scalar with value reference `vr` in `store`, if any.
pub fn lookup(store: Store, vr: u32) -> Option<&'static Scalar> {
    let idx = vr.checked_sub(store.base())? as usize;
    if idx >= store.len() {
        return None;
    }
    let s = &scalars()[position(store, idx)];
    debug_assert_eq!(s.vr, vr);
    Some(s)
}

/// Position in [`scalars`] of store slot `idx` (cached per store).
fn position(store: Store, idx: usize) -> usize {
    static CELL: std::sync::OnceLock<[Vec<usize>; 4]> = std::sync::OnceLock::new();
    let maps = CELL.get_or_init(|| {
        let mut maps: [Vec<usize>; 4] = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
        for (p, s) in scalars().iter().enumerate() {
            maps[s.spec.ty.store() as usize].push(p);
        }
        maps
    });
    maps[store as usize][idx]
}

impl Store {
    /// Number of values in the store.
    #[allow(clippy::len_without_is_empty)] // no store is empty
    pub const fn len(self) -> usize {
        match self {
            Store::Real => N_REAL,
            Store::Int => N_INT,
            Store::Bool => N_BOOL,
            Store::String => N_STRING,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{lookup3, Fmi3Type, BOOL_BASE, STRING_BASE};

    #[test]
    fn value_references_are_unique_and_dense_per_store() {
        let all = scalars();
        let mut seen = std::collections::HashSet::new();
        for s in all {
            assert!(seen.insert(s.vr), "duplicate vr {}", s.vr);
            assert_eq!(lookup(s.spec.ty.store(), s.vr).unwrap().name, s.name);
        }
        assert_eq!(all.len(), N_REAL + N_INT + N_BOOL + N_STRING);
        assert_eq!(lookup(Store::String, STRING_BASE).unwrap().name, "power_table");
        assert_eq!(lookup3(STRING_BASE).unwrap().ty(), Fmi3Type::String);
        assert!(lookup(Store::Real, N_REAL as u32).is_none());
        assert!(lookup(Store::Int, 0).is_none());
        assert!(lookup(Store::Bool, BOOL_BASE + N_BOOL as u32).is_none());
    }
}
