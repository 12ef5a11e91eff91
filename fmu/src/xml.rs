//! `modelDescription.xml` and `documentation/index.html`, generated from the
//! variable table.
//!
//! The GUID is a hash of the model description itself (with the GUID left
//! out, [`identity::guid_of`]), so that it changes whenever the interface
//! does; the binary carries the GUID of the committed description
//! ([`identity::GUID`]), and a test fails when the two differ. Element order
//! follows the FMI 2.0 XSD (fmpy validates against it). Nothing in the FMU
//! depends on this module; the tools and the tests do.

use crate::identity::{self, AUTHOR, COPYRIGHT, GUID_PLACEHOLDER, LICENSE, LOG_CATEGORIES, MODEL_IDENTIFIER};
use crate::variables::{self as var, Causality, Scalar, Spec, Ty, Variability, SPECS, UNITS};
use std::fmt::Write;

/// Length of 62 days (s): the default experiment's stop time.
pub const DEFAULT_STOP_S: f64 = 62.0 * 86400.0;

/// Escapes `&`, `<`, `>` and `"` for XML and HTML attribute values and text.
pub fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            _ => o.push(c),
        }
    }
    o
}

/// Shortest decimal form that reads back as the same `f64`.
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}").trim_end_matches(".0").to_string()
}

/// A start value as both descriptions write it: `true` or `false` for a
/// Boolean (its start is 1 or 0 in the table), else [`num`].
pub(crate) fn start_text(ty: Ty, x: f64) -> String {
    match ty {
        Ty::Boolean => (x != 0.0).to_string(),
        _ => num(x),
    }
}

pub(crate) fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// The `initial` attribute of a variable of causality `c` (with its
/// leading space; none for an input): both descriptions' rule.
pub(crate) fn initial(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => r#" initial="exact""#,
        Causality::Output => r#" initial="calculated""#,
        Causality::Input => "",
    }
}

/// The `min` and `max` attributes of a row's variables, as both
/// descriptions write them (a Boolean has none).
pub(crate) fn bounds(a: &mut String, spec: &Spec) {
    if spec.ty != Ty::Boolean {
        if let Some(m) = spec.min {
            let _ = write!(a, r#" min="{}""#, num(m));
        }
        if let Some(m) = spec.max {
            let _ = write!(a, r#" max="{}""#, num(m));
        }
    }
}

/// `UnitDefinitions`, the same in both descriptions.
pub(crate) fn unit_definitions(w: &mut String) {
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in UNITS {
        let mut base = String::new();
        for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s)] {
            if e != 0 {
                let _ = write!(base, r#" {name}="{e}""#);
            }
        }
        if u.factor != 1.0 {
            let _ = write!(base, r#" factor="{}""#, num(u.factor));
        }
        let _ = writeln!(w, r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#, escape(u.name));
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
}

/// `LogCategories`, each description through `describe` (FMI 3.0 names its
/// own functions), then the `DefaultExperiment`: the same in both
/// descriptions.
pub(crate) fn log_categories_and_experiment(w: &mut String, describe: impl Fn(&str) -> String) {
    let _ = writeln!(w, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(w, r#"    <Category name="{name}" description="{}"/>"#, escape(&describe(d)));
    }
    let _ = writeln!(w, "  </LogCategories>");
    let _ = writeln!(w, r#"  <DefaultExperiment startTime="0" stopTime="{}" stepSize="1800"/>"#, num(DEFAULT_STOP_S));
}

/// 1-based index in `ModelVariables` of every scalar of the rows in `ids`.
fn indices_of(ids: &[var::Id]) -> Vec<usize> {
    var::scalars().iter().enumerate().filter(|(_, s)| ids.contains(&s.spec.id)).map(|(p, _)| p + 1).collect()
}

/// The attributes `author`, `copyright`, `license` and `generationTool`
/// of both descriptions' root element. `generationDateAndTime` is not among
/// them: the packager adds it ([`with_generation_date`]), so that the
/// committed descriptions, their GUID and the binary do not change with
/// every commit.
pub(crate) fn provenance() -> String {
    format!(
        r#"author="{}" copyright="{}" license="{}" generationTool="awe-fmu {}""#,
        escape(AUTHOR),
        escape(COPYRIGHT),
        escape(LICENSE),
        env!("CARGO_PKG_VERSION")
    )
}

/// `generationDateAndTime` when neither `SOURCE_DATE_EPOCH` nor the commit
/// date is known (a source tree without git): 2026-01-01T00:00:00Z, fixed,
/// so that such builds are reproducible too.
pub const FALLBACK_GENERATION_EPOCH_S: i64 = 1_767_225_600;

/// `generationDateAndTime` of `epoch_s` (seconds since 1970-01-01 UTC):
/// ISO 8601 UTC, `2026-01-01T00:00:00Z`.
pub fn generation_date(epoch_s: i64) -> String {
    planner::record::format_iso(epoch_s as f64)
}

/// The model description `md` (either version, as generated) with
/// `generationDateAndTime` set to `epoch_s` (seconds since 1970-01-01 UTC)
/// as ISO 8601 UTC, right after `generationTool`: what the packager writes
/// into the FMU. The date is the commit's (or `SOURCE_DATE_EPOCH`), so two
/// packagings of one commit are identical.
pub fn with_generation_date(md: &str, epoch_s: i64) -> String {
    let key = r#"generationTool=""#;
    let Some(at) = md.find(key).map(|i| i + key.len()) else { return md.to_string() };
    let end = at + md[at..].find('"').map_or(0, |n| n + 1);
    let date = generation_date(epoch_s);
    format!(r#"{} generationDateAndTime="{date}"{}"#, &md[..end], &md[end..])
}

fn body(guid: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="{}" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="Buoyant airborne wind energy turbine: wind at the range gates in, altitude and power out; external setpoint or internal MPC altitude controller (METHOD.md)" version="{}" {} variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        identity::FMI_VERSION.to_string_lossy(),
        env!("CARGO_PKG_VERSION"),
        provenance()
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    unit_definitions(w);
    let _ = writeln!(w, "  <TypeDefinitions>");
    for e in var::EnumType::ALL {
        let _ = writeln!(w, r#"    <SimpleType name="{}">"#, e.name());
        let _ = writeln!(w, "      <Enumeration>");
        for (v, n, d) in e.items() {
            let _ = writeln!(w, r#"        <Item name="{n}" value="{v}" description="{}"/>"#, escape(d));
        }
        let _ = writeln!(w, "      </Enumeration>");
        let _ = writeln!(w, "    </SimpleType>");
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
    log_categories_and_experiment(w, |d| d.to_string());
    let _ = writeln!(w, "  <ModelVariables>");
    for (p, s) in var::scalars().iter().enumerate() {
        let _ = writeln!(w, "    <!-- {} -->", p + 1);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{}>"#,
            escape(&s.name),
            s.vr,
            escape(&s.description),
            causality(s.spec.causality),
            variability(s.spec.variability),
            initial(s.spec.causality)
        );
        let _ = writeln!(w, "      {}", type_element(s));
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<(usize, &Scalar)> =
        var::scalars().iter().enumerate().filter(|(_, s)| s.spec.causality == Causality::Output).collect();
    // Outputs change only in fmi2DoStep: setting an input does not change
    // any output at the same communication point, so none depends directly
    // on a known (empty dependency lists).
    let _ = writeln!(w, "    <Outputs>");
    for (p, _) in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{}" dependencies=""/>"#, p + 1);
    }
    let _ = writeln!(w, "    </Outputs>");
    // Every output is initial="calculated", so every output is an initial
    // unknown; its initial value depends on the knowns named in the table.
    let _ = writeln!(w, "    <InitialUnknowns>");
    for (p, s) in &outputs {
        let deps: Vec<String> = indices_of(s.spec.initial_deps).iter().map(|i| i.to_string()).collect();
        let _ = writeln!(w, r#"      <Unknown index="{}" dependencies="{}"/>"#, p + 1, deps.join(" "));
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

fn type_element(s: &Scalar) -> String {
    let mut a = String::new();
    match s.spec.ty {
        Ty::Real => {
            if let Some(u) = s.spec.unit {
                let _ = write!(a, r#" unit="{}""#, escape(u));
            }
        }
        Ty::Enum(e) => {
            let _ = write!(a, r#" declaredType="{}""#, e.name());
        }
        Ty::Integer | Ty::Count | Ty::Boolean | Ty::String => {}
    }
    bounds(&mut a, s.spec);
    if let Some(x) = s.start {
        let _ = write!(a, r#" start="{}""#, start_text(s.spec.ty, x));
    }
    if let Some(t) = s.text {
        let _ = write!(a, r#" start="{}""#, escape(t));
    }
    let tag = match s.spec.ty {
        Ty::Real => "Real",
        Ty::Integer | Ty::Count => "Integer",
        Ty::Enum(_) => "Enumeration",
        Ty::Boolean => "Boolean",
        Ty::String => "String",
    };
    format!("<{tag}{a}/>")
}

/// The GUID of the model description as generated now
/// ([`identity::guid_of`] the description with a placeholder GUID); equal to
/// the binary's [`identity::GUID`] unless the committed description is stale.
pub fn guid() -> &'static str {
    static CELL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    CELL.get_or_init(|| identity::guid_of(&body(GUID_PLACEHOLDER)))
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    body(guid())
}

/// `documentation/index.html`: variables, parameters and semantics.
pub fn documentation_html() -> String {
    let mut h = String::new();
    let w = &mut h;
    let _ = writeln!(
        w,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{MODEL_IDENTIFIER}</title>\n<style>body{{font-family:sans-serif;max-width:72em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}}</style></head><body>"
    );
    let _ = writeln!(w, "<h1>{MODEL_IDENTIFIER} (FMI 2.0 Co-Simulation)</h1>");
    let _ = writeln!(w, "<p>GUID <code>{}</code>, generated by awe-fmu {}.</p>", guid(), env!("CARGO_PKG_VERSION"));
    let _ = writeln!(w, "{}", SEMANTICS_HTML);
    let _ = writeln!(w, "{}", limits_html());
    for (title, c) in
        [("Parameters", Causality::Parameter), ("Inputs", Causality::Input), ("Outputs", Causality::Output)]
    {
        let _ = writeln!(w, "<h2>{title}</h2>\n<table><tr><th>name</th><th>vr</th><th>type</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>");
        for spec in SPECS.iter().filter(|s| s.causality == c) {
            let first = var::scalars().iter().find(|s| s.spec.id == spec.id).expect("row has scalars");
            let name =
                if spec.count == 1 { spec.name.to_string() } else { format!("{}[1..{}]", spec.name, spec.count) };
            let vr = if spec.count == 1 {
                first.vr.to_string()
            } else {
                format!("{}..{}", first.vr, first.vr + spec.count as u32 - 1)
            };
            let ty = match spec.ty {
                Ty::Real => "Real".to_string(),
                Ty::Integer | Ty::Count => "Integer".to_string(),
                Ty::Boolean => "Boolean".to_string(),
                Ty::String => "String".to_string(),
                Ty::Enum(e) => {
                    let items: Vec<String> = e.items().iter().map(|(v, n, _)| format!("{v}={n}")).collect();
                    format!("Enumeration {} ({})", e.name(), items.join(", "))
                }
            };
            let start = match spec.start {
                var::Start::Gates { first, spacing } => {
                    format!(
                        "{}, {}, ..., {}",
                        num(first),
                        num(first + spacing),
                        num(first + spacing * (spec.count - 1) as f64)
                    )
                }
                var::Start::Text(t) => format!("\"{t}\""),
                _ => first.start.map(|x| start_text(spec.ty, x)).unwrap_or_default(),
            };
            let _ = writeln!(
                w,
                "<tr><td><code>{}</code></td><td>{vr}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(&name),
                escape(&ty),
                variability(spec.variability),
                escape(spec.unit.unwrap_or("")),
                escape(&start),
                spec.min.map(num).unwrap_or_default(),
                spec.max.map(num).unwrap_or_default(),
                escape(spec.description)
            );
        }
        let _ = writeln!(w, "</table>");
    }
    let _ = writeln!(w, "</body></html>");
    h
}

/// The limits and the failure behaviour, with the numbers from the code.
fn limits_html() -> String {
    use crate::model::{
        MAX_ENERGY_KWH, MAX_STATE_LEN, MAX_STEP_INTERVALS, MAX_TIME_OVER_TAU, STATE_LEN, STATE_VERSION,
    };
    use crate::variables::MAX_STRING_BYTES;
    use planner::config::limits::*;
    format!(
        r#"<h2>Limits and failure behaviour</h2>
<p>An FMU runs inside its importer's process, so it never aborts, hangs, panics across the C ABI or leaks. Everything refused below returns <code>fmi2Error</code> after logging (category <code>logStatusError</code>, always on) a message that starts with the function's name and names what was refused.</p>
<table><tr><th>what</th><th>limit</th><th>refused by</th></tr>
<tr><td>parameters</td><td>the min/max of the tables below (taken from the planner's shared limits: altitude &le; {alt} m, tau in [{tau0}, {tau1}] s, r_max &le; {rmax} km/min, v_r and v_cap &le; {v} m/s, k1, k2, k3 &le; {k:e}, horizon &le; {hor}, samples &le; {smp}, sigma_hh and sigma_tt in [0, {sig}] m2/s2 and sigma_ht in [-{sig}, {sig}] m2/s2: <code>MAX_SIGMA</code> = MAX_SPEED_M_S<sup>2</sup>), enumeration items; together: the planner's <code>Params::validate</code>, at most {gates} operating gates and horizon &times; gates &times; samples &le; {fc} forecast values per epoch (<code>Params::check_work</code>), a positive semidefinite Sigma (|sigma_ht| &le; sqrt(sigma_hh sigma_tt), <code>check_sigma</code>)</td><td><code>fmi2SetReal</code>/<code>fmi2SetInteger</code> (single values), <code>fmi2ExitInitializationMode</code> (together)</td></tr>
<tr><td><code>power_table</code></td><td>a text of at most {msb} bytes (empty: the paper's power model; an absolute path is read as given; a relative name, without <code>..</code>, names a file inside the FMU's <code>resources</code> folder and may not resolve outside it through a symbolic link); the file a regular file of at most {tb} bytes (a FIFO, a device or a directory is refused before it is opened), CSV as METHOD.md section 12 specifies (header <code>v_m_s</code> then heights strictly increasing, speeds strictly increasing and &ge; 0, at least two speeds, at most {ts} speeds and {th} heights, finite powers within &plusmn;{tp:e} kW); the message names the file, the line and the column</td><td><code>fmi2SetString</code> (the text), <code>fmi2ExitInitializationMode</code> (the file)</td></tr>
<tr><td>wind inputs</td><td>finite, in [0, {v}] m/s</td><td><code>fmi2SetReal</code></td></tr>
<tr><td>times</td><td>finite; stop after start; every time t (start, stop, the end of each step) within |t| &le; {tt:e} tau, so that the time tolerance 1e-9 (1 + |t|) stays below tau/100</td><td><code>fmi2SetupExperiment</code>, <code>fmi2ExitInitializationMode</code>, <code>fmi2DoStep</code></td></tr>
<tr><td>one communication step</td><td>finite, &gt; 0, not past the stop time, and spanning at most {msi} planning intervals (<code>MAX_STEP_INTERVALS</code>: each interval end runs one planning epoch); with an internal controller, at most {work} work units per step (<code>MAX_STEP_WORK</code>: epochs &times; horizon &times; gates &times; (samples + {cell}), about 1-2 s), the message giving the longest step that fits; checked before any work</td><td><code>fmi2DoStep</code></td></tr>
<tr><td>outputs</td><td>finite after every <code>fmi2OK</code>: a step that would leave a non-finite output fails with an internal error instead</td><td><code>fmi2DoStep</code></td></tr>
<tr><td>FMU states</td><td>version {ver}, {len} bytes with an empty <code>power_table</code> and at most {maxlen} with one (the text and the table file's bytes as read at initialization, inside the checksummed payload): magic, version, length and a CRC-32 (IEEE) of the payload, checked before anything else is read; then the GUID, the machine state (only Instantiated, InitializationMode, StepComplete or Terminated, consistent with the model's phase), booleans 0 or 1, every parameter and input as the setters and <code>fmi2ExitInitializationMode</code> check them, finite times with start &le; time &le; stop, the time inside the interval its count k and tau give, gate indices among the operating gates, winds in [0, {v}] m/s, finite energies of magnitude &le; {e:e} kWh, consistent counts, every length within its limit and the bytes left, the power table parsed and checked as its file was</td><td><code>fmi2DeSerializeFMUstate</code> (and <code>fmi2SetFMUstate</code>)</td></tr>
</table>
<ul>
<li>After a refused call the instance is Terminated (only <code>fmi2Reset</code>, <code>fmi2FreeInstance</code>, the getters and the FMU-state functions remain allowed), except for the FMU-state functions: a refused state leaves the instance exactly as it was, in its state, and the simulation can go on.</li>
<li>A call outside a function's allowed states logs "Illegal call sequence" and returns <code>fmi2Error</code>. <code>fmi2FreeInstance</code> is allowed in every state and always frees the instance and its FMU states.</li>
<li>A move beyond <code>r_max tau</code> asked by the external setpoint completes with <code>fmi2Warning</code>.</li>
<li>Callbacks: a call on an instance from inside its own logger (which the standard forbids) returns <code>fmi2Error</code> without touching it; <code>fmi2FreeInstance</code> from there is deferred until the call that logs returns, and the instance logs nothing after it.</li>
</ul>"#,
        alt = MAX_ALTITUDE_M,
        tau0 = TAU_S.0,
        tau1 = TAU_S.1,
        rmax = MAX_R_MAX,
        v = MAX_SPEED_M_S,
        k = MAX_K,
        hor = MAX_HORIZON,
        smp = MAX_SAMPLES,
        gates = MAX_GATES,
        fc = MAX_FORECAST_VALUES,
        sig = MAX_SIGMA,
        work = MAX_STEP_WORK,
        cell = EPOCH_CELL_SAMPLES,
        tt = MAX_TIME_OVER_TAU,
        msi = MAX_STEP_INTERVALS,
        ver = STATE_VERSION,
        len = STATE_LEN,
        maxlen = MAX_STATE_LEN,
        msb = MAX_STRING_BYTES,
        tb = MAX_TABLE_BYTES,
        ts = MAX_TABLE_SPEEDS,
        th = MAX_TABLE_HEIGHTS,
        tp = MAX_TABLE_POWER_KW,
        e = MAX_ENERGY_KWH,
    )
}

const SEMANTICS_HTML: &str = r#"<h2>Semantics</h2>
<ul>
<li>Time starts at the experiment's start time <i>t0</i>; interval <i>k</i> is [<i>t0 + k tau</i>, <i>t0 + (k+1) tau</i>). Interval 0 is the launch interval flown at <code>h_start</code>'s gate.</li>
<li><b>Inputs</b> <code>wind[i]</code> are the interval averages at <code>gate_height[i]</code>, held (zero-order) over each communication step. They have <code>variability="discrete"</code>, so fmpy's <code>simulate_fmu</code> holds them between input samples instead of interpolating, and steps to the sample times. A wind value that is negative or not finite is refused by <code>fmi2SetReal</code> with <code>fmi2Error</code>.</li>
<li>An interval starts at the first <code>fmi2DoStep</code> that reaches it: the external controller's <code>altitude_setpoint</code> set at that communication point (snapped to the nearest operating gate, ties lower; outside [<code>h_min</code>, <code>h_max</code>] is an error) becomes the interval's gate; a move larger than <code>r_max tau</code> is applied with <code>fmi2Warning</code>. The internal controllers fly the gate the planner chose when the previous interval completed.</li>
<li>An interval completes when a step reaches its end. Then the sensor readings (time averages of the inputs at the observed gates) are final, <code>forecast_mean</code>/<code>forecast_std</code> give the persistence forecast for the next interval, and the internal controller's decision appears as <code>planned_altitude</code>.</li>
<li><b>Step motion</b> (default): the altitude jumps at the start of the interval; <code>p1</code>, <code>p2</code>, <code>p3</code> are held at their interval values (<code>p3 = k3 v^2 |u|</code>), so any communication step that divides <code>tau</code> reproduces the season simulator exactly.</li>
<li><b>Ramp motion</b>: the altitude moves toward the gate at <code>r_max</code>; the hub wind is interpolated linearly between gates at the step's mid altitude; <code>p3 = k3 v^2 |dh/dt| tau</code> (dh/dt in km/s). Results converge as the step shrinks. Sensors observe relative to the interval's target gate.</li>
<li><b>Power table</b> (METHOD.md section 12): with <code>power_table</code> empty (the default) the generated power is the paper's <code>p1 = k1 min(v_r, v)^3</code>; with a file, <code>p1 = P_gen(v, h)</code> read from it (linear in v between rows, then in h between columns, the end row or column outside them; <code>k1</code> and <code>v_r</code> unused), and <code>p2</code>, <code>p3</code> as before. The file is read once, at <code>fmi2ExitInitializationMode</code>, and saved in FMU states, so that a restored state computes with the table it was saved with.</li>
<li><b>Export limit</b> (METHOD.md section 14): <code>export_limit</code> (kW) caps <code>p1 = min(P_gen, c)</code> of the next interval: the input is sampled at each planning epoch (the end of an interval; at <code>fmi2ExitInitializationMode</code> for the launch interval) and held over the interval that follows, and the internal controller plans that interval with it (with <code>cap_blind</code>, as if there were none). <code>+inf</code> or any value <code>&gt;= 1e30</code> is none (the default); a negative or NaN value is refused with <code>fmi2Error</code>. <code>curtailed_power = P_gen - p1</code>. The sampled cap is saved in FMU states.</li>
<li><b>Parameters</b> (limits below) are checked at <code>fmi2SetReal</code>/<code>fmi2SetInteger</code> against their declared min/max and enumeration items, and all together at <code>fmi2ExitInitializationMode</code> (the planner's own validation, strictly increasing gate heights, at least two gates within [<code>h_min</code>, <code>h_max</code>], <code>alpha</code> in (0, 1], a positive semidefinite Sigma); a refused value returns <code>fmi2Error</code> with a message naming it. The Sigma defaults are estimated from the planner's embedded default record, so an FMU at its defaults forecasts as <code>awe run</code> does.</li>
<li>The FMU reports power and energy, not the actualized power ratio of METHOD.md section 8: that ratio is a study metric (mean net power over the omniscient optimum's, <code>awe run --baseline omniscient</code>), and it is undefined (<code>null</code>, printed <code>n/a</code>) when the omniscient mean net power is not positive.</li>
<li>Outputs change only in <code>fmi2DoStep</code> and describe the last step; <code>energy</code> is cumulative net energy in kWh. Readings of unobserved gates are 0 with <code>observed[i] = false</code>.</li>
<li>FMU state: <code>fmi2GetFMUstate</code> and the serialized form are the same versioned, checksummed, pointer-free bytes, the FMI machine state included; they restore into any instance of this FMU (same GUID), also in another process.</li>
</ul>"#;

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    #[test]
    fn the_generation_date_goes_after_the_tool_in_either_version() {
        assert_eq!(generation_date(FALLBACK_GENERATION_EPOCH_S), "2026-01-01T00:00:00Z");
        assert_eq!(generation_date(1_404_172_800), "2014-07-01T00:00:00Z");
        for md in [model_description(), crate::xml3::model_description()] {
            assert!(!md.contains("generationDateAndTime"), "the committed descriptions carry no date");
            let dated = with_generation_date(&md, 1_404_172_800);
            let tool = format!(
                r#"generationTool="awe-fmu {}" generationDateAndTime="2014-07-01T00:00:00Z" "#,
                env!("CARGO_PKG_VERSION")
            );
            assert!(dated.contains(&tool), "{}", &dated[..400]);
            assert_eq!(dated.replace(r#" generationDateAndTime="2014-07-01T00:00:00Z""#, ""), md);
        }
        assert!(model_description()
            .contains(&format!(r#"author="{AUTHOR}" copyright="{COPYRIGHT}" license="MIT OR Apache-2.0""#)));
    }

    /// Fails when the binary's `stamp` (GUID or instantiation token) is not
    /// that of the description as generated now.
    pub(crate) fn assert_stamp(what: &str, binary: &str, generated: &str) {
        assert!(
            binary == generated,
            "the committed {what} {binary} is stale (now {generated}): run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`"
        );
    }

    /// Fails when the committed file `path` (from the repository's root) is
    /// not `generated`.
    pub(crate) fn assert_committed(path: &str, generated: &str) {
        let committed =
            std::fs::read_to_string(format!("{}/../{path}", env!("CARGO_MANIFEST_DIR"))).unwrap_or_default();
        assert!(committed == generated, "{path} is stale: run `cargo run -p awe-fmu-tools --bin awe-fmu-xml`");
    }

    #[test]
    fn the_binary_carries_the_guid_of_the_generated_description() {
        assert_stamp("model description's GUID", identity::GUID, guid());
    }

    #[test]
    fn committed_model_description_is_current() {
        assert_committed("modelDescription/modelDescription.xml", &model_description());
    }

    #[test]
    fn documentation_states_the_limits_from_the_code() {
        let h = documentation_html();
        for needle in [
            format!("at most {} planning intervals", crate::model::MAX_STEP_INTERVALS),
            format!("{} bytes with an empty <code>power_table</code>", crate::model::STATE_LEN),
            format!("at most {} with one", crate::model::MAX_STATE_LEN),
            format!("at most {} speeds", planner::config::limits::MAX_TABLE_SPEEDS),
            format!("horizon &le; {}", planner::config::limits::MAX_HORIZON),
            format!("at most {} work units per step", planner::config::limits::MAX_STEP_WORK),
            format!("sigma_ht in [-{0}, {0}]", planner::config::limits::MAX_SIGMA),
            "CRC-32".to_string(),
            "Illegal call sequence".to_string(),
            "not the actualized power ratio".to_string(),
        ] {
            assert!(h.contains(&needle), "documentation lacks `{needle}`");
        }
    }

    #[test]
    fn guid_is_stable_and_well_formed() {
        let g = guid();
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(num(1800.0), "1800");
        assert_eq!(num(0.0579), "0.0579");
        assert_eq!(num(5356800.0), "5356800");
        assert!(!model_description().contains(GUID_PLACEHOLDER));
    }
}
