//! The FMI 3.0 interface as a view of the same table, not a second one
//! ([`Var3`]): each row one variable, a per-gate row one array whose value
//! reference is that of its first element, and the independent variable
//! `time` ([`TIME_VR`]).

use super::layout::{lookup, vr};
use super::row::{Fmi3Type, Spec, Store, BOOL_BASE, INT_BASE, STRING_BASE};
use super::table::SPECS;

/// Value reference of the FMI 3.0 independent variable `time` (s), the
/// current communication point; read-only. FMI 2.0 has no such variable.
pub const TIME_VR: u32 = 3000;

/// One FMI 3.0 variable: a row of [`SPECS`], an array of `spec.count`
/// elements when per gate. Element `j` is the FMI 2 scalar `vr + j`.
#[derive(Debug, Clone, Copy)]
pub struct Var3 {
    /// The row.
    pub spec: &'static Spec,
    /// Its FMI 3 value reference: that of its first element.
    pub vr: u32,
}

impl Var3 {
    /// The FMI 3 type.
    pub fn ty(&self) -> Fmi3Type {
        self.spec.ty.fmi3()
    }
}

/// Every FMI 3.0 variable but `time`, in model-description order.
pub fn vars3() -> impl Iterator<Item = Var3> {
    SPECS.iter().map(|spec| Var3 { spec, vr: vr(spec.id, 0) })
}

/// The FMI 3.0 variable with value reference `vr` (not `time`), if any.
pub fn lookup3(vr: u32) -> Option<Var3> {
    // A first-element value reference identifies its row; the store lookup
    // is O(1), and the row's first element must be this very scalar.
    let store = if vr >= STRING_BASE {
        Store::String
    } else if vr >= BOOL_BASE {
        Store::Bool
    } else if vr >= INT_BASE {
        Store::Int
    } else {
        Store::Real
    };
    let s = lookup(store, vr)?;
    (s.element == 0).then_some(Var3 { spec: s.spec, vr })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{EnumType, Id, GATES, N_BOOL};

    #[test]
    fn the_fmi3_view_has_one_variable_per_row_on_the_same_slots() {
        let v: Vec<Var3> = vars3().collect();
        assert_eq!(v.len(), SPECS.len());
        for x in &v {
            let found = lookup3(x.vr).expect("every row is found by its value reference");
            assert_eq!(found.spec.id, x.spec.id);
            assert_ne!(x.vr, TIME_VR);
            for j in 1..x.spec.count {
                assert!(lookup3(x.vr + j as u32).is_none(), "element {j} of {} is not a variable", x.spec.name);
            }
        }
        assert_eq!(lookup3(vr(Id::Wind, 0)).unwrap().spec.count, GATES);
        assert_eq!(lookup3(vr(Id::Moves, 0)).unwrap().ty(), Fmi3Type::UInt64);
        assert_eq!(lookup3(vr(Id::Horizon, 0)).unwrap().ty(), Fmi3Type::Int32);
        assert_eq!(lookup3(vr(Id::Sensor, 0)).unwrap().ty(), Fmi3Type::Enumeration(EnumType::Sensor));
        assert!(lookup3(TIME_VR).is_none() && lookup3(BOOL_BASE + N_BOOL as u32).is_none());
    }
}
