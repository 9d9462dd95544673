<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="hang_at"
                     guid="{6f0ac2d4-51b4-4c8e-9a57-0d1c2e3f4a06}"
                     description="x = time; the step that starts at t &gt;= t_hang never returns"
                     generationTool="hand-written (Lifeline test FMU)">
  <CoSimulation modelIdentifier="hang_at"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="t_hang" valueReference="1" causality="parameter" variability="fixed">
      <Real unit="s" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
