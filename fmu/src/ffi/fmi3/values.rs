//! Values: a value reference names one variable of the FMI 3 view of the
//! variable table ([`var::lookup3`]), a per-gate row being one array; the
//! accessor must match its type, and `nValues` the elements the value
//! references hold (checked before anything is read or written). The
//! shared bodies of the getters and setters.

use super::types::{fmi3Status, fmi3ValueReference};
use crate::ffi::instance::Instance;
use crate::ffi::{slice, slice_mut};
use crate::model::{Model, ModelError};
use crate::variables::{self as var, Fmi3Type, TIME_VR};
use fmi3Status::fmi3OK;

/// The accessor families of FMI 3.0 this FMU has variables for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Access {
    Float64,
    Int32,
    /// Also the Enumerations.
    Int64,
    UInt64,
    Boolean,
    String,
}

impl Access {
    fn of(t: Fmi3Type) -> Access {
        match t {
            Fmi3Type::Float64 => Access::Float64,
            Fmi3Type::Int32 => Access::Int32,
            Fmi3Type::UInt64 => Access::UInt64,
            Fmi3Type::Enumeration(_) => Access::Int64,
            Fmi3Type::Boolean => Access::Boolean,
            Fmi3Type::String => Access::String,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Access::Float64 => "Float64",
            Access::Int32 => "Int32",
            Access::Int64 => "Int64",
            Access::UInt64 => "UInt64",
            Access::Boolean => "Boolean",
            Access::String => "String",
        }
    }
}

/// The store slots `(first, count)` of value reference `r` for an accessor
/// of `access`, or why not.
fn resolve(r: u32, access: Access) -> Result<(u32, usize), String> {
    if r == TIME_VR {
        return if access == Access::Float64 {
            Ok((TIME_VR, 1))
        } else {
            Err(format!("value reference {r} is `time`, a Float64 variable: use fmi3GetFloat64"))
        };
    }
    let v = var::lookup3(r).ok_or_else(|| format!("unknown value reference {r}"))?;
    let want = Access::of(v.ty());
    if want != access {
        return Err(format!(
            "value reference {r} is `{}`, a {} variable: use fmi3Get{}/fmi3Set{}",
            v.spec.name,
            v.ty().name(),
            want.name(),
            want.name()
        ));
    }
    Ok((r, v.spec.count))
}

/// Every `(first, count)` of `vrs`, after checking that their elements
/// add up to `n_values`.
pub(super) fn resolve_all(vrs: &[u32], access: Access, n_values: usize) -> Result<Vec<(u32, usize)>, String> {
    let slots = vrs.iter().map(|&r| resolve(r, access)).collect::<Result<Vec<_>, _>>()?;
    let total: usize = slots.iter().map(|&(_, n)| n).sum();
    if total != n_values {
        return Err(format!(
            "nValues = {n_values}, but the {} value reference(s) given hold {total} value(s)",
            vrs.len()
        ));
    }
    Ok(slots)
}

/// Shared body of the getters: every element of every value reference, in order.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements, `values` NULL or to `n_values`.
pub(super) unsafe fn get3<T>(
    i: &mut Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    access: Access,
    f: impl Fn(&Model, u32) -> Result<T, ModelError>,
) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    let slots = resolve_all(vrs, access, n_values)?;
    // SAFETY: contract of this function.
    let out = unsafe { slice_mut(values, n_values, "values") }?;
    let mut k = 0;
    for (first, count) in slots {
        for j in 0..count as u32 {
            out[k] = f(&i.model, first + j).map_err(|e| e.0)?;
            k += 1;
        }
    }
    Ok(fmi3OK)
}

/// Shared body of the setters: every element of every value reference, in order.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements, `values` NULL or to `n_values`.
pub(super) unsafe fn set3<T: Copy>(
    i: &mut Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    access: Access,
    f: impl Fn(&mut Model, u32, T) -> Result<(), ModelError>,
) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    let slots = resolve_all(vrs, access, n_values)?;
    if slots.iter().any(|&(first, _)| first == TIME_VR) {
        return Err("`time` is the independent variable and cannot be set".into());
    }
    // SAFETY: contract of this function.
    let values = unsafe { slice(values, n_values, "values") }?;
    let mut k = 0;
    for (first, count) in slots {
        for j in 0..count as u32 {
            f(&mut i.model, first + j, values[k]).map_err(|e| e.0)?;
            k += 1;
        }
    }
    Ok(fmi3OK)
}

/// Shared body of the accessors of types this FMU has no variables of
/// (`Float32`, the small integers, `String`, `Binary`, `Clock`): only the
/// empty call succeeds.
///
/// # Safety
/// `vr` must be NULL or point to `nvr` elements.
pub(super) unsafe fn none_of(
    vr: *const fmi3ValueReference,
    nvr: usize,
    n_values: usize,
    ty: &str,
) -> Result<fmi3Status, String> {
    // SAFETY: contract of this function.
    let vrs = unsafe { slice(vr, nvr, "valueReferences") }?;
    if let Some(r) = vrs.first() {
        return Err(format!("unknown value reference {r}: this FMU has no {ty} variables"));
    }
    if n_values != 0 {
        return Err(format!("nValues = {n_values}, but no value reference was given"));
    }
    Ok(fmi3OK)
}

pub(super) fn to_i32(r: u32, x: i64) -> Result<i32, ModelError> {
    i32::try_from(x).map_err(|_| ModelError(format!("value reference {r}: {x} is outside the range of this variable")))
}

pub(super) fn to_u64(r: u32, x: i32) -> Result<u64, ModelError> {
    u64::try_from(x).map_err(|_| ModelError(format!("value reference {r}: count {x} is negative (internal error)")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn value_references_resolve_to_arrays_of_the_table_and_check_the_type() {
        use var::{vr, Id, GATES};
        assert_eq!(resolve(vr(Id::Wind, 0), Access::Float64), Ok((vr(Id::Wind, 0), GATES)));
        assert_eq!(resolve(TIME_VR, Access::Float64), Ok((TIME_VR, 1)));
        assert!(resolve(vr(Id::Wind, 1), Access::Float64).unwrap_err().contains("unknown value reference"));
        assert!(resolve(vr(Id::Sensor, 0), Access::Int32).unwrap_err().contains("use fmi3GetInt64"));
        assert!(resolve(vr(Id::Moves, 0), Access::Int64).unwrap_err().contains("UInt64"));
        let e = resolve_all(&[vr(Id::Wind, 0), vr(Id::Setpoint, 0)], Access::Float64, 18).unwrap_err();
        assert!(e.contains("nValues = 18") && e.contains("hold 19"), "{e}");
    }
}
