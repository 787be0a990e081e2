<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Dog" guid="{cd44510b-4e5c-527e-b0b2-f4065ee3b483}" description="Dog Clutch (Engee1DMechanical.Clutches.Dog) between two rigid shafts: external torques in, speeds and angles out" author="clutch-fmu developers" version="0.1.0" copyright="Copyright (c) 2026 the clutch-fmu developers" license="MIT OR Apache-2.0" generationTool="clutch-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="12">
  <ModelExchange modelIdentifier="Dog" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="Dog" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="J/K">
      <BaseUnit kg="1" m="2" s="-2" K="-1"/>
      <DisplayUnit name="kJ/K" factor="0.001"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="K/s">
      <BaseUnit s="-1" K="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Dimensionless">
      <Real quantity="Dimensionless" unit="1"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m" displayUnit="mm"/>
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
    <SimpleType name="MomentOfInertia">
      <Real quantity="MomentOfInertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="TranslationalSpringConstant">
      <Real quantity="TranslationalSpringConstant" unit="N/m"/>
    </SimpleType>
    <SimpleType name="TranslationalDampingConstant">
      <Real quantity="TranslationalDampingConstant" unit="N.s/m"/>
    </SimpleType>
    <SimpleType name="FrictionCoefficient">
      <Real quantity="FrictionCoefficient" unit="1"/>
    </SimpleType>
    <SimpleType name="Velocity">
      <Real quantity="Velocity" unit="m/s"/>
    </SimpleType>
    <SimpleType name="HeatCapacity">
      <Real quantity="HeatCapacity" unit="J/K"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
    </SimpleType>
    <SimpleType name="TemperatureRate">
      <Real quantity="TemperatureRate" unit="K/s"/>
    </SimpleType>
    <SimpleType name="TorqueTransmissionModel" description="How the dog clutch transmits torque">
      <Enumeration>
        <Item name="TwoMode" value="1" description="engaged or disengaged by a command"/>
        <Item name="FrictionClutchApproximation" value="2" description="a friction clutch whose torque limit follows the tooth overlap"/>
        <Item name="DynamicWithBacklash" value="3" description="teeth with backlash, torsional compliance and contact forces"/>
        <Item name="DynamicModal" value="4" description="engagement modes with the engagement block of the shift linkage"/>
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
    <SimpleType name="TwoModeShiftLinkageModel" description="How the two-mode clutch is commanded">
      <Enumeration>
        <Item name="LogicControlled" value="1" description="engage while the input S is above 0.5"/>
        <Item name="PhysicalSignal" value="2" description="engage while the prescribed linkage position x_S gives enough tooth overlap"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="ShiftLinkageModel" description="How the shift linkage applies the engagement">
      <Enumeration>
        <Item name="PhysicalSignal" value="1" description="normal force (Cone) or linkage position (Dog) from an input"/>
        <Item name="ConservingPort" value="2" description="shift linkage driven by a force input, with its position as output"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="LinkageTravelDirection" description="Which shift linkage displacement engages the clutch">
      <Enumeration>
        <Item name="Positive" value="1" description="positive displacement engages"/>
        <Item name="Negative" value="2" description="negative displacement engages"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="InitialState" description="Clutch state at the start">
      <Enumeration>
        <Item name="Unlocked" value="1" description="slipping or free"/>
        <Item name="Locked" value="2" description="shafts locked together"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Mode changes (lock, unlock, reversal) with the times they are located at"/>
    <Category name="logStatusWarning" description="Why a call returned fmi2Warning (on unless switched off)"/>
    <Category name="logStatusError" description="Why a call returned fmi2Error or fmi2Fatal (on unless switched off)"/>
    <Category name="logAll" description="All messages, including each life-cycle call and integrator statistics per step"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="0.1" tolerance="0.000001" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="tau_R" valueReference="0" description="External torque on the ring (input) shaft R" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_H" valueReference="1" description="External torque on the hub (output) shaft H" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="S" valueReference="2" description="Logic shift command (TwoMode, LogicControlled): engage while S &gt; 0.5" causality="input" variability="continuous">
      <Real declaredType="Dimensionless" unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="x_S" valueReference="3" description="Prescribed shift linkage position (physical-signal control)" causality="input" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.013000000000000001"/>
    </ScalarVariable>
    <ScalarVariable name="F_S" valueReference="4" description="Force on the shift linkage (conserving-port control, DynamicModal)" causality="input" variability="continuous">
      <Real declaredType="Force" unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_T" valueReference="5" description="Heat flow into thermal port T (FrictionClutchApproximation with has_thermal_port)" causality="input" variability="continuous">
      <Real declaredType="HeatFlowRate" unit="W" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w_R" valueReference="6" description="Speed of the ring shaft R" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="w_H" valueReference="7" description="Speed of the hub shaft H" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="phi_R" valueReference="8" description="Angle of the ring shaft R" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="phi_H" valueReference="9" description="Angle of the hub shaft H" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="10" description="Relative speed w_H - w_R" causality="output" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <ScalarVariable name="dphi" valueReference="11" description="Relative angle phi_H - phi_R" causality="output" variability="continuous">
      <Real declaredType="Angle" unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="tau" valueReference="12" description="Torque the clutch applies to the hub; the ring receives -tau" causality="output" variability="continuous">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="X" valueReference="13" description="Shift linkage position (TwoMode LogicControlled: ring_hub_backlash + tooth_height when engaged, else 0)" causality="output" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="engaged" valueReference="14" description="Teeth engaged: torque can be transmitted" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="locked" valueReference="15" description="Shafts locked together" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="16" description="Model-specific state (dog.md): TwoMode 0 disengaged, 1 engaged; FrictionClutchApproximation -1 slipping with w &lt; 0, 0 locked, +1 slipping with w &gt; 0; DynamicWithBacklash 0 disengaged, 1 blocked, 2 free play, 3 teeth in contact; DynamicModal 0 disengaged, 1 blocked, 2 static contact, 3 engaged" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="F_linkage" valueReference="17" description="Force the clutch exerts on the shift linkage" causality="output" variability="continuous">
      <Real declaredType="Force" unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="P_loss" valueReference="18" description="Dissipated power" causality="output" variability="continuous">
      <Real declaredType="Power" unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="E_loss" valueReference="19" description="Energy dissipated since the start, including impacts at engagement" causality="output" variability="continuous">
      <Real declaredType="Energy" unit="J"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="20" description="Temperature (FrictionClutchApproximation with has_thermal_port; else temperature_start)" causality="output" variability="continuous">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC"/>
    </ScalarVariable>
    <ScalarVariable name="J_R" valueReference="21" description="Inertia of the ring side R" causality="parameter" variability="fixed">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="J_H" valueReference="22" description="Inertia of the hub side H" causality="parameter" variability="fixed">
      <Real declaredType="MomentOfInertia" unit="kg.m2" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="w_R_start" valueReference="23" description="Initial speed of the ring shaft R" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="104.71975511965977"/>
    </ScalarVariable>
    <ScalarVariable name="w_H_start" valueReference="24" description="Initial speed of the hub shaft H" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="104.40559585430078"/>
    </ScalarVariable>
    <ScalarVariable name="torque_transmission_model" valueReference="25" description="Torque transmission model" causality="parameter" variability="fixed">
      <Enumeration declaredType="TorqueTransmissionModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="w_threshold" valueReference="26" description="Engagement speed threshold: the teeth engage only below this relative speed (TwoMode, DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0.5235987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="has_thermal_port" valueReference="27" description="Thermal port (FrictionClutchApproximation)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="teeth_mean_radius" valueReference="28" description="Clutch teeth mean radius" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_const" valueReference="29" description="Maximum transmitted torque (FrictionClutchApproximation without thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="n_T" valueReference="30" description="Length of temperature_vector and T_max_vector" causality="parameter" variability="fixed">
      <Integer min="1" max="10" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[1]" valueReference="31" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="280"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[2]" valueReference="32" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[3]" valueReference="33" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="320"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[4]" valueReference="34" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[5]" valueReference="35" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[6]" valueReference="36" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[7]" valueReference="37" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[8]" valueReference="38" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[9]" valueReference="39" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_vector[10]" valueReference="40" description="Temperature breakpoints, strictly increasing (FrictionClutchApproximation with thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[1]" valueReference="41" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[2]" valueReference="42" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="1050"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[3]" valueReference="43" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[4]" valueReference="44" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[5]" valueReference="45" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[6]" valueReference="46" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[7]" valueReference="47" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[8]" valueReference="48" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[9]" valueReference="49" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="T_max_vector[10]" valueReference="50" description="Maximum transmitted torque at temperature_vector" causality="parameter" variability="fixed">
      <Real declaredType="Torque" unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="interpolation_method" valueReference="51" description="Table interpolation" causality="parameter" variability="fixed">
      <Enumeration declaredType="Interpolation" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="extrapolation_method" valueReference="52" description="Table extrapolation" causality="parameter" variability="fixed">
      <Enumeration declaredType="Extrapolation" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="teeth_count" valueReference="53" description="Number of teeth (integer valued, DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Real declaredType="Dimensionless" unit="1" start="6"/>
    </ScalarVariable>
    <ScalarVariable name="delta_phi_backlash" valueReference="54" description="Rotational backlash, the total play between the teeth (DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0.17453292519943295"/>
    </ScalarVariable>
    <ScalarVariable name="k_backlash" valueReference="55" description="Torsional stiffness of the teeth in contact (DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="C_backlash" valueReference="56" description="Torsional damping of the teeth in contact (DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="two_mode_shift_linkage_model" valueReference="57" description="Abstract shift linkage control (TwoMode)" causality="parameter" variability="fixed">
      <Enumeration declaredType="TwoModeShiftLinkageModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="tooth_height" valueReference="58" description="Tooth height" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="ring_hub_backlash" valueReference="59" description="Ring-hub clearance when disengaged" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="shift_linkage_model" valueReference="60" description="Shift linkage control (FrictionClutchApproximation, DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Enumeration declaredType="ShiftLinkageModel" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="enable_hard_stop" valueReference="61" description="Hard stop at the back of the shift linkage (conserving port)" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="k_hard_stop" valueReference="62" description="Ring stop stiffness (conserving port)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" start="1000000"/>
    </ScalarVariable>
    <ScalarVariable name="c_hard_stop" valueReference="63" description="Ring stop damping (conserving port)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="1000"/>
    </ScalarVariable>
    <ScalarVariable name="translational_viscous_coefficient" valueReference="64" description="Shift linkage viscous friction coefficient (conserving port)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="tooth_to_tooth_kinetic_friction_coefficient" valueReference="65" description="Tooth-tooth kinetic friction coefficient on the linkage (DynamicWithBacklash, conserving port)" causality="parameter" variability="fixed">
      <Real declaredType="FrictionCoefficient" unit="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="engaged_viscous_coefficient" valueReference="66" description="Shift linkage viscous friction when engaged (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="disengaged_viscous_coefficient" valueReference="67" description="Shift linkage viscous friction when disengaged (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="v_static_contact_threshold" valueReference="68" description="Static contact speed threshold of the linkage at the engagement block (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="Velocity" unit="m/s" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="F_static_contact_release_threshold" valueReference="69" description="Static contact release force threshold (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="Force" unit="N" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="linkage_travel_direction" valueReference="70" description="Which linkage displacement engages the clutch" causality="parameter" variability="fixed">
      <Enumeration declaredType="LinkageTravelDirection" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="overlap_length_threshold" valueReference="71" description="Tooth overlap to engage" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0.003"/>
    </ScalarVariable>
    <ScalarVariable name="delta_w_threshold" valueReference="72" description="Maximum engagement speed: above it the linkage is blocked at the teeth (conserving port; 1e10 stands for no limit)" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="10000000000"/>
    </ScalarVariable>
    <ScalarVariable name="k_engagement" valueReference="73" description="Engagement block stiffness (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalSpringConstant" unit="N/m" start="10000000"/>
    </ScalarVariable>
    <ScalarVariable name="C_engagement" valueReference="74" description="Engagement block damping (DynamicModal)" causality="parameter" variability="fixed">
      <Real declaredType="TranslationalDampingConstant" unit="N.s/m" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="delta_p_start" valueReference="75" description="Initial shift linkage position (conserving port)" causality="parameter" variability="fixed">
      <Real declaredType="Length" unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initial_state" valueReference="76" description="Clutch state at the start (FrictionClutchApproximation, DynamicWithBacklash)" causality="parameter" variability="fixed">
      <Enumeration declaredType="InitialState" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="delta_phi_start" valueReference="77" description="Initial ring-hub offset angle phi_H - phi_R" causality="parameter" variability="fixed">
      <Real declaredType="Angle" unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="thermal_mass" valueReference="78" description="Heat capacity of the clutch (thermal port)" causality="parameter" variability="fixed">
      <Real declaredType="HeatCapacity" unit="J/K" start="50000"/>
    </ScalarVariable>
    <ScalarVariable name="temperature_start" valueReference="79" description="Initial temperature" causality="parameter" variability="fixed">
      <Real declaredType="ThermodynamicTemperature" unit="K" displayUnit="degC" start="300"/>
    </ScalarVariable>
    <ScalarVariable name="w_tol" valueReference="80" description="Lock velocity tolerance of the friction clutch approximation" causality="parameter" variability="fixed">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="v_threshold" valueReference="81" description="Smoothing velocity of the tooth-tooth friction (tanh)" causality="parameter" variability="fixed">
      <Real declaredType="Velocity" unit="m/s" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="x_linkage" valueReference="82" description="Shift linkage position along the engaging direction: the conserving port's continuous state in Model Exchange (0 where S, x_S or a command prescribes the linkage)" causality="local" variability="continuous">
      <Real declaredType="Length" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi_R)" valueReference="83" description="Time derivative of phi_R, the state derivative of Model Exchange (equals w_R)" causality="local" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" derivative="9"/>
    </ScalarVariable>
    <ScalarVariable name="der(phi_H)" valueReference="84" description="Time derivative of phi_H (equals w_H)" causality="local" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" displayUnit="rpm" derivative="10"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_R)" valueReference="85" description="Angular acceleration of the ring shaft R" causality="local" variability="continuous">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="7"/>
    </ScalarVariable>
    <ScalarVariable name="der(w_H)" valueReference="86" description="Angular acceleration of the hub shaft H" causality="local" variability="continuous">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="8"/>
    </ScalarVariable>
    <ScalarVariable name="der(E_loss)" valueReference="87" description="Time derivative of E_loss: the dissipated power of the current mode" causality="local" variability="continuous">
      <Real declaredType="Power" unit="W" derivative="20"/>
    </ScalarVariable>
    <ScalarVariable name="der(T)" valueReference="88" description="Time derivative of the temperature T (0 without the thermal port)" causality="local" variability="continuous">
      <Real declaredType="TemperatureRate" unit="K/s" derivative="21"/>
    </ScalarVariable>
    <ScalarVariable name="der(x_linkage)" valueReference="89" description="Shift linkage speed along the engaging direction (0 where the linkage is prescribed)" causality="local" variability="continuous">
      <Real declaredType="Velocity" unit="m/s" derivative="83"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies="7"/>
      <Unknown index="8" dependencies="8"/>
      <Unknown index="9" dependencies="9"/>
      <Unknown index="10" dependencies="10"/>
      <Unknown index="11" dependencies="7 8"/>
      <Unknown index="12" dependencies="9 10"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="20" dependencies="20"/>
      <Unknown index="21" dependencies="21"/>
    </Outputs>
    <Derivatives>
      <Unknown index="84" dependencies="7"/>
      <Unknown index="85" dependencies="8"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 20 21 83"/>
    </Derivatives>
    <InitialUnknowns>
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
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
