<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AftcController" guid="{73feb7b0-3647-967e-7a09-d4cf549c22e1}" description="Adaptive fault-tolerant control with prescribed performance (asymmetric time-varying BLF, Fourier-series approximation, nonlinear disturbance observer) of a continuum robot, with PID and AFFTC baselines, after Xu, Actuators 2024, 13(7), 267" author="crf contributors" version="0.2.0" generationTool="crf 0.2.0 (generated from the variable table)" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="AftcController" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <CoSimulation modelIdentifier="AftcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1/N"><BaseUnit kg="-1" m="-1" s="2"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.s/rad"><BaseUnit kg="1" m="1" s="-1" rad="-1"/></Unit>
    <Unit name="N.s2/rad2"><BaseUnit kg="1" m="1" rad="-2"/></Unit>
    <Unit name="N/(rad.s)"><BaseUnit kg="1" m="1" s="-3" rad="-1"/></Unit>
    <Unit name="N/rad"><BaseUnit kg="1" m="1" s="-2" rad="-1"/></Unit>
    <Unit name="Pa"><BaseUnit kg="1" m="-1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="rad2/s3"><BaseUnit s="-3" rad="2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Algorithm" description="Control law in the controller slot">
      <Enumeration>
        <Item name="AFTC" value="1" description="The paper&apos;s adaptive fault-tolerant control (BLF + FAT + disturbance observer)"/>
        <Item name="PID" value="2" description="PID baseline (docs/equations.md §11)"/>
        <Item name="AFFTC" value="3" description="Adaptive fuzzy fault-tolerant baseline, completion of docs/equations.md §12"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="PsiForm" description="Reading of the observer function Psi(e2) (docs/equations.md §8)">
      <Enumeration>
        <Item name="P1" value="1" description="Psi = a e2^2 + b e2, as printed"/>
        <Item name="P3" value="3" description="Psi = a e2 |e2| + b e2, odd and monotone"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="BarrierForm" description="AFFTC barrier variable z (docs/equations.md §12)">
      <Enumeration>
        <Item name="Symmetric" value="1" description="z = s, |s| &lt; b (executable completion)"/>
        <Item name="Shifted" value="2" description="z = s -/+ b as printed (not executable from the paper&apos;s initial state)"/>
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
    <ScalarVariable name="theta" valueReference="0" description="Measured bending angle theta" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="phi" valueReference="1" description="Measured bending-plane angle phi" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta_dot" valueReference="2" description="Measured bending angle rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="phi_dot" valueReference="3" description="Measured bending-plane angle rate" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u_F1" valueReference="4" description="Commanded force on theta: control law (28) for AFTC, within [u_F_min1, u_F_max1] when output_limit_enabled" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="u_F2" valueReference="5" description="Commanded force on phi: control law (28) for AFTC, within [u_F_min2, u_F_max2] when output_limit_enabled" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="theta_d" valueReference="6" description="Desired theta_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="phi_d" valueReference="7" description="Desired phi_d" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="e1_1" valueReference="8" description="Tracking error e1 = theta - theta_d (8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="e1_2" valueReference="9" description="Tracking error e1 = phi - phi_d (8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="k_b1" valueReference="10" description="Lower bound k_b(t) &lt; 0 on e1_1 (13)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="k_b2" valueReference="11" description="Lower bound k_b(t) &lt; 0 on e1_2 (13)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="k_c1" valueReference="12" description="Upper bound k_c(t) &gt; 0 on e1_1 (14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="k_c2" valueReference="13" description="Upper bound k_c(t) &gt; 0 on e1_2 (14)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="mu1" valueReference="14" description="Normalised error mu (18) of theta; &gt;= 1 means the bound is violated" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="mu2" valueReference="15" description="Normalised error mu (18) of phi; &gt;= 1 means the bound is violated" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="delta_hat1" valueReference="16" description="AFTC: disturbance estimate delta_hat (33) on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="delta_hat2" valueReference="17" description="AFTC: disturbance estimate delta_hat (33) on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="fat1" valueReference="18" description="AFTC: FAT output W_hat^T phi (25) on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="fat2" valueReference="19" description="AFTC: FAT output W_hat^T phi (25) on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="bound_ok" valueReference="20" description="e1 strictly inside (k_b, k_c) on both joints at this sample" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="eta1_1" valueReference="21" description="AFTC: virtual control eta1 (21) on theta; PID/AFFTC: theta_d_dot" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="eta1_2" valueReference="22" description="AFTC: virtual control eta1 (21) on phi; PID/AFFTC: phi_d_dot" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="e2_1" valueReference="23" description="AFTC: e2 = theta_dot - eta1 (9); PID/AFFTC: velocity error" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e2_2" valueReference="24" description="AFTC: e2 = phi_dot - eta1 (9); PID/AFFTC: velocity error" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="s1" valueReference="25" description="AFFTC: sliding variable s = lambda_b e + e_dot on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="s2" valueReference="26" description="AFFTC: sliding variable s = lambda_b e + e_dot on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="fuzzy1" valueReference="27" description="AFFTC: fuzzy-system output on theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="fuzzy2" valueReference="28" description="AFFTC: fuzzy-system output on phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="samples_outside" valueReference="29" description="Committed samples with e1 on or outside the bounds" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="barrier_clamps" valueReference="30" description="Committed samples whose barrier had to be clamped (docs/equations.md §13)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="algorithm" valueReference="31" description="Control law (the items of Algorithm)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Algorithm" start="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="theta_d_offset" valueReference="32" description="theta_d offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="theta_d_cos_amplitude" valueReference="33" description="theta_d cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="-1.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="theta_d_sin_amplitude" valueReference="34" description="theta_d sine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="theta_d_omega" valueReference="35" description="theta_d angular frequency (pi/35)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.08975979010256552"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="phi_d_offset" valueReference="36" description="phi_d offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="phi_d_cos_amplitude" valueReference="37" description="phi_d cosine amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="phi_d_sin_amplitude" valueReference="38" description="phi_d sine amplitude (2 pi/3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="2.0943951023931953"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="phi_d_omega" valueReference="39" description="phi_d angular frequency (pi/40)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.07853981633974483"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="k_b_amplitude1" valueReference="40" description="k_b on theta: amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" max="0.0" start="-0.12"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="k_b_amplitude2" valueReference="41" description="k_b on phi: amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" max="0.0" start="-0.13"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="k_b_offset1" valueReference="42" description="k_b on theta: final value k_b(inf) &lt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" max="0.0" start="-0.03"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="k_b_offset2" valueReference="43" description="k_b on phi: final value k_b(inf) &lt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" max="0.0" start="-0.05"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="k_b_rate" valueReference="44" description="k_b decay rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="k_c_amplitude1" valueReference="45" description="k_c on theta: amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.45"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="k_c_amplitude2" valueReference="46" description="k_c on phi: amplitude" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="k_c_offset1" valueReference="47" description="k_c on theta: final value k_c(inf) &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.05"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="k_c_offset2" valueReference="48" description="k_c on phi: final value k_c(inf) &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" start="0.07"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="k_c_rate" valueReference="49" description="k_c decay rate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="K1_1" valueReference="50" description="AFTC: K1 of the virtual control (21), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="K1_2" valueReference="51" description="AFTC: K1 of the virtual control (21), phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="5.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="K2_1" valueReference="52" description="AFTC: K2 of the control law (28), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="K2_2" valueReference="53" description="AFTC: K2 of the control law (28), phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="chi_s" valueReference="54" description="AFTC: chi_s of Lambda1 (22)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="0.5"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="gamma1" valueReference="55" description="AFTC: leakage gamma of the adaptation law (26), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/N" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="gamma2" valueReference="56" description="AFTC: leakage gamma of (26), phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/N" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Gamma1" valueReference="57" description="AFTC: adaptation gain Gamma of (26), theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="Gamma2" valueReference="58" description="AFTC: adaptation gain Gamma of (26), phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="omega_f" valueReference="59" description="AFTC: base frequency of the Fourier basis (25), pi/6" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="psi" valueReference="60" description="AFTC: reading of Psi(e2) (the items of PsiForm)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="PsiForm" start="1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="psi_quadratic" valueReference="61" description="AFTC: a of Psi = a e2^2 + b e2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s2/rad2" start="3.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="psi_linear" valueReference="62" description="AFTC: b of Psi = a e2^2 + b e2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="aftc_anti_windup" valueReference="63" description="AFTC: the observer (32) sees u_F clamped at aftc_limit (anti-windup; inactive below the limit)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="aftc_limit1" valueReference="64" description="AFTC: actuator range the anti-windup assumes, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-9" start="50.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="aftc_limit2" valueReference="65" description="AFTC: actuator range the anti-windup assumes, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-9" start="50.0"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="Kp1" valueReference="66" description="PID: proportional gain, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="Kp2" valueReference="67" description="PID: proportional gain, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/rad" min="0.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="Ki1" valueReference="68" description="PID: integral gain, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/(rad.s)" min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="Ki2" valueReference="69" description="PID: integral gain, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/(rad.s)" min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="Kd1" valueReference="70" description="PID: derivative gain, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="Kd2" valueReference="71" description="PID: derivative gain, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/rad" min="0.0" start="20.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="pid_saturate" valueReference="72" description="PID: clamp |u_F| at pid_limit" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="pid_limit1" valueReference="73" description="PID: output limit, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="pid_limit2" valueReference="74" description="PID: output limit, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="pid_anti_windup" valueReference="75" description="PID: freeze the integral while saturated" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="afftc_k_c" valueReference="76" description="AFFTC: sliding gain k_c" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="8.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="lambda_b" valueReference="77" description="AFFTC: lambda_b of s = lambda_b e + e_dot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="0.0" start="6.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="c_a" valueReference="78" description="AFFTC: barrier gain c_a" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad2/s3" min="0.0" start="3.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="b1" valueReference="79" description="AFFTC: barrier width b, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="b2" valueReference="80" description="AFFTC: barrier width b, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.6"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="varpi1" valueReference="81" description="AFFTC: admissible |s(0)|, theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="varpi2" valueReference="82" description="AFFTC: admissible |s(0)|, phi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="Gamma_f" valueReference="83" description="AFFTC: fuzzy adaptation gain" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="sigma_f" valueReference="84" description="AFFTC: sigma-modification" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="afftc_barrier" valueReference="85" description="AFFTC: barrier variable (the items of BarrierForm)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="BarrierForm" start="1"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="nominal_length" valueReference="86" description="Nominal model: backbone length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-6" start="0.21"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="nominal_pitch_radius" valueReference="87" description="Nominal model: pitch radius" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="nominal_r_norm" valueReference="88" description="Nominal model: force-equivalent lever arm" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-9" start="0.005"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="nominal_disks" valueReference="89" description="Nominal model: moving disks" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="32" start="10"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="nominal_disk_diameter" valueReference="90" description="Nominal model: disk diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.016"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="nominal_spacer_thickness" valueReference="91" description="Nominal model: spacer thickness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.003"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="nominal_end_disk_thickness" valueReference="92" description="Nominal model: end disk thickness" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.005"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="nominal_disk_density" valueReference="93" description="Nominal model: disk density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="2700.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="nominal_tip_mass" valueReference="94" description="Nominal model: tool mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="nominal_youngs_modulus" valueReference="95" description="Nominal model: Young&apos;s modulus" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="0.0" start="60000000000.0"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="nominal_primary_diameter" valueReference="96" description="Nominal model: primary backbone diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="nominal_secondary_diameter" valueReference="97" description="Nominal model: secondary backbone diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.0008"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="nominal_backbone_density" valueReference="98" description="Nominal model: backbone density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.0" start="6450.0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="nominal_gravity_x" valueReference="99" description="Nominal model: gravity x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="nominal_gravity_y" valueReference="100" description="Nominal model: gravity y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="nominal_gravity_z" valueReference="101" description="Nominal model: gravity z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="-9.81"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="nominal_epsilon_gen" valueReference="102" description="Nominal model: regularising inertia" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-12" start="0.0001"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="u_F_raw1" valueReference="103" description="The law&apos;s command on theta before the output limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="u_F_raw2" valueReference="104" description="The law&apos;s command on phi before the output limit" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="samples_limited" valueReference="105" description="Committed samples whose u_F the output limit clamped on at least one joint" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="output_limit_enabled" valueReference="106" description="Clamp the output u_F to [u_F_min, u_F_max] (whatever the algorithm)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="u_F_min1" valueReference="107" description="Most negative u_F1 the controller emits" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" max="0.0" start="-50.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="u_F_min2" valueReference="108" description="Most negative u_F2 the controller emits" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" max="0.0" start="-50.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="u_F_max1" valueReference="109" description="Most positive u_F1 the controller emits (&gt; u_F_min1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="u_F_max2" valueReference="110" description="Most positive u_F2 the controller emits (&gt; u_F_min2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.0" start="50.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="sample_period" valueReference="112" description="Model Exchange: sample period T, samples at startTime + k T (Co-Simulation samples at every communication point)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-9" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="17" dependencies="1 3" dependenciesKind="dependent dependent"/>
      <Unknown index="18" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies="1 2" dependenciesKind="dependent dependent"/>
      <Unknown index="22" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="23" dependencies="2" dependenciesKind="dependent"/>
      <Unknown index="24" dependencies="1 3" dependenciesKind="dependent dependent"/>
      <Unknown index="25" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="26" dependencies="1 3" dependenciesKind="dependent dependent"/>
      <Unknown index="27" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="28" dependencies="1 3" dependenciesKind="dependent dependent"/>
      <Unknown index="29" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="104" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="105" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="106" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
