<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="missing_functions"
                     guid="{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a05}"
                     generationTool="hand-written (Lifeline test FMU)">
  <CoSimulation modelIdentifier="missing_functions"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output">
      <Real/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
