//! The variable table: the single source of truth for every FMU variable.
//!
//! Each [`Spec`] row declares one scalar or one per-gate array (value
//! reference block, name, causality, variability, type, unit, description,
//! start, min/max, initial dependencies). The model stores values in three
//! flat stores (Real, Integer incl. Enumeration, Boolean) whose offsets are
//! computed from this table at compile time (a fourth store holds the
//! String parameter `power_table`), and `modelDescription.xml` plus
//! `documentation/index.html` are generated from it ([`crate::xml`]).
//!
//! The FMI 3.0 interface is a view of the same table, not a second one
//! ([`Var3`]): each row is one FMI 3 variable, a per-gate row one array
//! variable of [`GATES`] elements whose value reference is that of its first
//! element here, so both interfaces address the same store slots; the FMI 3
//! data type follows from the row's [`Ty`] ([`Ty::fmi3`]). FMI 3 adds the
//! independent variable `time` ([`TIME_VR`]).
//!
//! The files, from the top down: `view3` (the FMI 3.0 view), `layout`
//! (the stores' offsets and value references, and the scalars of FMI 2.0),
//! `table` (the rows, [`SPECS`], and the units, [`UNITS`]) and `row` (what
//! a row says: [`Spec`] and its types).

mod layout;
mod row;
mod table;
mod view3;

pub use layout::{lookup, offset, row, scalars, store_len, vr, Scalar, N_BOOL, N_INT, N_REAL, N_STRING};
pub use row::{
    Causality, EnumType, Fmi3Type, Id, Spec, Start, Store, Ty, Unit, Variability, BOOL_BASE, GATES, INT_BASE,
    MAX_STRING_BYTES, STRING_BASE,
};
pub use table::{SPECS, UNITS};
pub use view3::{lookup3, vars3, Var3, TIME_VR};
