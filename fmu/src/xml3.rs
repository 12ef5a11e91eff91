//! The FMI 3.0 `modelDescription.xml`, generated from the same variable
//! table as the FMI 2.0 one ([`crate::xml`]), through its FMI 3 view
//! ([`var::vars3`]): one variable per row, the per-gate rows as arrays of
//! [`var::GATES`] elements (`<Dimension start="18"/>`), FMI 3 types
//! (`Float64`, `Int32`, `UInt64`, `Enumeration`, `Boolean`, `String`) and the
//! independent variable `time`.
//!
//! The `instantiationToken` is the hash of this description written with a
//! placeholder token ([`identity::guid_of`]); the binary carries the token of
//! the committed `modelDescription/fmi3/modelDescription.xml`
//! ([`identity::INSTANTIATION_TOKEN`]) and a test fails when the two differ.
//! Element order follows the FMI 3.0 XSD (fmpy validates against it).

use crate::identity::{self, GUID_PLACEHOLDER, MODEL_IDENTIFIER};
use crate::variables::{self as var, Causality, Fmi3Type, Start, Var3, SPECS, TIME_VR, UNITS};
use crate::xml::{
    bounds, causality, escape, initial, log_categories_and_experiment, provenance, start_text, unit_definitions,
    variability,
};
use std::fmt::Write;

/// The value references of the rows in `ids`, space-separated.
fn vrs_of(ids: &[var::Id]) -> String {
    let v: Vec<String> = var::vars3().filter(|x| ids.contains(&x.spec.id)).map(|x| x.vr.to_string()).collect();
    v.join(" ")
}

/// The start value(s) of a variable: one number, or one per array element.
fn start_of(x: &Var3) -> Option<String> {
    if matches!(x.spec.start, Start::None | Start::Text(_)) {
        return None;
    }
    let elems: Vec<String> = var::scalars()
        .iter()
        .filter(|s| s.spec.id == x.spec.id)
        .map(|s| start_text(s.spec.ty, s.start.expect("a row with a start has one per element")))
        .collect();
    Some(elems.join(" "))
}

/// The `Float64Type` of unit `name` ([`var::Unit::type_name`]); the unit
/// itself when the table lacks it (a test of the table fails then).
fn unit_type(name: &'static str) -> &'static str {
    UNITS.iter().find(|u| u.name == name).map_or(name, |u| u.type_name)
}

fn variable(w: &mut String, x: &Var3) {
    let spec = x.spec;
    let ty = x.ty();
    let mut a = String::new();
    let _ = write!(
        a,
        r#" name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        escape(spec.name),
        x.vr,
        escape(spec.description),
        causality(spec.causality),
        variability(spec.variability)
    );
    a.push_str(initial(spec.causality));
    if let Fmi3Type::Enumeration(e) = ty {
        let _ = write!(a, r#" declaredType="{}""#, e.name());
    }
    if ty == Fmi3Type::Float64 {
        if let Some(u) = spec.unit {
            let _ = write!(a, r#" declaredType="{}""#, unit_type(u));
        }
    }
    bounds(&mut a, spec);
    if let Some(s) = start_of(x) {
        let _ = write!(a, r#" start="{s}""#);
    }
    let tag = ty.name();
    if let Start::Text(t) = spec.start {
        // FMI 3.0 gives a String's start as a child element.
        let _ = writeln!(w, "    <{tag}{a}>");
        let _ = writeln!(w, r#"      <Start value="{}"/>"#, escape(t));
        let _ = writeln!(w, "    </{tag}>");
    } else if spec.count == 1 {
        let _ = writeln!(w, "    <{tag}{a}/>");
    } else {
        let _ = writeln!(w, "    <{tag}{a}>");
        let _ = writeln!(w, r#"      <Dimension start="{}"/>"#, spec.count);
        let _ = writeln!(w, "    </{tag}>");
    }
}

fn body(token: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="{}" modelName="{MODEL_IDENTIFIER}" instantiationToken="{token}" description="Buoyant airborne wind energy turbine: wind profile at the range gates in, altitude and power out; external setpoint or internal MPC altitude controller (METHOD.md)" version="{}" {} variableNamingConvention="structured">"#,
        identity::FMI3_VERSION.to_string_lossy(),
        env!("CARGO_PKG_VERSION"),
        provenance()
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
    );
    unit_definitions(w);
    let _ = writeln!(w, "  <TypeDefinitions>");
    for u in UNITS {
        let _ = writeln!(
            w,
            r#"    <Float64Type name="{}" quantity="{}" unit="{}"/>"#,
            u.type_name,
            u.quantity,
            escape(u.name)
        );
    }
    for e in var::EnumType::ALL {
        let _ = writeln!(w, r#"    <EnumerationType name="{}">"#, e.name());
        for (v, n, d) in e.items() {
            let _ = writeln!(w, r#"      <Item name="{n}" value="{v}" description="{}"/>"#, escape(d));
        }
        let _ = writeln!(w, "    </EnumerationType>");
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
    log_categories_and_experiment(w, |d| d.replace("fmi2", "fmi3"));
    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{TIME_VR}" description="Simulation time: the current communication point" causality="independent" variability="continuous" declaredType="{}"/>"#,
        unit_type("s")
    );
    for x in var::vars3() {
        variable(w, &x);
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<Var3> = var::vars3().filter(|x| x.spec.causality == Causality::Output).collect();
    // As in FMI 2.0: outputs change only in fmi3DoStep, so none depends
    // directly on a known at the same communication point.
    for x in &outputs {
        let _ = writeln!(w, r#"    <Output valueReference="{}" dependencies=""/>"#, x.vr);
    }
    // Every output is initial="calculated", so every output is an initial
    // unknown, depending on the knowns the table names.
    for x in &outputs {
        let _ = writeln!(
            w,
            r#"    <InitialUnknown valueReference="{}" dependencies="{}"/>"#,
            x.vr,
            vrs_of(x.spec.initial_deps)
        );
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The instantiation token of the FMI 3.0 description as generated now;
/// equal to the binary's [`identity::INSTANTIATION_TOKEN`] unless the
/// committed description is stale.
pub fn instantiation_token() -> &'static str {
    static CELL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    CELL.get_or_init(|| identity::guid_of(&body(GUID_PLACEHOLDER)))
}

/// The complete FMI 3.0 `modelDescription.xml`.
pub fn model_description() -> String {
    body(instantiation_token())
}

/// The FMI 3.0 interface of the documentation page: how the FMI 2.0 names
/// of [`crate::xml::documentation_html`] map to FMI 3.0.
pub fn documentation_html() -> String {
    let mut h = String::new();
    let w = &mut h;
    let _ = writeln!(w, "<h2>FMI 3.0 interface</h2>");
    let _ = writeln!(
        w,
        "<p>The FMI 3.0 FMU (instantiation token <code>{}</code>) has the same model, variables and limits as the FMI 2.0 one described on this page; only the interface differs. Each per-gate row is one array variable of {} elements whose value reference is its first element's; <code>sensor</code>, <code>controller</code> and <code>motion</code> are Enumerations (read and set with <code>fmi3GetInt64</code>/<code>fmi3SetInt64</code>), <code>horizon</code> and <code>samples</code> Int32, <code>moves</code> and <code>interval</code> UInt64, <code>power_table</code> a String (<code>fmi3GetString</code>/<code>fmi3SetString</code>; a relative name is looked for inside the <code>resourcePath</code> given to <code>fmi3InstantiateCoSimulation</code>), and <code>time</code> (value reference {TIME_VR}) is the independent variable. The function names above read as their FMI 3.0 counterparts: <code>fmi2SetReal</code> is <code>fmi3SetFloat64</code>, <code>fmi2SetupExperiment</code> plus <code>fmi2EnterInitializationMode</code> is <code>fmi3EnterInitializationMode</code>, <code>fmi2DeSerializeFMUstate</code> is <code>fmi3DeserializeFMUState</code>, StepComplete is StepMode. A getter or setter whose <code>nValues</code> differs from the number of elements of its value references fails with <code>fmi3Error</code>. No event mode, clocks, intermediate update or derivatives: those functions return <code>fmi3Error</code> with a message.</p>",
        instantiation_token(),
        var::GATES
    );
    let _ = writeln!(w, "<table><tr><th>name</th><th>value reference</th><th>FMI 3 type</th><th>elements</th></tr>");
    for x in var::vars3() {
        let _ = writeln!(
            w,
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(x.spec.name),
            x.vr,
            x.ty().name(),
            x.spec.count
        );
    }
    let _ = writeln!(w, "</table>");
    debug_assert_eq!(var::vars3().count(), SPECS.len());
    h
}

/// `documentation/index.html` of the FMI 3.0 FMU: the FMI 2.0 page (same
/// model, variables and limits) with the FMI 3.0 interface section.
pub fn documentation_page() -> String {
    let page = crate::xml::documentation_html();
    let end = "</body></html>";
    let body = page.strip_suffix(&format!("{end}\n")).or_else(|| page.strip_suffix(end)).unwrap_or(&page);
    format!("{body}{}{end}\n", documentation_html())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::xml::tests::{assert_committed, assert_stamp};

    #[test]
    fn the_binary_carries_the_token_of_the_generated_description() {
        assert_stamp("FMI 3 model description's token", identity::INSTANTIATION_TOKEN, instantiation_token());
    }

    #[test]
    fn committed_fmi3_model_description_is_current() {
        assert_committed("modelDescription/fmi3/modelDescription.xml", &model_description());
    }

    #[test]
    fn arrays_and_types_come_from_the_table() {
        let md = model_description();
        for (tag, name) in [
            ("Float64", "wind"),
            ("Float64", "gate_height"),
            ("Float64", "reading"),
            ("Float64", "forecast_mean"),
            ("Float64", "forecast_std"),
            ("Boolean", "observed"),
        ] {
            let open = format!(r#"<{tag} name="{name}" "#);
            let at = md.find(&open).unwrap_or_else(|| panic!("no {open}"));
            let rest = &md[at..];
            let close = rest.find(&format!("</{tag}>")).expect("an array element has a body");
            assert!(rest[..close].contains(r#"<Dimension start="18"/>"#), "{name} is not an 18-element array");
        }
        assert!(md.contains(r#"start="150 200 250 300"#), "gate_height's start is one value per gate");
        assert!(md.contains(r#"<Enumeration name="controller" "#) && md.contains(r#"declaredType="Controller""#));
        assert!(md.contains(r#"<UInt64 name="moves" "#) && md.contains(r#"<Int32 name="horizon" "#));
        assert_eq!(md.matches(r#"causality="independent""#).count(), 1);
        assert!(!md.contains("wind[1]"), "no scalar per gate in FMI 3");
        assert!(!md.contains(GUID_PLACEHOLDER));
        // units through declared types only (the Reference FMUs' way, which
        // the Rust `fmi` crate's reader needs): one Float64Type per unit,
        // no unit attribute on a variable
        let types = md.matches("<Float64Type ").count();
        assert_eq!(types, UNITS.len());
        assert_eq!(md.matches(" unit=").count(), types, "a unit attribute outside a Float64Type");
        assert!(md.contains(r#"<Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>"#));
        let wind = &md[md.find(r#"<Float64 name="wind" "#).expect("wind")..];
        assert!(wind[..wind.find('>').expect("a tag")].contains(r#"declaredType="Velocity""#));
        let mut names: Vec<&str> = UNITS.iter().map(|u| u.type_name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), UNITS.len(), "two units share a type name");
        assert_ne!(instantiation_token(), crate::xml::guid());
    }

    #[test]
    fn the_documentation_page_has_both_interfaces() {
        let h = documentation_page();
        assert!(h.contains("FMI 3.0 interface") && h.contains("Limits and failure behaviour"));
        assert!(h.trim_end().ends_with("</body></html>") && h.matches("</body>").count() == 1);
    }
}
