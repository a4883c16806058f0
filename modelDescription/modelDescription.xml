<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="NylonLine" guid="{e5c3029d-dc81-d3aa-ad09-b63ea9d69f21}"
  description="McCarty (AFFDL 1978) empirical dynamic model of a nylon parachute material, one line"
  version="0.1.0" generationTool="madlot fmu-build" license="MIT OR Apache-2.0"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="NylonLine" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="ft" factor="3.280839895013123"/>
      <DisplayUnit name="in" factor="39.37007874015748"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="ft/s" factor="3.280839895013123"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="lbf" factor="0.2248089430997105"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: rejected calls and their reasons"/>
    <Category name="logStatusWarning" description="Warnings: the model left its range of validity (once per excursion, whatever the debug setting)"/>
    <Category name="logEvents" description="Events: initialization, rupture, resets, state restores"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="relativeVelocity" valueReference="1" description="Relative velocity of the line's ends, positive when they move apart (held over a step: length moves as length + relativeVelocity*tau)" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="ft/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="length" valueReference="2" description="Current length of the line at the start of the step" causality="input" variability="continuous">
      <Real unit="m" displayUnit="ft" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="tension" valueReference="3" description="Total tension (for fabric: stress times width)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="lbf"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="strain" valueReference="4" description="Engineering strain on the unstretched length (EL); 0 while the line is slack (shorter than unstretchedLength)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="creepStrain" valueReference="5" description="Creep strain (EC), integrated by the unit" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="residualStrain" valueReference="6" description="Residual strain (ELR)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="maxStrain" valueReference="7" description="Largest loading strain of the history (ELM: strain less creep strain), so below strain while the line has crept" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="unstretchedLength" valueReference="8" description="Original unstressed length LO" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="width" valueReference="9" description="Sample width (fabrics only; ignored for a cord); by default the width of the report's fabric samples, estimated from Table 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="in" min="0.0" start="0.05511799999999999"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="KRL" valueReference="10" description="Residual strain factor (1 in the published model)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="KCR" valueReference="11" description="Creep rate factor (1 in the published model)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="KDP" valueReference="12" description="Unloading decrement factor (1 in the published model)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="ruptureStrain" valueReference="13" description="Strain at which the line ruptures, if rupture is on" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.25"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="rupture" valueReference="14" description="Opt-in rupture: the tension is zero for good once strain reaches ruptureStrain" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="velocityFromLength" valueReference="16" description="For masters that cannot give relativeVelocity: the unit derives it from the change of length over the last step (zero on the first) and ignores the relativeVelocity input" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="material" valueReference="15" description="cord, warp, fill, or a material file: absolute, or relative to the FMU's resources/ first, then to the working directory" causality="parameter" variability="fixed" initial="exact">
      <String start="cord"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="1 2"/>
      <Unknown index="4" dependencies="2"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="2"/>
      <Unknown index="7" dependencies="2"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies="1 2 8 9 10 12 13 14 16"/>
      <Unknown index="4" dependencies="2 8"/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="2 8 10 16"/>
      <Unknown index="7" dependencies="2 8"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
