<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="feedthrough"
                     guid="{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a02}"
                     description="y = u for each type, with direct feedthrough"
                     generationTool="hand-written (Lifeline test FMU)">
  <CoSimulation modelIdentifier="feedthrough" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.5"/>
  <ModelVariables>
    <ScalarVariable name="u_real" valueReference="0" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_integer" valueReference="1" causality="input" variability="discrete">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="u_boolean" valueReference="2" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="u_string" valueReference="3" causality="input" variability="discrete">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="y_real" valueReference="4" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="y_integer" valueReference="5" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="y_boolean" valueReference="6" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="y_string" valueReference="7" causality="output" variability="discrete">
      <String/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1" dependenciesKind="fixed"/>
      <Unknown index="6" dependencies="2" dependenciesKind="fixed"/>
      <Unknown index="7" dependencies="3" dependenciesKind="fixed"/>
      <Unknown index="8" dependencies="4" dependenciesKind="fixed"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1"/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies="3"/>
      <Unknown index="8" dependencies="4"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
