<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ContinuumRobot" guid="{2cf69c3e-be2f-7b57-ed18-d6473d6277b8}" description="2-DOF multi-backbone continuum robot (constant-curvature Lagrange model) with mass uncertainty, friction, disturbance and actuator faults, after Xu, Actuators 2024, 13(7), 267" author="crf contributors" version="0.2.0" generationTool="crf 0.2.0 (generated from the variable table)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="ContinuumRobot" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="ContinuumRobot" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/rad"><BaseUnit rad="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.s/rad"><BaseUnit kg="1" m="1" s="-1" rad="-1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="s/rad"><BaseUnit s="1" rad="-1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Integrator" description="The plant&apos;s fixed-step scheme inside a communication step (docs/model.md §6)">
      <Enumeration>
        <Item name="RK6" value="1" description="Butcher&apos;s 7-stage sixth-order Runge-Kutta: 7 evaluations per internal step"/>
        <Item name="RK4" value="2" description="Classical fourth-order Runge-Kutta: 4 evaluations per internal step"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: bad arguments, illegal call sequences, failed steps"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logEvents" description="Fault onset and end, stuck actuator, saturation and output-limit episodes, first bound exit"/>
    <Category name="logCalls" description="Every FMI call (debug trace)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="u_F1" valueReference="0" description="Commanded driving force of the theta actuator (force-equivalent, docs/model.md §3)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u_F2" valueReference="1" description="Commanded driving force of the phi actuator (force-equivalent, docs/model.md §3)" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta" valueReference="2" description="Bending angle theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="phi" valueReference="3" description="Bending-plane angle phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_dot" valueReference="4" description="Bending angle rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="phi_dot" valueReference="5" description="Bending-plane angle rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" nominal="1.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="u1" valueReference="6" description="Force applied by actuator 1 after saturation and fault, u = rho sat(u_F) + varsigma (6); Co-Simulation: held over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="u2" valueReference="7" description="Force applied by actuator 2 after saturation and fault (6); Co-Simulation: held over the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="d1" valueReference="8" description="External disturbance on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="d2" valueReference="9" description="External disturbance on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="xi1" valueReference="10" description="True lumped unknown term Delta xi of (7) on theta; Co-Simulation: for the force of the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="xi2" valueReference="11" description="True lumped unknown term Delta xi of (7) on phi; Co-Simulation: for the force of the last step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="F_b1" valueReference="12" description="Friction on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="F_b2" valueReference="13" description="Friction on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="length" valueReference="14" description="Backbone length L (paper)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-6" start="0.21"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="pitch_radius" valueReference="15" description="Pitch radius r of the secondary backbones (paper)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="r_norm" valueReference="16" description="Lever arm of the force-equivalent units (docs/model.md §3); 1 gives N.m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-9" start="0.005"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="disks" valueReference="17" description="Moving disks (spacers plus end disk), equally spaced" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="32" start="10"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="disk_diameter" valueReference="18" description="Disk diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.016"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="spacer_thickness" valueReference="19" description="Spacer disk thickness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.003"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="end_disk_thickness" valueReference="20" description="End disk thickness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="disk_density" valueReference="21" description="Disk density (Al 6061)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="2700.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="tip_mass" valueReference="22" description="Tool point mass at the end disk" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="youngs_modulus" valueReference="23" description="Young&apos;s modulus of the NiTi backbones" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="0.0" start="60000000000.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="primary_diameter" valueReference="24" description="Primary backbone diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="secondary_diameter" valueReference="25" description="Secondary backbone diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.0008"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="backbone_density" valueReference="26" description="Backbone density (NiTi)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="6450.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="gravity_x" valueReference="27" description="Gravity, base-frame x component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="gravity_y" valueReference="28" description="Gravity, base-frame y component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="gravity_z" valueReference="29" description="Gravity, base-frame z component (robot upright)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="-9.81"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="epsilon_gen" valueReference="30" description="Regularising inertia added to M (docs/model.md §4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" start="0.0001"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="mass_factor" valueReference="31" description="True masses and inertias = nominal x mass_factor (docs/model.md §5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" start="1.2"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="friction_enabled" valueReference="32" description="Apply the friction F_b" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="friction_viscous1" valueReference="33" description="Viscous friction on theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" start="0.2"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="friction_viscous2" valueReference="34" description="Viscous friction on phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" start="1.3"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="friction_theta_sin_amplitude" valueReference="35" description="a1 of a1 sin(w1 theta) on theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="-0.7"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="friction_theta_sin_frequency" valueReference="36" description="w1 of a1 sin(w1 theta)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" start="5.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="friction_phi_cos_amplitude" valueReference="37" description="a2 of a2 cos(w2 theta_dot) on phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="1.6"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="friction_phi_cos_frequency" valueReference="38" description="w2 of a2 cos(w2 theta_dot)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" start="3.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="disturbance_enabled" valueReference="39" description="Apply the disturbance d" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="d1_omega1" valueReference="40" description="d1, first harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="d1_sin1" valueReference="41" description="d1, first harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="2.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="d1_cos1" valueReference="42" description="d1, first harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="-1.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="d1_omega2" valueReference="43" description="d1, second harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="d1_sin2" valueReference="44" description="d1, second harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="d1_cos2" valueReference="45" description="d1, second harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="d2_omega1" valueReference="46" description="d2, first harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="d2_sin1" valueReference="47" description="d2, first harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="5.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="d2_cos1" valueReference="48" description="d2, first harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="d2_omega2" valueReference="49" description="d2, second harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="2.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="d2_sin2" valueReference="50" description="d2, second harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="1.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="d2_cos2" valueReference="51" description="d2, second harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="fault_enabled" valueReference="52" description="Apply the actuator faults" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="fault_onset" valueReference="53" description="Fault onset time; the integrator lands on it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="rho_mean1" valueReference="54" description="rho1 = rho_mean1 + rho_sin1 sin(w t) + rho_cos1 cos(w t) after the onset" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="rho_mean2" valueReference="55" description="rho2 = rho_mean2 + rho_sin2 sin(w t) + rho_cos2 cos(w t) after the onset" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.5"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="rho_sin1" valueReference="56" description="Sine amplitude of rho1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="rho_sin2" valueReference="57" description="Sine amplitude of rho2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="rho_cos1" valueReference="58" description="Cosine amplitude of rho1" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="rho_cos2" valueReference="59" description="Cosine amplitude of rho2" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="rho_omega" valueReference="60" description="Angular frequency w of the gain faults" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="1.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="bias1" valueReference="61" description="Bias force varsigma1 after the onset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.6"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="bias2" valueReference="62" description="Bias force varsigma2 after the onset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="0.8"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="fault_recovers" valueReference="63" description="The gain and bias fault ends at fault_end (healthy again)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="fault_end" valueReference="64" description="End of the gain and bias fault when fault_recovers; the integrator lands on it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="60.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="stuck_enabled" valueReference="65" description="One actuator delivers nothing of its command (rho = 0) over the stuck window" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="stuck_joint" valueReference="66" description="The stuck actuator: 1 (theta) or 2 (phi)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="stuck_start" valueReference="67" description="Start of the stuck window" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="10.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="stuck_duration" valueReference="68" description="Length of the stuck window" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-9" start="1.0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="actuator_limit_enabled" valueReference="69" description="Saturate the commanded force at the actuator limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="actuator_limit1" valueReference="70" description="Force range of actuator 1, |u_F1| &lt;= limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-9" start="50.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="actuator_limit2" valueReference="71" description="Force range of actuator 2, |u_F2| &lt;= limit" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-9" start="50.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="theta0" valueReference="72" description="Initial theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="phi0" valueReference="73" description="Initial phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="theta_dot0" valueReference="74" description="Initial theta rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="phi_dot0" valueReference="75" description="Initial phi rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="integrator" valueReference="76" description="Integration scheme (the items of Integrator)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Integrator" start="1"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="internal_step" valueReference="77" description="Largest integrator step inside a communication step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-9" start="0.001"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="der(theta)" valueReference="79" description="Derivative of theta (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="3"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="der(phi)" valueReference="80" description="Derivative of phi (Model Exchange)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="der(theta_dot)" valueReference="81" description="Bending angle acceleration, (1) solved for theta_ddot" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="5"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="der(phi_dot)" valueReference="82" description="Bending-plane angle acceleration, (1) solved for phi_ddot" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="6"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="1 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies="3 5" dependenciesKind="dependent dependent"/>
      <Unknown index="14" dependencies="5 6" dependenciesKind="dependent dependent"/>
    </Outputs>
    <Derivatives>
      <Unknown index="79" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="80" dependencies="6" dependenciesKind="dependent"/>
      <Unknown index="81" dependencies="1 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="82" dependencies="2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
