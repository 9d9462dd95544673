<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="exp_decay"
  guid="{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a01}"
  description="Exponential decay x' = -k x, stepped with its exact solution"
  generationTool="hand-written (Lifeline test FMU)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <CoSimulation
    modelIdentifier="exp_decay"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous"
                    initial="calculated" description="the decaying quantity">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed"
                    description="decay rate">
      <Real unit="1/s" start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="x0" valueReference="2" causality="parameter" variability="fixed"
                    description="initial value">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
