<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Floor" guid="{f1005000-be7c-4c1a-9b2e-000000000001}" description="A rotating inertia with viscous drag, explicit Euler: the yardstick of benches/master.rs (floor.c)" generationTool="hand-written" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="floor" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="tau" valueReference="0" description="Drive torque" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_load" valueReference="1" description="Load torque" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="2" description="Speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="3" description="Angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="P_drag" valueReference="4" description="Power dissipated by the viscous drag" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <ScalarVariable name="direction" valueReference="5" description="Direction of rotation: -1, 0, +1" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="moving" valueReference="6" description="The inertia turns (|w| above 1e-6 rad/s)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="J" valueReference="7" description="Inertia (positive)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="8" description="Viscous drag coefficient (not negative)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="w_start" valueReference="9" description="Initial speed" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="phi_start" valueReference="10" description="Initial angle" causality="parameter" variability="fixed">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="substeps" valueReference="11" description="Euler steps per communication step (1 to 1000000)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="drag" valueReference="12" description="Viscous drag on" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="10"/>
      <Unknown index="4" dependencies="11"/>
      <Unknown index="5" dependencies="9 10 13"/>
      <Unknown index="6" dependencies="10"/>
      <Unknown index="7" dependencies="10"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
