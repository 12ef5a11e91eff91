<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AweTurbine" guid="{3425ab7d-2067-cff9-30e1-bf966536517d}" description="Buoyant airborne wind energy turbine: wind at the range gates in, altitude and power out; external setpoint or internal MPC altitude controller (METHOD.md)" version="0.1.0" author="The awe-altitude contributors" copyright="Copyright (c) 2026 the awe-altitude contributors" license="MIT OR Apache-2.0" generationTool="awe-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AweTurbine" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Sensor">
      <Enumeration>
        <Item name="single" value="1" description="anemometer at the hub: observes the flown gate only"/>
        <Item name="multiple" value="2" description="sensors along the tether: observe every gate at or below the flown gate"/>
        <Item name="remote" value="3" description="ground profiler: observes every gate"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Controller">
      <Enumeration>
        <Item name="external" value="1" description="the altitude follows the altitude_setpoint input"/>
        <Item name="expected_energy" value="2" description="internal MPC planner, expected-energy objective"/>
        <Item name="ucb" value="3" description="internal MPC planner, upper-confidence-bound objective at alpha"/>
        <Item name="probability_of_improvement" value="4" description="internal MPC planner, probability-of-improvement objective"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Motion">
      <Enumeration>
        <Item name="step" value="1" description="the altitude jumps to its new gate at the start of the interval"/>
        <Item name="ramp" value="2" description="the altitude moves toward its target at r_max"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Forecast">
      <Enumeration>
        <Item name="persistence" value="1" description="section 4: the nearest gate observed in the last interval"/>
        <Item name="memory" value="2" description="section 11.3: also every gate's last observation before it"/>
        <Item name="shear" value="3" description="section 13.1: the nearest reading extrapolated by the power law of exponent shear_exponent, with sigma_hh/ht/tt as Sigma_b"/>
        <Item name="gpkf" value="4" description="section 13.2: a Gaussian process over height around the climatology, filtered in time (the gp_* parameters)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Kernel">
      <Enumeration>
        <Item name="exponential" value="1" description="C_ij = q exp(-|h_i - h_j| / l_h)"/>
        <Item name="squared_exponential" value="2" description="C_ij = q exp(-(h_i - h_j)^2 / (2 l_h^2))"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialization summary and other non-error events (debug logging)"/>
    <Category name="logStatusWarning" description="Calls that complete with fmi2Warning (always logged)"/>
    <Category name="logStatusError" description="Calls that fail with fmi2Error, with the reason (always logged)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="5356800" stepSize="1800"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="h_min" valueReference="0" description="Lowest operating altitude h_min" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="150"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="h_max" valueReference="1" description="Highest operating altitude h_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="1000"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="r_max" valueReference="2" description="Climb/descent rate limit r_max (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="km/min" min="0" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="tau" valueReference="3" description="Planning interval tau: wind inputs are averages over intervals of this length, epochs fall every tau" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1" max="604800" start="1800"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="v_r" valueReference="4" description="Rated wind speed v_r (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="12"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="k1" valueReference="5" description="Generation constant k1 of p1 = k1 min(v_r, v)^3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kW.s3/m3" min="0" max="1000000" start="0.0579"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="k2" valueReference="6" description="Hold constant k2 of p2 = k2 v^2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kW.s2/m2" min="0" max="1000000" start="0.09"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="k3" valueReference="7" description="Adjustment constant k3 of p3 = k3 v^2 |u|" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kW.s2/(m2.km)" min="0" max="1000000" start="1.08"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="v_cap" valueReference="8" description="Forecast truncation bound v_cap (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="17"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="h_start" valueReference="9" description="Altitude before the first interval (snapped to the nearest operating gate, ties lower); within [h_min, h_max]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="150"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="alpha" valueReference="10" description="Quantile level alpha of the UCB objective, in (0, 1]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.6"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="sigma_hh" valueReference="11" description="Forecast Sigma entry E[D_h^2] (gate-to-gate differences); default estimated from the default record" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s2" min="0" max="14400" start="1.0529735719228608"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="sigma_ht" valueReference="12" description="Forecast Sigma entry E[D_h D_t]; default estimated from the default record" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s2" min="-14400" max="14400" start="0.0891383470093918"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="sigma_tt" valueReference="13" description="Forecast Sigma entry E[D_t^2] (interval-to-interval differences); default estimated from the default record" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s2" min="0" max="14400" start="1.3051919604547537"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="gate_height[1]" valueReference="14" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="150"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="gate_height[2]" valueReference="15" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="200"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="gate_height[3]" valueReference="16" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="250"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="gate_height[4]" valueReference="17" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="300"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="gate_height[5]" valueReference="18" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="350"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="gate_height[6]" valueReference="19" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="400"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="gate_height[7]" valueReference="20" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="450"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="gate_height[8]" valueReference="21" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="500"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="gate_height[9]" valueReference="22" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 9)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="550"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="gate_height[10]" valueReference="23" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 10)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="600"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="gate_height[11]" valueReference="24" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 11)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="650"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="gate_height[12]" valueReference="25" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="700"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="gate_height[13]" valueReference="26" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 13)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="750"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="gate_height[14]" valueReference="27" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="800"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="gate_height[15]" valueReference="28" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="850"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="gate_height[16]" valueReference="29" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 16)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="900"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="gate_height[17]" valueReference="30" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 17)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="950"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="gate_height[18]" valueReference="31" description="Height of the gate whose wind is input wind[i]; strictly increasing; gates within [h_min, h_max] are operating altitudes (gate 18)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="20000" start="1000"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="horizon" valueReference="1000" description="Planning horizon T in intervals" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="48" start="3"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="samples" valueReference="1001" description="Quantile samples n per forecast" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="10000" start="100"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="sensor" valueReference="1002" description="Wind sensor configuration (what is observed after each interval)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Sensor" min="1" max="3" start="2"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="controller" valueReference="1003" description="Altitude controller: external setpoint or the internal planner" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Controller" min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="motion" valueReference="1004" description="Altitude motion between gates: step (exact interval semantics) or ramp" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Motion" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="wind[1]" valueReference="32" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 1)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="wind[2]" valueReference="33" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 2)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="wind[3]" valueReference="34" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 3)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="wind[4]" valueReference="35" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 4)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="wind[5]" valueReference="36" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 5)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="wind[6]" valueReference="37" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 6)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="wind[7]" valueReference="38" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 7)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="wind[8]" valueReference="39" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 8)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="wind[9]" valueReference="40" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 9)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="wind[10]" valueReference="41" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 10)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="wind[11]" valueReference="42" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 11)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="wind[12]" valueReference="43" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 12)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="wind[13]" valueReference="44" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 13)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="wind[14]" valueReference="45" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 14)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="wind[15]" valueReference="46" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 15)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="wind[16]" valueReference="47" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 16)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="wind[17]" valueReference="48" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 17)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="wind[18]" valueReference="49" description="Wind speed at gate i averaged over the current interval (held over the interval); finite and within [min, max] (gate 18)" causality="input" variability="discrete">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="altitude_setpoint" valueReference="50" description="External controller: altitude to fly during the interval starting at this communication point (snapped to the nearest operating gate); within [h_min, h_max]" causality="input" variability="discrete">
      <Real unit="m" min="0" max="20000" start="150"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="altitude" valueReference="51" description="Altitude flown at the end of the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="net_power" valueReference="52" description="Net power p1 - p2 - p3 over the last step (may be negative)" causality="output" variability="continuous" initial="calculated">
      <Real unit="kW"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="p1" valueReference="53" description="Generated power p1 over the last step: k1 min(v_r, v)^3, or P_gen(v, h) of the power_table, capped by the interval's export_limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="kW"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="p2" valueReference="54" description="Holding cost k2 v^2 over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="kW"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="p3" valueReference="55" description="Adjustment cost over the last step (step motion: k3 v^2 |u| spread evenly over the interval)" causality="output" variability="continuous" initial="calculated">
      <Real unit="kW"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="energy" valueReference="56" description="Cumulative net energy since the start time" causality="output" variability="continuous" initial="calculated">
      <Real unit="kWh"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="hub_wind" valueReference="57" description="Wind speed at the hub over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="move" valueReference="58" description="Move u = a_k - a_(k-1) commanded at the start of the current interval" causality="output" variability="discrete" initial="calculated">
      <Real unit="km"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="planned_altitude" valueReference="59" description="Gate to fly in the next interval: the internal controller's decision once the current interval is complete, else the snapped setpoint" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="reading[1]" valueReference="60" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 1)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="reading[2]" valueReference="61" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="reading[3]" valueReference="62" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 3)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="reading[4]" valueReference="63" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 4)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="reading[5]" valueReference="64" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 5)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="reading[6]" valueReference="65" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 6)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="reading[7]" valueReference="66" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 7)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="reading[8]" valueReference="67" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 8)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="reading[9]" valueReference="68" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 9)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="reading[10]" valueReference="69" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 10)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="reading[11]" valueReference="70" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 11)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="reading[12]" valueReference="71" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 12)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="reading[13]" valueReference="72" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 13)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="reading[14]" valueReference="73" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 14)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="reading[15]" valueReference="74" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 15)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="reading[16]" valueReference="75" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 16)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="reading[17]" valueReference="76" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 17)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="reading[18]" valueReference="77" description="Sensor reading at gate i: time average of wind[i] over the current interval so far when observed, else 0 (gate 18)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="forecast_mean[1]" valueReference="78" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 1)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="forecast_mean[2]" valueReference="79" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="forecast_mean[3]" valueReference="80" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 3)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="forecast_mean[4]" valueReference="81" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 4)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="forecast_mean[5]" valueReference="82" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 5)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="forecast_mean[6]" valueReference="83" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 6)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="forecast_mean[7]" valueReference="84" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 7)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="forecast_mean[8]" valueReference="85" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 8)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="forecast_mean[9]" valueReference="86" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 9)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="forecast_mean[10]" valueReference="87" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 10)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="forecast_mean[11]" valueReference="88" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 11)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="forecast_mean[12]" valueReference="89" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 12)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="forecast_mean[13]" valueReference="90" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 13)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="forecast_mean[14]" valueReference="91" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 14)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="forecast_mean[15]" valueReference="92" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 15)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="forecast_mean[16]" valueReference="93" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 16)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="forecast_mean[17]" valueReference="94" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 17)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="forecast_mean[18]" valueReference="95" description="Forecast mean at gate i for the next interval (lead 1) of the forecast model, updated when an interval completes; 0 at non-operating gates (gate 18)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="forecast_std[1]" valueReference="96" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 1)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="forecast_std[2]" valueReference="97" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="forecast_std[3]" valueReference="98" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 3)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="forecast_std[4]" valueReference="99" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 4)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="forecast_std[5]" valueReference="100" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 5)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="forecast_std[6]" valueReference="101" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 6)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="forecast_std[7]" valueReference="102" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 7)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="forecast_std[8]" valueReference="103" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 8)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="forecast_std[9]" valueReference="104" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 9)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="forecast_std[10]" valueReference="105" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 10)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="forecast_std[11]" valueReference="106" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 11)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="forecast_std[12]" valueReference="107" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 12)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="forecast_std[13]" valueReference="108" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 13)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="forecast_std[14]" valueReference="109" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 14)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="forecast_std[15]" valueReference="110" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 15)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="forecast_std[16]" valueReference="111" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 16)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="forecast_std[17]" valueReference="112" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 17)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="forecast_std[18]" valueReference="113" description="Forecast standard deviation at gate i for the next interval (lead 1) of the forecast model; 0 at non-operating gates (gate 18)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="moves" valueReference="1005" description="Number of intervals started with a nonzero move" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="interval" valueReference="1006" description="Index k of the current interval (0 = launch interval)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="observed[1]" valueReference="2000" description="Whether the sensor configuration observes gate i in the current interval (gate 1)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="observed[2]" valueReference="2001" description="Whether the sensor configuration observes gate i in the current interval (gate 2)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="observed[3]" valueReference="2002" description="Whether the sensor configuration observes gate i in the current interval (gate 3)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="observed[4]" valueReference="2003" description="Whether the sensor configuration observes gate i in the current interval (gate 4)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="observed[5]" valueReference="2004" description="Whether the sensor configuration observes gate i in the current interval (gate 5)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="observed[6]" valueReference="2005" description="Whether the sensor configuration observes gate i in the current interval (gate 6)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="observed[7]" valueReference="2006" description="Whether the sensor configuration observes gate i in the current interval (gate 7)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="observed[8]" valueReference="2007" description="Whether the sensor configuration observes gate i in the current interval (gate 8)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="observed[9]" valueReference="2008" description="Whether the sensor configuration observes gate i in the current interval (gate 9)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="observed[10]" valueReference="2009" description="Whether the sensor configuration observes gate i in the current interval (gate 10)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="observed[11]" valueReference="2010" description="Whether the sensor configuration observes gate i in the current interval (gate 11)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="observed[12]" valueReference="2011" description="Whether the sensor configuration observes gate i in the current interval (gate 12)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="observed[13]" valueReference="2012" description="Whether the sensor configuration observes gate i in the current interval (gate 13)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 135 -->
    <ScalarVariable name="observed[14]" valueReference="2013" description="Whether the sensor configuration observes gate i in the current interval (gate 14)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 136 -->
    <ScalarVariable name="observed[15]" valueReference="2014" description="Whether the sensor configuration observes gate i in the current interval (gate 15)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 137 -->
    <ScalarVariable name="observed[16]" valueReference="2015" description="Whether the sensor configuration observes gate i in the current interval (gate 16)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 138 -->
    <ScalarVariable name="observed[17]" valueReference="2016" description="Whether the sensor configuration observes gate i in the current interval (gate 17)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 139 -->
    <ScalarVariable name="observed[18]" valueReference="2017" description="Whether the sensor configuration observes gate i in the current interval (gate 18)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- 140 -->
    <ScalarVariable name="power_table" valueReference="4000" description="Power table (METHOD.md section 12): a CSV file of the generated power P_gen(v, h) in kW, header v_m_s then one height (m) per column, one row per wind speed (m/s), bilinear in between; a path, or a file name inside the FMU's resources folder; read and checked at fmi2ExitInitializationMode (an error names its line and column); empty: the paper's k1 min(v_r, v)^3" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- 141 -->
    <ScalarVariable name="curtailed_power" valueReference="114" description="Curtailed power P_gen - p1 over the last step: what the export limit took of the generated power (0 without a cap)" causality="output" variability="continuous" initial="calculated">
      <Real unit="kW"/>
    </ScalarVariable>
    <!-- 142 -->
    <ScalarVariable name="export_limit" valueReference="115" description="Export limit (METHOD.md section 14): the cap on the generated power p1 of the next interval, sampled at each planning epoch (each interval end; at fmi2ExitInitializationMode for the launch interval) and held over that interval; the internal controller plans that interval with it; &gt;= 0, +inf or any value &gt;= 1e30 means none" causality="input" variability="continuous">
      <Real unit="kW" min="0" start="1e30"/>
    </ScalarVariable>
    <!-- 143 -->
    <ScalarVariable name="cap_blind" valueReference="2018" description="Plan as if there were no export limit (METHOD.md section 14's cap-blind controller); the export_limit still curtails the power flown" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 144 -->
    <ScalarVariable name="forecast" valueReference="1007" description="Forecast model of the internal planner and of the forecast outputs (METHOD.md 4, 11.3, 13.1, 13.2); shear and gpkf take their fitted values below (awe fit)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Forecast" min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- 145 -->
    <ScalarVariable name="shear_exponent" valueReference="116" description="Shear forecast (13.1): exponent beta of the power law; its Sigma_b is sigma_hh, sigma_ht, sigma_tt" causality="parameter" variability="fixed" initial="exact">
      <Real min="-2" max="2" start="0.14285714285714285"/>
    </ScalarVariable>
    <!-- 146 -->
    <ScalarVariable name="climatology[1]" valueReference="117" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 147 -->
    <ScalarVariable name="climatology[2]" valueReference="118" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 148 -->
    <ScalarVariable name="climatology[3]" valueReference="119" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 149 -->
    <ScalarVariable name="climatology[4]" valueReference="120" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 150 -->
    <ScalarVariable name="climatology[5]" valueReference="121" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 151 -->
    <ScalarVariable name="climatology[6]" valueReference="122" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 6)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 152 -->
    <ScalarVariable name="climatology[7]" valueReference="123" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 153 -->
    <ScalarVariable name="climatology[8]" valueReference="124" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 8)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 154 -->
    <ScalarVariable name="climatology[9]" valueReference="125" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 9)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 155 -->
    <ScalarVariable name="climatology[10]" valueReference="126" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 10)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 156 -->
    <ScalarVariable name="climatology[11]" valueReference="127" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 11)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 157 -->
    <ScalarVariable name="climatology[12]" valueReference="128" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 12)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 158 -->
    <ScalarVariable name="climatology[13]" valueReference="129" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 13)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 159 -->
    <ScalarVariable name="climatology[14]" valueReference="130" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 14)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 160 -->
    <ScalarVariable name="climatology[15]" valueReference="131" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 161 -->
    <ScalarVariable name="climatology[16]" valueReference="132" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 16)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 162 -->
    <ScalarVariable name="climatology[17]" valueReference="133" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 17)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 163 -->
    <ScalarVariable name="climatology[18]" valueReference="134" description="GP-KF forecast (13.2): climatology M_i at gate i (read at the operating gates) (gate 18)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="120" start="0"/>
    </ScalarVariable>
    <!-- 164 -->
    <ScalarVariable name="gp_variance" valueReference="135" description="GP-KF forecast (13.2): variance q of the residual field" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s2" min="0" max="14400" start="1"/>
    </ScalarVariable>
    <!-- 165 -->
    <ScalarVariable name="gp_kernel" valueReference="1008" description="GP-KF forecast (13.2): covariance over height of the residual field" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Kernel" min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 166 -->
    <ScalarVariable name="gp_length_height" valueReference="136" description="GP-KF forecast (13.2): length l_h over height" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="10000000" start="400"/>
    </ScalarVariable>
    <!-- 167 -->
    <ScalarVariable name="gp_length_time" valueReference="137" description="GP-KF forecast (13.2): length l_t in time, in planning intervals (rho = exp(-1 / l_t))" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.01" max="1000000" start="16"/>
    </ScalarVariable>
    <!-- 168 -->
    <ScalarVariable name="gp_noise" valueReference="138" description="GP-KF forecast (13.2): measurement noise r (a variance)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s2" min="1e-6" max="14400" start="0.01"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="141" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="57" dependencies="1 2 10 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies="1 2 10 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 36 56"/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="141" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
