<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Parachute" guid="{38ef1ca2-4ed8-06d7-9f25-e96ef303c453}"
  description="Canopy and payload on one axis, moved by gravity, drag and N suspension lines (each a NylonLine), for McCarty's (AFFDL 1978) line model"
  version="0.1.0" generationTool="madlot fmu-build" license="MIT OR Apache-2.0"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Parachute" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="ft" factor="3.280839895013123"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="ft/s" factor="3.280839895013123"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="g" factor="0.10197162129779283"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="lbf" factor="0.2248089430997105"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="slug" factor="0.06852176585679176"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="ft2" factor="10.763910416709722"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: rejected calls and their reasons"/>
    <Category name="logStatusWarning" description="Warnings: the model left its range of validity (once per excursion, whatever the debug setting)"/>
    <Category name="logEvents" description="Events: initialization, rupture, resets, state restores"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" stepSize="0.0001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="canopyMass" valueReference="1" description="Mass of the canopy (and what moves with it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="12.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="payloadMass" valueReference="2" description="Mass of the payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="100.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="nominalDiameter" valueReference="3" description="Nominal diameter D0 of the canopy (S0 = pi D0^2 / 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" min="0.0" start="8.5344"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="dragCoefficient" valueReference="4" description="Drag coefficient CD0 of the open canopy on S0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="0.75"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="snatchDragArea" valueReference="5" description="Drag area of the canopy at line stretch, before it fills" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" displayUnit="ft2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="fillingConstant" valueReference="6" description="Filling constant n of the filling time tf = n D0 / V0 (Knacke; flat circular about 8)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="fillingExponent" valueReference="7" description="Exponent j of the drag area's rise, CdS(t) = CdS_s + (CD0 S0 - CdS_s) (t/tf)^j" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="payloadDragArea" valueReference="8" description="Drag area of the payload" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" displayUnit="ft2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="coneAngle" valueReference="9" description="Half angle between each line and the axis (length and axial force follow from it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.0" start="0.3490658503988659"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="lineLength" valueReference="10" description="Length of the lines at line stretch (straight, from the payload to the skirt)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="ft" min="0.0" start="6.7056000000000004"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="initialVelocity" valueReference="11" description="Payload velocity along the axis at line stretch, V0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="ft/s" start="60.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="snatchVelocity" valueReference="12" description="Payload velocity less canopy velocity at line stretch" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="ft/s" start="5.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="airDensity" valueReference="13" description="Air density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="1.225"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="gravity" valueReference="14" description="Component of gravity along the axis (the direction of travel)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="9.80665"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="rig" valueReference="15" description="Rig mode: the canopy held still and all drag off, so the payload hangs on the lines as the drop-test sled does" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="extrapolateTensions" valueReference="16" description="Extrapolate each line's tension linearly from the last two communication points over a step (instead of holding it)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="canopyPosition" valueReference="100" description="Canopy position along the axis (0 at line stretch)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="canopyVelocity" valueReference="101" description="Canopy velocity along the axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="payloadPosition" valueReference="102" description="Payload position along the axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="payloadVelocity" valueReference="103" description="Payload velocity along the axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="axialForce" valueReference="104" description="Total axial force of the lines, from the tensions of the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="lbf"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="canopyDragArea" valueReference="105" description="Canopy drag area CdS now" causality="output" variability="continuous" initial="calculated">
      <Real unit="m2" displayUnit="ft2"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="payloadDeceleration" valueReference="106" description="Payload deceleration (positive when slowing down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2" displayUnit="g"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="dynamicPressure" valueReference="107" description="Dynamic pressure on the payload, rho V^2 / 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="line[1].tension" valueReference="1000" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="line[1].length" valueReference="1001" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="line[1].relativeVelocity" valueReference="1002" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="line[2].tension" valueReference="1010" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="line[2].length" valueReference="1011" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="line[2].relativeVelocity" valueReference="1012" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="line[3].tension" valueReference="1020" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="line[3].length" valueReference="1021" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="line[3].relativeVelocity" valueReference="1022" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="line[4].tension" valueReference="1030" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="line[4].length" valueReference="1031" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="line[4].relativeVelocity" valueReference="1032" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="line[5].tension" valueReference="1040" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="line[5].length" valueReference="1041" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="line[5].relativeVelocity" valueReference="1042" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="line[6].tension" valueReference="1050" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="line[6].length" valueReference="1051" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="line[6].relativeVelocity" valueReference="1052" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="line[7].tension" valueReference="1060" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="line[7].length" valueReference="1061" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="line[7].relativeVelocity" valueReference="1062" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="line[8].tension" valueReference="1070" description="Tension of this line (from its NylonLine's tension)" causality="input" variability="continuous">
      <Real unit="N" displayUnit="lbf" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="line[8].length" valueReference="1071" description="Length of this line (to its NylonLine's length)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="ft"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="line[8].relativeVelocity" valueReference="1072" description="Rate of lengthening of this line (to its NylonLine's relativeVelocity)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="ft/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="17" dependencies="9 10 11 12 15"/>
      <Unknown index="18" dependencies="9 10 11 12 15"/>
      <Unknown index="19" dependencies="9 10 11 12 15"/>
      <Unknown index="20" dependencies="9 10 11 12 15"/>
      <Unknown index="21" dependencies="9 10 11 12 15"/>
      <Unknown index="22" dependencies="9 10 11 12 15"/>
      <Unknown index="23" dependencies="9 10 11 12 15"/>
      <Unknown index="24" dependencies="9 10 11 12 15"/>
      <Unknown index="26" dependencies="10"/>
      <Unknown index="27" dependencies="9 10 11 12 15"/>
      <Unknown index="29" dependencies="10"/>
      <Unknown index="30" dependencies="9 10 11 12 15"/>
      <Unknown index="32" dependencies="10"/>
      <Unknown index="33" dependencies="9 10 11 12 15"/>
      <Unknown index="35" dependencies="10"/>
      <Unknown index="36" dependencies="9 10 11 12 15"/>
      <Unknown index="38" dependencies="10"/>
      <Unknown index="39" dependencies="9 10 11 12 15"/>
      <Unknown index="41" dependencies="10"/>
      <Unknown index="42" dependencies="9 10 11 12 15"/>
      <Unknown index="44" dependencies="10"/>
      <Unknown index="45" dependencies="9 10 11 12 15"/>
      <Unknown index="47" dependencies="10"/>
      <Unknown index="48" dependencies="9 10 11 12 15"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
