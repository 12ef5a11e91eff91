<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AweTurbine" instantiationToken="{9bfbfe9c-60ab-3815-a3e6-2254d82dce01}" description="Buoyant airborne wind energy turbine: wind profile at the range gates in, altitude and power out; external setpoint or internal MPC altitude controller (METHOD.md)" version="0.1.0" author="The awe-altitude contributors" copyright="Copyright (c) 2026 the awe-altitude contributors" license="MIT OR Apache-2.0" generationTool="awe-fmu 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AweTurbine" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="km"><BaseUnit m="1" factor="1000"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="km/min"><BaseUnit m="1" s="-1" factor="16.666666666666668"/></Unit>
    <Unit name="m2/s2"><BaseUnit m="2" s="-2"/></Unit>
    <Unit name="kW"><BaseUnit kg="1" m="2" s="-3" factor="1000"/></Unit>
    <Unit name="kWh"><BaseUnit kg="1" m="2" s="-2" factor="3600000"/></Unit>
    <Unit name="kW.s3/m3"><BaseUnit kg="1" m="-1" factor="1000"/></Unit>
    <Unit name="kW.s2/m2"><BaseUnit kg="1" s="-1" factor="1000"/></Unit>
    <Unit name="kW.s2/(m2.km)"><BaseUnit kg="1" m="-1" s="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="LengthKm" quantity="Length" unit="km"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Velocity" quantity="Velocity" unit="m/s"/>
    <Float64Type name="VelocityKmPerMin" quantity="Velocity" unit="km/min"/>
    <Float64Type name="VelocityVariance" quantity="VelocityVariance" unit="m2/s2"/>
    <Float64Type name="Power" quantity="Power" unit="kW"/>
    <Float64Type name="Energy" quantity="Energy" unit="kWh"/>
    <Float64Type name="PowerPerCubicVelocity" quantity="PowerCoefficient" unit="kW.s3/m3"/>
    <Float64Type name="PowerPerSquaredVelocity" quantity="PowerCoefficient" unit="kW.s2/m2"/>
    <Float64Type name="PowerPerSquaredVelocityAndClimb" quantity="PowerCoefficient" unit="kW.s2/(m2.km)"/>
    <EnumerationType name="Sensor">
      <Item name="single" value="1" description="anemometer at the hub: observes the flown gate only"/>
      <Item name="multiple" value="2" description="sensors along the tether: observe every gate at or below the flown gate"/>
      <Item name="remote" value="3" description="ground profiler: observes every gate"/>
    </EnumerationType>
    <EnumerationType name="Controller">
      <Item name="external" value="1" description="the altitude follows the altitude_setpoint input"/>
      <Item name="expected_energy" value="2" description="internal MPC planner, expected-energy objective"/>
      <Item name="ucb" value="3" description="internal MPC planner, upper-confidence-bound objective at alpha"/>
      <Item name="probability_of_improvement" value="4" description="internal MPC planner, probability-of-improvement objective"/>
    </EnumerationType>
    <EnumerationType name="Motion">
      <Item name="step" value="1" description="the altitude jumps to its new gate at the start of the interval"/>
      <Item name="ramp" value="2" description="the altitude moves toward its target at r_max"/>
    </EnumerationType>
    <EnumerationType name="Forecast">
      <Item name="persistence" value="1" description="section 4: the nearest gate observed in the last interval"/>
      <Item name="memory" value="2" description="section 11.3: also every gate's last observation before it"/>
      <Item name="shear" value="3" description="section 13.1: the nearest reading extrapolated by the power law of exponent shear_exponent, with sigma_hh/ht/tt as Sigma_b"/>
      <Item name="gpkf" value="4" description="section 13.2: a Gaussian process over height around the climatology, filtered in time (the gp_* parameters)"/>
    </EnumerationType>
    <EnumerationType name="Kernel">
      <Item name="exponential" value="1" description="C_ij = q exp(-|h_i - h_j| / l_h)"/>
      <Item name="squared_exponential" value="2" description="C_ij = q exp(-(h_i - h_j)^2 / (2 l_h^2))"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization summary and other non-error events (debug logging)"/>
    <Category name="logStatusWarning" description="Calls that complete with fmi3Warning (always logged)"/>
    <Category name="logStatusError" description="Calls that fail with fmi3Error, with the reason (always logged)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5356800" stepSize="1800"/>
  <ModelVariables>
    <Float64 name="time" valueReference="3000" description="Simulation time: the current communication point" causality="independent" variability="continuous" declaredType="Time"/>
    <Float64 name="h_min" valueReference="0" description="Lowest operating altitude h_min" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="20000" start="150"/>
    <Float64 name="h_max" valueReference="1" description="Highest operating altitude h_max" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="20000" start="1000"/>
    <Float64 name="r_max" valueReference="2" description="Climb/descent rate limit r_max (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityKmPerMin" min="0" max="1" start="0.01"/>
    <Float64 name="tau" valueReference="3" description="Planning interval tau: wind inputs are averages over intervals of this length, epochs fall every tau" causality="parameter" variability="fixed" initial="exact" declaredType="Time" min="1" max="604800" start="1800"/>
    <Float64 name="v_r" valueReference="4" description="Rated wind speed v_r (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="0" max="120" start="12"/>
    <Float64 name="k1" valueReference="5" description="Generation constant k1 of p1 = k1 min(v_r, v)^3" causality="parameter" variability="fixed" initial="exact" declaredType="PowerPerCubicVelocity" min="0" max="1000000" start="0.0579"/>
    <Float64 name="k2" valueReference="6" description="Hold constant k2 of p2 = k2 v^2" causality="parameter" variability="fixed" initial="exact" declaredType="PowerPerSquaredVelocity" min="0" max="1000000" start="0.09"/>
    <Float64 name="k3" valueReference="7" description="Adjustment constant k3 of p3 = k3 v^2 |u|" causality="parameter" variability="fixed" initial="exact" declaredType="PowerPerSquaredVelocityAndClimb" min="0" max="1000000" start="1.08"/>
    <Float64 name="v_cap" valueReference="8" description="Forecast truncation bound v_cap (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="0" max="120" start="17"/>
    <Float64 name="h_start" valueReference="9" description="Altitude before the first interval (snapped to the nearest operating gate, ties lower); within [h_min, h_max]" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="20000" start="150"/>
    <Float64 name="alpha" valueReference="10" description="Quantile level alpha of the UCB objective, in (0, 1]" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.6"/>
    <Float64 name="sigma_hh" valueReference="11" description="Forecast Sigma entry E[D_h^2] (gate-to-gate differences); default estimated from the default record" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityVariance" min="0" max="14400" start="1.0529735719228608"/>
    <Float64 name="sigma_ht" valueReference="12" description="Forecast Sigma entry E[D_h D_t]; default estimated from the default record" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityVariance" min="-14400" max="14400" start="0.0891383470093918"/>
    <Float64 name="sigma_tt" valueReference="13" description="Forecast Sigma entry E[D_t^2] (interval-to-interval differences); default estimated from the default record" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityVariance" min="0" max="14400" start="1.3051919604547537"/>
    <Float64 name="gate_height" valueReference="14" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0" max="20000" start="150 200 250 300 350 400 450 500 550 600 650 700 750 800 850 900 950 1000">
      <Dimension start="18"/>
    </Float64>
    <Int32 name="horizon" valueReference="1000" description="Planning horizon T in intervals" causality="parameter" variability="fixed" initial="exact" min="1" max="48" start="3"/>
    <Int32 name="samples" valueReference="1001" description="Quantile samples n per forecast" causality="parameter" variability="fixed" initial="exact" min="1" max="10000" start="100"/>
    <Enumeration name="sensor" valueReference="1002" description="Wind sensor configuration (what is observed after each interval)" causality="parameter" variability="fixed" initial="exact" declaredType="Sensor" min="1" max="3" start="2"/>
    <Enumeration name="controller" valueReference="1003" description="Altitude controller: external setpoint or the internal planner" causality="parameter" variability="fixed" initial="exact" declaredType="Controller" min="1" max="4" start="1"/>
    <Enumeration name="motion" valueReference="1004" description="Altitude motion between gates: step (exact interval semantics) or ramp" causality="parameter" variability="fixed" initial="exact" declaredType="Motion" min="1" max="2" start="1"/>
    <Float64 name="wind" valueReference="32" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max]" causality="input" variability="discrete" declaredType="Velocity" min="0" max="120" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="18"/>
    </Float64>
    <Float64 name="altitude_setpoint" valueReference="50" description="External controller: altitude to fly during the interval starting at this communication point (snapped to the nearest operating gate); within [h_min, h_max]" causality="input" variability="discrete" declaredType="Length" min="0" max="20000" start="150"/>
    <Float64 name="altitude" valueReference="51" description="Altitude flown at the end of the last step" causality="output" variability="continuous" initial="calculated" declaredType="Length"/>
    <Float64 name="net_power" valueReference="52" description="Net power p1 - p2 - p3 over the last step (may be negative)" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="p1" valueReference="53" description="Generated power p1 over the last step: k1 min(v_r, v)^3, or P_gen(v, h) of the power_table, capped by the interval's export_limit" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="p2" valueReference="54" description="Holding cost k2 v^2 over the last step" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="p3" valueReference="55" description="Adjustment cost over the last step (step motion: k3 v^2 |u| spread evenly over the interval)" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="energy" valueReference="56" description="Cumulative net energy since the start time" causality="output" variability="continuous" initial="calculated" declaredType="Energy"/>
    <Float64 name="hub_wind" valueReference="57" description="Wind speed at the hub over the last step" causality="output" variability="continuous" initial="calculated" declaredType="Velocity"/>
    <Float64 name="move" valueReference="58" description="Move u = a_k - a_(k-1) commanded at the start of the current interval" causality="output" variability="discrete" initial="calculated" declaredType="LengthKm"/>
    <Float64 name="planned_altitude" valueReference="59" description="Gate to fly in the next interval: the internal controller's decision once the current interval is complete, else the snapped setpoint" causality="output" variability="discrete" initial="calculated" declaredType="Length"/>
    <Float64 name="reading" valueReference="60" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0" causality="output" variability="discrete" initial="calculated" declaredType="Velocity">
      <Dimension start="18"/>
    </Float64>
    <Float64 name="forecast_mean" valueReference="78" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates" causality="output" variability="discrete" initial="calculated" declaredType="Velocity">
      <Dimension start="18"/>
    </Float64>
    <Float64 name="forecast_std" valueReference="96" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates" causality="output" variability="discrete" initial="calculated" declaredType="Velocity">
      <Dimension start="18"/>
    </Float64>
    <UInt64 name="moves" valueReference="1005" description="Number of intervals started with a nonzero move" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="interval" valueReference="1006" description="Index k of the current interval (0 = launch interval)" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="observed" valueReference="2000" description="Whether the sensor configuration observes gate i in the current interval" causality="output" variability="discrete" initial="calculated">
      <Dimension start="18"/>
    </Boolean>
    <String name="power_table" valueReference="4000" description="Power table (METHOD.md section 12): a CSV file of the generated power P_gen(v, h) in kW, header v_m_s then one height (m) per column, one row per wind speed (m/s), bilinear in between; a path, or a file name inside the FMU's resources folder; read and checked at fmi2ExitInitializationMode (an error names its line and column); empty: the paper's k1 min(v_r, v)^3" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <Float64 name="curtailed_power" valueReference="114" description="Curtailed power P_gen - p1 over the last step: what the export limit took of the generated power (0 without a cap)" causality="output" variability="continuous" initial="calculated" declaredType="Power"/>
    <Float64 name="export_limit" valueReference="115" description="Export limit (METHOD.md section 14): the cap on the generated power p1 of the next interval, sampled at each planning epoch (each interval end; at fmi2ExitInitializationMode for the launch interval) and held over that interval; the internal controller plans that interval with it; &gt;= 0, +inf or any value &gt;= 1e30 means none" causality="input" variability="continuous" declaredType="Power" min="0" start="1e30"/>
    <Boolean name="cap_blind" valueReference="2018" description="Plan as if there were no export limit (METHOD.md section 14's cap-blind controller); the export_limit still curtails the power flown" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Enumeration name="forecast" valueReference="1007" description="Forecast model of the internal planner and of the forecast outputs (METHOD.md 4, 11.3, 13.1, 13.2); shear and gpkf take their fitted values below (awe fit)" causality="parameter" variability="fixed" initial="exact" declaredType="Forecast" min="1" max="4" start="1"/>
    <Float64 name="shear_exponent" valueReference="116" description="Shear forecast (13.1): exponent beta of the power law; its Sigma_b is sigma_hh, sigma_ht, sigma_tt" causality="parameter" variability="fixed" initial="exact" min="-2" max="2" start="0.14285714285714285"/>
    <Float64 name="climatology" valueReference="117" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates)" causality="parameter" variability="fixed" initial="exact" declaredType="Velocity" min="0" max="120" start="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0">
      <Dimension start="18"/>
    </Float64>
    <Float64 name="gp_variance" valueReference="135" description="GP-KF forecast (13.2): variance q of the residual field" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityVariance" min="0" max="14400" start="1"/>
    <Enumeration name="gp_kernel" valueReference="1008" description="GP-KF forecast (13.2): covariance over height of the residual field" causality="parameter" variability="fixed" initial="exact" declaredType="Kernel" min="1" max="2" start="1"/>
    <Float64 name="gp_length_height" valueReference="136" description="GP-KF forecast (13.2): length l_h over height" causality="parameter" variability="fixed" initial="exact" declaredType="Length" min="0.001" max="10000000" start="400"/>
    <Float64 name="gp_length_time" valueReference="137" description="GP-KF forecast (13.2): length l_t in time, in planning intervals (rho = exp(-1 / l_t))" causality="parameter" variability="fixed" initial="exact" min="0.01" max="1000000" start="16"/>
    <Float64 name="gp_noise" valueReference="138" description="GP-KF forecast (13.2): measurement noise r (a variance)" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityVariance" min="1e-6" max="14400" start="0.01"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="78" dependencies=""/>
    <Output valueReference="96" dependencies=""/>
    <Output valueReference="1005" dependencies=""/>
    <Output valueReference="1006" dependencies=""/>
    <Output valueReference="2000" dependencies=""/>
    <Output valueReference="114" dependencies=""/>
    <InitialUnknown valueReference="51" dependencies="0 1 9 14"/>
    <InitialUnknown valueReference="52" dependencies=""/>
    <InitialUnknown valueReference="53" dependencies=""/>
    <InitialUnknown valueReference="54" dependencies=""/>
    <InitialUnknown valueReference="55" dependencies=""/>
    <InitialUnknown valueReference="56" dependencies=""/>
    <InitialUnknown valueReference="57" dependencies=""/>
    <InitialUnknown valueReference="58" dependencies=""/>
    <InitialUnknown valueReference="59" dependencies="0 1 9 14 1003 50"/>
    <InitialUnknown valueReference="60" dependencies=""/>
    <InitialUnknown valueReference="78" dependencies=""/>
    <InitialUnknown valueReference="96" dependencies=""/>
    <InitialUnknown valueReference="1005" dependencies=""/>
    <InitialUnknown valueReference="1006" dependencies=""/>
    <InitialUnknown valueReference="2000" dependencies=""/>
    <InitialUnknown valueReference="114" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
