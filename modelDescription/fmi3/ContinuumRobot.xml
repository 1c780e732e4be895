<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ContinuumRobot" instantiationToken="{2cf69c3e-be2f-7b57-ed18-d6473d6277b8}" description="2-DOF multi-backbone continuum robot (constant-curvature Lagrange model) with mass uncertainty, friction, disturbance and actuator faults, after Xu, Actuators 2024, 13(7), 267" author="crf contributors" version="0.2.0" generationTool="crf 0.2.0 (generated from the variable table)" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="ContinuumRobot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="ContinuumRobot" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <EnumerationType name="Integrator" description="The plant&apos;s fixed-step scheme inside a communication step (docs/model.md §6)">
      <Item name="RK6" value="1" description="Butcher&apos;s 7-stage sixth-order Runge-Kutta: 7 evaluations per internal step"/>
      <Item name="RK4" value="2" description="Classical fourth-order Runge-Kutta: 4 evaluations per internal step"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: bad arguments, illegal call sequences, failed steps"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logEvents" description="Fault onset and end, stuck actuator, saturation and output-limit episodes, first bound exit"/>
    <Category name="logCalls" description="Every FMI call (debug trace)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="u_F1" valueReference="0" description="Commanded driving force of the theta actuator (force-equivalent, docs/model.md §3)" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="u_F2" valueReference="1" description="Commanded driving force of the phi actuator (force-equivalent, docs/model.md §3)" causality="input" variability="continuous" unit="N" start="0.0"/>
    <Float64 name="theta" valueReference="2" description="Bending angle theta" causality="output" variability="continuous" initial="calculated" unit="rad" nominal="1.0"/>
    <Float64 name="phi" valueReference="3" description="Bending-plane angle phi" causality="output" variability="continuous" initial="calculated" unit="rad" nominal="1.0"/>
    <Float64 name="theta_dot" valueReference="4" description="Bending angle rate" causality="output" variability="continuous" initial="calculated" unit="rad/s" nominal="1.0"/>
    <Float64 name="phi_dot" valueReference="5" description="Bending-plane angle rate" causality="output" variability="continuous" initial="calculated" unit="rad/s" nominal="1.0"/>
    <Float64 name="u1" valueReference="6" description="Force applied by actuator 1 after saturation and fault, u = rho sat(u_F) + varsigma (6); Co-Simulation: held over the last step" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="u2" valueReference="7" description="Force applied by actuator 2 after saturation and fault (6); Co-Simulation: held over the last step" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="d1" valueReference="8" description="External disturbance on theta" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="d2" valueReference="9" description="External disturbance on phi" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="xi1" valueReference="10" description="True lumped unknown term Delta xi of (7) on theta; Co-Simulation: for the force of the last step" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="xi2" valueReference="11" description="True lumped unknown term Delta xi of (7) on phi; Co-Simulation: for the force of the last step" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="F_b1" valueReference="12" description="Friction on theta" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="F_b2" valueReference="13" description="Friction on phi" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="length" valueReference="14" description="Backbone length L (paper)" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-6" start="0.21"/>
    <Float64 name="pitch_radius" valueReference="15" description="Pitch radius r of the secondary backbones (paper)" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.005"/>
    <Float64 name="r_norm" valueReference="16" description="Lever arm of the force-equivalent units (docs/model.md §3); 1 gives N.m" causality="parameter" variability="fixed" initial="exact" unit="m" min="1e-9" start="0.005"/>
    <Int32 name="disks" valueReference="17" description="Moving disks (spacers plus end disk), equally spaced" causality="parameter" variability="fixed" initial="exact" min="1" max="32" start="10"/>
    <Float64 name="disk_diameter" valueReference="18" description="Disk diameter" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.016"/>
    <Float64 name="spacer_thickness" valueReference="19" description="Spacer disk thickness" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.003"/>
    <Float64 name="end_disk_thickness" valueReference="20" description="End disk thickness" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.005"/>
    <Float64 name="disk_density" valueReference="21" description="Disk density (Al 6061)" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="0.0" start="2700.0"/>
    <Float64 name="tip_mass" valueReference="22" description="Tool point mass at the end disk" causality="parameter" variability="fixed" initial="exact" unit="kg" min="0.0" start="0.02"/>
    <Float64 name="youngs_modulus" valueReference="23" description="Young&apos;s modulus of the NiTi backbones" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="0.0" start="60000000000.0"/>
    <Float64 name="primary_diameter" valueReference="24" description="Primary backbone diameter" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.001"/>
    <Float64 name="secondary_diameter" valueReference="25" description="Secondary backbone diameter" causality="parameter" variability="fixed" initial="exact" unit="m" min="0.0" start="0.0008"/>
    <Float64 name="backbone_density" valueReference="26" description="Backbone density (NiTi)" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" min="0.0" start="6450.0"/>
    <Float64 name="gravity_x" valueReference="27" description="Gravity, base-frame x component" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="0.0"/>
    <Float64 name="gravity_y" valueReference="28" description="Gravity, base-frame y component" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="0.0"/>
    <Float64 name="gravity_z" valueReference="29" description="Gravity, base-frame z component (robot upright)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="-9.81"/>
    <Float64 name="epsilon_gen" valueReference="30" description="Regularising inertia added to M (docs/model.md §4)" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="1e-12" start="0.0001"/>
    <Float64 name="mass_factor" valueReference="31" description="True masses and inertias = nominal x mass_factor (docs/model.md §5)" causality="parameter" variability="fixed" initial="exact" min="1e-6" start="1.2"/>
    <Boolean name="friction_enabled" valueReference="32" description="Apply the friction F_b" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="friction_viscous1" valueReference="33" description="Viscous friction on theta" causality="parameter" variability="fixed" initial="exact" unit="N.s/rad" start="0.2"/>
    <Float64 name="friction_viscous2" valueReference="34" description="Viscous friction on phi" causality="parameter" variability="fixed" initial="exact" unit="N.s/rad" start="1.3"/>
    <Float64 name="friction_theta_sin_amplitude" valueReference="35" description="a1 of a1 sin(w1 theta) on theta" causality="parameter" variability="fixed" initial="exact" unit="N" start="-0.7"/>
    <Float64 name="friction_theta_sin_frequency" valueReference="36" description="w1 of a1 sin(w1 theta)" causality="parameter" variability="fixed" initial="exact" unit="1/rad" start="5.0"/>
    <Float64 name="friction_phi_cos_amplitude" valueReference="37" description="a2 of a2 cos(w2 theta_dot) on phi" causality="parameter" variability="fixed" initial="exact" unit="N" start="1.6"/>
    <Float64 name="friction_phi_cos_frequency" valueReference="38" description="w2 of a2 cos(w2 theta_dot)" causality="parameter" variability="fixed" initial="exact" unit="s/rad" start="3.0"/>
    <Boolean name="disturbance_enabled" valueReference="39" description="Apply the disturbance d" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="d1_omega1" valueReference="40" description="d1, first harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="1.0"/>
    <Float64 name="d1_sin1" valueReference="41" description="d1, first harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="2.0"/>
    <Float64 name="d1_cos1" valueReference="42" description="d1, first harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="-1.0"/>
    <Float64 name="d1_omega2" valueReference="43" description="d1, second harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.0"/>
    <Float64 name="d1_sin2" valueReference="44" description="d1, second harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.0"/>
    <Float64 name="d1_cos2" valueReference="45" description="d1, second harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.0"/>
    <Float64 name="d2_omega1" valueReference="46" description="d2, first harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="1.0"/>
    <Float64 name="d2_sin1" valueReference="47" description="d2, first harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="5.0"/>
    <Float64 name="d2_cos1" valueReference="48" description="d2, first harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.0"/>
    <Float64 name="d2_omega2" valueReference="49" description="d2, second harmonic: angular frequency" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="2.0"/>
    <Float64 name="d2_sin2" valueReference="50" description="d2, second harmonic: sine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="1.0"/>
    <Float64 name="d2_cos2" valueReference="51" description="d2, second harmonic: cosine amplitude" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.0"/>
    <Boolean name="fault_enabled" valueReference="52" description="Apply the actuator faults" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="fault_onset" valueReference="53" description="Fault onset time; the integrator lands on it" causality="parameter" variability="fixed" initial="exact" unit="s" start="10.0"/>
    <Float64 name="rho_mean1" valueReference="54" description="rho1 = rho_mean1 + rho_sin1 sin(w t) + rho_cos1 cos(w t) after the onset" causality="parameter" variability="fixed" initial="exact" start="0.7"/>
    <Float64 name="rho_mean2" valueReference="55" description="rho2 = rho_mean2 + rho_sin2 sin(w t) + rho_cos2 cos(w t) after the onset" causality="parameter" variability="fixed" initial="exact" start="0.5"/>
    <Float64 name="rho_sin1" valueReference="56" description="Sine amplitude of rho1" causality="parameter" variability="fixed" initial="exact" start="0.1"/>
    <Float64 name="rho_sin2" valueReference="57" description="Sine amplitude of rho2" causality="parameter" variability="fixed" initial="exact" start="0.0"/>
    <Float64 name="rho_cos1" valueReference="58" description="Cosine amplitude of rho1" causality="parameter" variability="fixed" initial="exact" start="0.0"/>
    <Float64 name="rho_cos2" valueReference="59" description="Cosine amplitude of rho2" causality="parameter" variability="fixed" initial="exact" start="0.2"/>
    <Float64 name="rho_omega" valueReference="60" description="Angular frequency w of the gain faults" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="1.0"/>
    <Float64 name="bias1" valueReference="61" description="Bias force varsigma1 after the onset" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.6"/>
    <Float64 name="bias2" valueReference="62" description="Bias force varsigma2 after the onset" causality="parameter" variability="fixed" initial="exact" unit="N" start="0.8"/>
    <Boolean name="fault_recovers" valueReference="63" description="The gain and bias fault ends at fault_end (healthy again)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="fault_end" valueReference="64" description="End of the gain and bias fault when fault_recovers; the integrator lands on it" causality="parameter" variability="fixed" initial="exact" unit="s" start="60.0"/>
    <Boolean name="stuck_enabled" valueReference="65" description="One actuator delivers nothing of its command (rho = 0) over the stuck window" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Int32 name="stuck_joint" valueReference="66" description="The stuck actuator: 1 (theta) or 2 (phi)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Float64 name="stuck_start" valueReference="67" description="Start of the stuck window" causality="parameter" variability="fixed" initial="exact" unit="s" start="10.0"/>
    <Float64 name="stuck_duration" valueReference="68" description="Length of the stuck window" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-9" start="1.0"/>
    <Boolean name="actuator_limit_enabled" valueReference="69" description="Saturate the commanded force at the actuator limit" causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="actuator_limit1" valueReference="70" description="Force range of actuator 1, |u_F1| &lt;= limit" causality="parameter" variability="fixed" initial="exact" unit="N" min="1e-9" start="50.0"/>
    <Float64 name="actuator_limit2" valueReference="71" description="Force range of actuator 2, |u_F2| &lt;= limit" causality="parameter" variability="fixed" initial="exact" unit="N" min="1e-9" start="50.0"/>
    <Float64 name="theta0" valueReference="72" description="Initial theta" causality="parameter" variability="fixed" initial="exact" unit="rad" start="0.0"/>
    <Float64 name="phi0" valueReference="73" description="Initial phi" causality="parameter" variability="fixed" initial="exact" unit="rad" start="0.0"/>
    <Float64 name="theta_dot0" valueReference="74" description="Initial theta rate" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.0"/>
    <Float64 name="phi_dot0" valueReference="75" description="Initial phi rate" causality="parameter" variability="fixed" initial="exact" unit="rad/s" start="0.0"/>
    <Enumeration name="integrator" valueReference="76" description="Integration scheme (the items of Integrator)" causality="parameter" variability="fixed" initial="exact" declaredType="Integrator" start="1"/>
    <Float64 name="internal_step" valueReference="77" description="Largest integrator step inside a communication step" causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-9" start="0.001"/>
    <Float64 name="der(theta)" valueReference="79" description="Derivative of theta (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="2"/>
    <Float64 name="der(phi)" valueReference="80" description="Derivative of phi (Model Exchange)" causality="local" variability="continuous" initial="calculated" unit="rad/s" derivative="3"/>
    <Float64 name="der(theta_dot)" valueReference="81" description="Bending angle acceleration, (1) solved for theta_ddot" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="4"/>
    <Float64 name="der(phi_dot)" valueReference="82" description="Bending-plane angle acceleration, (1) solved for phi_ddot" causality="local" variability="continuous" initial="calculated" unit="rad/s2" derivative="5"/>
    <Float64 name="time" valueReference="78" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies="0" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies="0 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="11" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="12" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <Output valueReference="13" dependencies="4 5" dependenciesKind="dependent dependent"/>
    <ContinuousStateDerivative valueReference="79" dependencies="4" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="80" dependencies="5" dependenciesKind="dependent"/>
    <ContinuousStateDerivative valueReference="81" dependencies="0 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="82" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="79"/>
    <InitialUnknown valueReference="80"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
  </ModelStructure>
</fmiModelDescription>
