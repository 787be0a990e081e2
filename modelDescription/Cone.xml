<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Cone" guid="{7a0b03d1-0287-500b-9729-925f1cf22ba0}" description="Cone Clutch (Engee1DMechanical.Clutches.Cone) between two rigid shafts: external torques in, speeds and angles out" author="clutch-fmu developers" version="0.1.0" copyright="Copyright (c) 2026 the clutch-fmu developers" license="MIT OR Apache-2.0" generationTool="clutch-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="12">
  <ModelExchange modelIdentifier="Cone" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="Cone" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kJ" factor="0.001"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
      <DisplayUnit name="degC" factor="1" offset="-273.15"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="J/K">
      <BaseUnit kg="1" m="2" s="-2" K="-1"/>
      <DisplayUnit name="kJ/K" factor="0.001"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="K/s">
      <BaseUnit s="-1" K="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Force">
      <Real quantity="Force" unit="N"/>
    </SimpleType>
    <SimpleType name="HeatFlowRate">
      <Real quantity="HeatFlowRate" unit="W"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="Power">
      <Real quantity="Power" unit="W"/>
    </SimpleType>
    <SimpleType name="Energy">
      <Real quantity="Energy" unit="J"/>
    </SimpleType>
    <SimpleType name="ThermodynamicTemperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" displayUnit="mm"/>
    </SimpleType>
    <SimpleType name="MomentOfInertia">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="FrictionCoefficient">
      <Real quantity="FrictionCoefficient" unit="1"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="HeatCapacity">
      <Real quantity="HeatCapacity" unit="J/K"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
    </SimpleType>
    <SimpleType name="TemperatureRate">
      <Real quantity="TemperatureRate" unit="K/s"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="ShiftLinkageModel" description="How the shift linkage applies the engagement">
      <Enumeration>
        <Item name="PhysicalSignal" value="1" description="normal force (Cone) or linkage position (Dog) from an input"/>
        <Item name="ConservingPort" value="2" description="shift linkage driven by a force input, with its position as output"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FrictionModel" description="Parameterization of the friction coefficients">
      <Enumeration>
        <Item name="Fixed" value="1" description="fixed kinetic and static coefficients"/>
        <Item name="VelocityDependent" value="2" description="kinetic coefficient from a table over |slip|"/>
        <Item name="TemperatureDependent" value="3" description="coefficients from tables over temperature (thermal port)"/>
        <Item name="TemperatureVelocityDependent" value="4" description="kinetic coefficient from a table over temperature and |slip| (thermal port)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Interpolation" description="Table interpolation method">
      <Enumeration>
        <Item name="Linear" value="1" description="piecewise linear"/>
        <Item name="Smooth" value="2" description="modified Akima (makima)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Extrapolation" description="Table extrapolation method">
      <Enumeration>
        <Item name="Linear" value="1" description="continue with the end slope"/>
        <Item name="Nearest" value="2" description="hold the end value"/>
        <Item name="Error" value="3" description="fail the step outside the table"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="InitialState" description="Clutch state at the start">
      <Enumeration>
        <Item name="Unlocked" value="1" description="slipping or free"/>
        <Item name="Locked" value="2" description="shafts locked together"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LinkageTravelDirection" description="Which shift linkage displacement engages the clutch">
      <Enumeration>
        <Item name="Positive" value="1" description="positive displacement engages"/>
        <Item name="Negative" value="2" description="negative displacement engages"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode changes (lock, unlock, reversal) with the times they are located at"/>
    <Category name="logStatusWarning" description="Why a call returned fmi2Warning (on unless switched off)"/>
    <Category name="logStatusError" description="Why a call returned fmi2Error or fmi2Fatal (on unless switched off)"/>
    <Category name="logAll" description="All messages, including each life-cycle call and integrator statistics per step"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.4" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="tau_B" valueReference="0" description="External torque on the drive shaft B" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_F" valueReference="1" description="External torque on the driven shaft F" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="N" valueReference="2" description="Normal (axial engagement) force (shift_linkage_model = PhysicalSignal); negative values count as 0" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="F_S" valueReference="3" description="Force on the shift linkage along its axis (shift_linkage_model = ConservingPort)" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_H" valueReference="4" description="Heat flow into the clutch through thermal port H (thermal friction models)" causality="input" variability="continuous">
      <Real declaredType="HeatFlowRate" unit="W" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_B" valueReference="5" description="Speed of the drive shaft B" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="w_F" valueReference="6" description="Speed of the driven shaft F" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="phi_B" valueReference="7" description="Angle of the drive shaft B" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="phi_F" valueReference="8" description="Angle of the driven shaft F" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="9" description="Slip w_F - w_B" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="10" description="Torque the clutch applies to F (friction plus viscous drag); B receives -tau" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_K" valueReference="11" description="Kinetic friction torque magnitude available now (mu_K F_N r_eff)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_S" valueReference="12" description="Static friction torque limit now (mu_S F_N r_eff)" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="F_N" valueReference="13" description="Normal force acting on the cone after clamping and threshold" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="14" description="-1 slipping with w &lt; 0, 0 locked, +1 slipping with w &gt; 0" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="locked" valueReference="15" description="The shafts are locked together" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="engaged" valueReference="16" description="The clutch transmits friction torque (F_N &gt; 0 and tau_K &gt; 0)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="P_loss" valueReference="17" description="Dissipated power: friction |w tau_K| while slipping plus viscous drag c_visc w^2" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="E_loss" valueReference="18" description="Energy dissipated since the start, including the loss when speeds merge at lock" causality="output" variability="continuous">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="19" description="Temperature of the clutch thermal mass (temperature_start in non-thermal models)" causality="output" variability="continuous">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="X" valueReference="20" description="Shift linkage position (0 with shift_linkage_model = PhysicalSignal)" causality="output" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="J_B" valueReference="21" description="Inertia of the drive side B" causality="parameter" variability="fixed">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="J_F" valueReference="22" description="Inertia of the driven side F" causality="parameter" variability="fixed">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="w_B_start" valueReference="23" description="Initial speed of the drive shaft B" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="157.07963267948966"/>
    </ScalarVariable>
    <ScalarVariable name="w_F_start" valueReference="24" description="Initial speed of the driven shaft F" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="52.35987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="d_o" valueReference="25" description="Contact surface maximum diameter" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="d_i" valueReference="26" description="Contact surface minimum diameter (0 &lt;= d_i &lt; d_o)" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="27" description="Cone half angle (0 &lt; alpha &lt;= 90 deg)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" max="1.5707963267948966" start="0.20943951023931956"/>
    </ScalarVariable>
    <ScalarVariable name="shift_linkage_model" valueReference="28" description="How the normal force is applied" causality="parameter" variability="fixed">
      <Enumeration declaredType="ShiftLinkageModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="friction_model" valueReference="29" description="Friction coefficient parameterization" causality="parameter" variability="fixed">
      <Enumeration declaredType="FrictionModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static" valueReference="30" description="Static friction coefficient (greater than mu_kinetic)" causality="parameter" variability="tunable">
      <Real declaredType="FrictionCoefficient" unit="1" min="0" start="0.35"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic" valueReference="31" description="Kinetic friction coefficient (greater than 0)" causality="parameter" variability="tunable">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="w_tol" valueReference="32" description="Velocity tolerance: the clutch can lock only below this slip" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="F_threshold" valueReference="33" description="Normal force below which no friction torque acts" causality="parameter" variability="tunable">
      <Real declaredType="Force" unit="N" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="c_visc" valueReference="34" description="Viscous drag torque coefficient" causality="parameter" variability="tunable">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="n_w" valueReference="35" description="Length of the relative velocity breakpoints w_vector" causality="parameter" variability="fixed">
      <Integer min="1" max="10" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[1]" valueReference="36" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[2]" valueReference="37" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[3]" valueReference="38" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[4]" valueReference="39" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[5]" valueReference="40" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[6]" valueReference="41" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[7]" valueReference="42" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[8]" valueReference="43" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[9]" valueReference="44" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_vector[10]" valueReference="45" description="Relative velocity breakpoints, strictly increasing, &gt;= 0" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[1]" valueReference="46" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[2]" valueReference="47" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.22"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[3]" valueReference="48" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.19"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[4]" valueReference="49" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[5]" valueReference="50" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[6]" valueReference="51" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[7]" valueReference="52" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[8]" valueReference="53" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[9]" valueReference="54" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_w_vector[10]" valueReference="55" description="Kinetic friction coefficient at w_vector (VelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="n_T" valueReference="56" description="Length of the temperature breakpoints temperature_vector" causality="parameter" variability="fixed">
      <Integer min="1" max="10" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[1]" valueReference="57" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="280"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[2]" valueReference="58" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[3]" valueReference="59" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="320"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[4]" valueReference="60" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[5]" valueReference="61" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[6]" valueReference="62" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[7]" valueReference="63" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[8]" valueReference="64" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[9]" valueReference="65" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[10]" valueReference="66" description="Temperature breakpoints, strictly increasing" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[1]" valueReference="67" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[2]" valueReference="68" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.38"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[3]" valueReference="69" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.36"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[4]" valueReference="70" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[5]" valueReference="71" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[6]" valueReference="72" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[7]" valueReference="73" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[8]" valueReference="74" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[9]" valueReference="75" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_static_T_vector[10]" valueReference="76" description="Static friction coefficient at temperature_vector (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[1]" valueReference="77" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[2]" valueReference="78" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.28"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[3]" valueReference="79" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[4]" valueReference="80" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[5]" valueReference="81" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[6]" valueReference="82" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[7]" valueReference="83" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[8]" valueReference="84" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[9]" valueReference="85" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_T_vector[10]" valueReference="86" description="Kinetic friction coefficient at temperature_vector (TemperatureDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,1]" valueReference="87" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.34"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,2]" valueReference="88" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.32"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,3]" valueReference="89" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,4]" valueReference="90" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,5]" valueReference="91" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,6]" valueReference="92" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,7]" valueReference="93" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,8]" valueReference="94" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,9]" valueReference="95" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[1,10]" valueReference="96" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,1]" valueReference="97" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,2]" valueReference="98" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.28"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,3]" valueReference="99" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,4]" valueReference="100" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,5]" valueReference="101" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,6]" valueReference="102" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,7]" valueReference="103" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,8]" valueReference="104" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,9]" valueReference="105" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[2,10]" valueReference="106" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,1]" valueReference="107" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.25"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,2]" valueReference="108" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,3]" valueReference="109" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.15"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,4]" valueReference="110" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,5]" valueReference="111" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,6]" valueReference="112" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,7]" valueReference="113" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,8]" valueReference="114" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,9]" valueReference="115" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[3,10]" valueReference="116" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,1]" valueReference="117" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,2]" valueReference="118" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,3]" valueReference="119" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,4]" valueReference="120" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,5]" valueReference="121" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,6]" valueReference="122" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,7]" valueReference="123" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,8]" valueReference="124" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,9]" valueReference="125" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[4,10]" valueReference="126" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,1]" valueReference="127" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,2]" valueReference="128" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,3]" valueReference="129" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,4]" valueReference="130" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,5]" valueReference="131" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,6]" valueReference="132" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,7]" valueReference="133" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,8]" valueReference="134" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,9]" valueReference="135" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[5,10]" valueReference="136" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,1]" valueReference="137" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,2]" valueReference="138" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,3]" valueReference="139" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,4]" valueReference="140" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,5]" valueReference="141" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,6]" valueReference="142" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,7]" valueReference="143" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,8]" valueReference="144" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,9]" valueReference="145" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[6,10]" valueReference="146" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,1]" valueReference="147" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,2]" valueReference="148" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,3]" valueReference="149" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,4]" valueReference="150" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,5]" valueReference="151" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,6]" valueReference="152" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,7]" valueReference="153" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,8]" valueReference="154" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,9]" valueReference="155" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[7,10]" valueReference="156" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,1]" valueReference="157" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,2]" valueReference="158" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,3]" valueReference="159" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,4]" valueReference="160" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,5]" valueReference="161" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,6]" valueReference="162" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,7]" valueReference="163" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,8]" valueReference="164" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,9]" valueReference="165" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[8,10]" valueReference="166" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,1]" valueReference="167" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,2]" valueReference="168" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,3]" valueReference="169" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,4]" valueReference="170" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,5]" valueReference="171" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,6]" valueReference="172" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,7]" valueReference="173" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,8]" valueReference="174" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,9]" valueReference="175" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[9,10]" valueReference="176" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,1]" valueReference="177" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,2]" valueReference="178" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,3]" valueReference="179" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,4]" valueReference="180" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,5]" valueReference="181" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,6]" valueReference="182" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,7]" valueReference="183" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,8]" valueReference="184" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,9]" valueReference="185" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_kinetic_matrix[10,10]" valueReference="186" description="Kinetic friction coefficient, row i = temperature i, column j = velocity j (TemperatureVelocityDependent)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="interpolation_method" valueReference="187" description="Table interpolation" causality="parameter" variability="fixed">
      <Enumeration declaredType="Interpolation" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="extrapolation_method" valueReference="188" description="Table extrapolation" causality="parameter" variability="fixed">
      <Enumeration declaredType="Extrapolation" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="initial_state" valueReference="189" description="Clutch state at the start" causality="parameter" variability="fixed">
      <Enumeration declaredType="InitialState" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="thermal_mass" valueReference="190" description="Heat capacity of the clutch (thermal models)" causality="parameter" variability="fixed">
      <Real declaredType="HeatCapacity" unit="J/K" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_start" valueReference="191" description="Initial temperature" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="delta_p_start" valueReference="192" description="Initial shift linkage position (ConservingPort)" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ring_hub_backlash" valueReference="193" description="Axial clearance before the cone contacts the cup (ConservingPort)" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" min="0" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="k_hard_stop" valueReference="194" description="Ring stop (contact) stiffness (ConservingPort)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" min="0" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="c_hard_stop" valueReference="195" description="Ring stop (contact) damping (ConservingPort)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" min="0" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="translational_viscous_coefficient" valueReference="196" description="Shift linkage viscous friction (ConservingPort)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="enable_hard_stop" valueReference="197" description="Hard stop behind the fully disengaged position (ConservingPort)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="linkage_travel_direction" valueReference="198" description="Which linkage displacement engages the clutch (ConservingPort)" causality="parameter" variability="fixed">
      <Enumeration declaredType="LinkageTravelDirection" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi_B)" valueReference="199" description="Time derivative of phi_B, the state derivative of Model Exchange (equals w_B)" causality="local" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" derivative="8"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi_F)" valueReference="200" description="Time derivative of phi_F (equals w_F)" causality="local" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_B)" valueReference="201" description="Angular acceleration of the drive shaft B" causality="local" variability="continuous">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="6"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_F)" valueReference="202" description="Angular acceleration of the driven shaft F" causality="local" variability="continuous">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="7"/>
    </ScalarVariable>
    <ScalarVariable name="der(E_loss)" valueReference="203" description="Time derivative of E_loss: the dissipated power of the current mode" causality="local" variability="continuous">
      <Real declaredType="Power" unit="W" derivative="19"/>
    </ScalarVariable>
    <ScalarVariable name="der(T)" valueReference="204" description="Time derivative of the clutch temperature T (0 in non-thermal models)" causality="local" variability="continuous">
      <Real declaredType="TemperatureRate" unit="K/s" derivative="20"/>
    </ScalarVariable>
    <ScalarVariable name="der(X)" valueReference="205" description="Shift linkage speed (0 with shift_linkage_model = PhysicalSignal)" causality="local" variability="continuous">
      <Real declaredType="Velocity" unit="m/s" derivative="21"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="6"/>
      <Unknown index="7" dependencies="7"/>
      <Unknown index="8" dependencies="8"/>
      <Unknown index="9" dependencies="9"/>
      <Unknown index="10" dependencies="6 7"/>
      <Unknown index="11" dependencies="1 2 3 4 6 7 20 21"/>
      <Unknown index="12" dependencies="3 4 6 7 20 21"/>
      <Unknown index="13" dependencies="3 4 6 7 20 21"/>
      <Unknown index="14" dependencies="3 4 21"/>
      <Unknown index="15" dependencies="1 2 3 4 6 7 20 21"/>
      <Unknown index="16" dependencies="1 2 3 4 6 7 20 21"/>
      <Unknown index="17" dependencies="3 4 6 7 20 21"/>
      <Unknown index="18" dependencies="3 4 6 7 20 21"/>
      <Unknown index="19" dependencies="19"/>
      <Unknown index="20" dependencies="20"/>
      <Unknown index="21" dependencies="21"/>
    </Outputs>
    <Derivatives>
      <Unknown index="200" dependencies="6"/>
      <Unknown index="201" dependencies="7"/>
      <Unknown index="202" dependencies="1 2 3 4 6 7 20 21"/>
      <Unknown index="203" dependencies="1 2 3 4 6 7 20 21"/>
      <Unknown index="204" dependencies="3 4 6 7 20 21"/>
      <Unknown index="205" dependencies="3 4 5 6 7 20 21"/>
      <Unknown index="206" dependencies="4 21"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="203"/>
      <Unknown index="204"/>
      <Unknown index="205"/>
      <Unknown index="206"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
