<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PcrWrench" instantiationToken="{0f1a248b-3a22-5c32-973a-a453c39064f2}" description="Wrench sensing of the 6-RUS parallel continuum robot (Cosserat rods): motor angles and measured motor torques -&gt; platform pose and external wrench with its covariance" version="0.1.0" license="MIT" generationTool="pcr-fmu 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PcrWrench" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N/rad">
      <BaseUnit kg="1" m="1" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m/m">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="Failure" description="why a solve failed (0: it converged)">
      <Item name="converged" value="0" description="the solve converged"/>
      <Item name="not_converged" value="1" description="not converged, no proof of unreachability (the solver gave up)"/>
      <Item name="fold" value="2" description="the solution branch followed from the last solution turns back before the inputs (out of reach along it)"/>
      <Item name="out_of_reach" value="3" description="a platform joint lies farther from its crank circle than a rod can span"/>
      <Item name="unstable" value="4" description="the equilibrium is unstable with the motors held, refused as asked (discard_unstable)"/>
      <Item name="singular" value="5" description="singular Jacobian or no initial guess from the rigid model"/>
      <Item name="invalid" value="6" description="invalid input or parameters (non-finite input, bad parameter, no solution or snapshot to work from)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="calls that return a warning"/>
    <Category name="logStatusDiscard" description="calls that return discard"/>
    <Category name="logStatusError" description="calls that return an error"/>
    <Category name="logStatusFatal" description="calls that return fatal (never used)"/>
    <Category name="logSolver" description="solver iterations and residuals of every solve"/>
    <Category name="logCalls" description="every FMI call"/>
    <Category name="logAll" description="all categories"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="p" valueReference="0" description="platform position p_e (x, y, z), world frame" causality="output" variability="continuous" initial="calculated" unit="m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="rpy" valueReference="3" description="platform orientation (roll about world x, pitch about world y, yaw about world z), ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll)" causality="output" variability="continuous" initial="calculated" unit="rad">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="quat" valueReference="6" description="platform orientation R_e as a unit quaternion (w, x, y, z), w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="q" valueReference="10" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg)" causality="input" variability="continuous" unit="rad" start="0.3949593287118372 0.3949593287118364 0.39495932871183465 0.3949593287118347 0.3949593287118349 0.3949593287118366">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="tau" valueReference="16" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium" causality="input" variability="continuous" unit="N.m" start="0.0648209219529697 0.06482092195296973 0.06482092195296978 0.0648209219529698 0.06482092195296982 0.06482092195296976">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="f_leg" valueReference="22" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame" causality="output" variability="continuous" initial="calculated" unit="N">
      <Dimension start="6"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_u" valueReference="40" description="universal-joint angles (q2, q3) of leg i (row i)" causality="output" variability="continuous" initial="calculated" unit="rad">
      <Dimension start="6"/>
      <Dimension start="2"/>
    </Float64>
    <Float64 name="F" valueReference="52" description="sensed external force on the platform at its origin (x, y, z), world frame" causality="output" variability="continuous" initial="calculated" unit="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="M" valueReference="55" description="sensed external moment on the platform about its origin (x, y, z), world frame" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="residual_norm" valueReference="58" description="max-norm of the residual of the solve (mixed units m, N, N.m)" causality="output" variability="continuous" initial="calculated"/>
    <Int32 name="iterations" valueReference="59" description="Newton iterations of the solve" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="converged" valueReference="60" description="true if the wrench was sensed; false: see failure" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="stable" valueReference="61" description="true if the solution is a stable equilibrium with the motors held: platform stiffness K positive definite and no rod unstable under its end constraints (false when the stability check is off)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="stability_margin" valueReference="62" description="smallest eigenvalue of the symmetric part of K with rotations scaled by the platform radius t/sqrt(3) (negative: unstable; NaN when the check is off)" causality="output" variability="continuous" initial="calculated" unit="N/m"/>
    <Float64 name="error_estimate" valueReference="63" description="estimated error of the primary outputs (discretisation plus the solver&apos;s residual), max-norm: q (rad) for the inverse problem, p (m) and rpy (rad) for the forward problem; at most the parameter accuracy where that is set" causality="output" variability="continuous" initial="calculated"/>
    <Boolean name="branch_changed" valueReference="64" description="true if the solve did not continue the branch of the previous solution (a cold restart or a jump of a joint angle by more than 0.5 rad)" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="failure" valueReference="65" description="why the last sensing failed, 0 if it converged: 1 not_converged, 2 solve_failed, 3 ill_conditioned, 4 invalid" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="F_std" valueReference="66" description="standard deviation of F (x, y, z) propagated from tau_std" causality="output" variability="continuous" initial="calculated" unit="N">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="M_std" valueReference="69" description="standard deviation of M (x, y, z) propagated from tau_std" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="condition" valueReference="72" description="condition number of dtau/d(F, M) with efforts in N.m and wrenches as (F l, M), l the platform radius (dimensionless)" causality="output" variability="continuous" initial="calculated"/>
    <Boolean name="ill_conditioned" valueReference="73" description="true if the condition number exceeds the limit (the estimate is refused)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="effort_residual" valueReference="74" description="max-norm of tau(F, M) - tau at the estimate (N.m for a crank, N for an insertion)" causality="output" variability="continuous" initial="calculated"/>
    <Int32 name="sensing_iterations" valueReference="75" description="Newton iterations on the wrench (forward solves accepted)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="b" valueReference="100" description="edge of the base triangle" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.21841"/>
    <Float64 name="D" valueReference="101" description="half spacing of a motor pair" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.0675"/>
    <Float64 name="t" valueReference="102" description="edge of the end-effector triangle" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.29711"/>
    <Float64 name="d" valueReference="103" description="half spacing of a spherical-joint pair on the platform" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.05374"/>
    <Float64 name="l1" valueReference="104" description="crank length (rigid)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.23164"/>
    <Float64 name="L" valueReference="105" description="rod length (stress-free arc length)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.53"/>
    <Float64 name="r" valueReference="106" description="rod radius (solid circular section)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.002"/>
    <Float64 name="E" valueReference="107" description="Young&apos;s modulus of the rods" causality="parameter" variability="fixed" initial="exact" unit="Pa" start="1.103e11"/>
    <Float64 name="nu" valueReference="108" description="Poisson&apos;s ratio of the rods, G = E / (2 (1 + nu))" causality="parameter" variability="fixed" initial="exact" start="0.31"/>
    <Float64 name="rho" valueReference="109" description="density of the rods" causality="parameter" variability="fixed" initial="exact" unit="kg/m3" start="4428.8"/>
    <Float64 name="kappa" valueReference="110" description="rod precurvature about the rod&apos;s local x axis, u* = (kappa, 0, 0)" causality="parameter" variability="fixed" initial="exact" unit="1/m" start="3.3333333333333335"/>
    <Float64 name="m_platform" valueReference="111" description="platform mass m_e, acting at the platform origin" causality="parameter" variability="fixed" initial="exact" unit="kg" start="0"/>
    <Float64 name="gravity" valueReference="112" description="gravitational acceleration (x, y, z), world frame" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="0 0 -9.81">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tolerance" valueReference="115" description="solver acceptance bound on the residual max-norm (mixed units m, N, N.m)" causality="parameter" variability="fixed" initial="exact" start="1e-10"/>
    <Int32 name="max_iterations" valueReference="116" description="iteration limit of one Newton solve" causality="parameter" variability="fixed" initial="exact" start="50"/>
    <Int32 name="rod_steps" valueReference="117" description="fixed number of Runge-Kutta (Dormand-Prince 8) steps along each rod" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Boolean name="legacy_bcs" valueReference="118" description="use the authors&apos; script boundary conditions (base moment (0, 0, mz), no p_e x W term)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="continue_on_failure" valueReference="119" description="on a failed solve, a step holds the last converged outputs and returns a warning instead of discard" causality="parameter" variability="tunable" initial="exact" start="false"/>
    <Boolean name="discard_unstable" valueReference="120" description="an unstable solution makes a step return discard (keeping the last stable state) instead of a warning" causality="parameter" variability="tunable" initial="exact" start="false"/>
    <Float64 name="accuracy" valueReference="121" description="requested accuracy of the primary outputs (rad for q and rpy, m for p): every solve&apos;s error_estimate at most this; 0: the automatic grid&apos;s discretisation part at most 1e-9" causality="parameter" variability="fixed" initial="exact" start="0"/>
    <Float64 name="tau_std" valueReference="122" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov" causality="parameter" variability="fixed" initial="exact" unit="N.m" start="0 0 0 0 0 0">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="K" valueReference="200" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off" causality="output" variability="continuous" initial="calculated">
      <Dimension start="6"/>
      <Dimension start="6"/>
    </Float64>
    <Float64 name="n0" valueReference="236" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame" causality="output" variability="continuous" initial="calculated" unit="N">
      <Dimension start="6"/>
      <Dimension start="3"/>
    </Float64>
    <Float64 name="mz" valueReference="254" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame)" causality="output" variability="continuous" initial="calculated" unit="N.m">
      <Dimension start="6"/>
    </Float64>
    <Float64 name="W_cov" valueReference="300" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block)" causality="output" variability="continuous" initial="calculated">
      <Dimension start="6"/>
      <Dimension start="6"/>
    </Float64>
    <Float64 name="time" valueReference="1000" description="simulation time (advanced by the steps in Co-Simulation, set by the importer in Model Exchange)" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies="10 16"/>
    <Output valueReference="3" dependencies="10 16"/>
    <Output valueReference="6" dependencies="10 16"/>
    <Output valueReference="22" dependencies="10 16"/>
    <Output valueReference="40" dependencies="10 16"/>
    <Output valueReference="52" dependencies="10 16"/>
    <Output valueReference="55" dependencies="10 16"/>
    <Output valueReference="58" dependencies="10 16"/>
    <Output valueReference="59" dependencies="10 16"/>
    <Output valueReference="60" dependencies="10 16"/>
    <Output valueReference="61" dependencies="10 16"/>
    <Output valueReference="62" dependencies="10 16"/>
    <Output valueReference="63" dependencies="10 16"/>
    <Output valueReference="64" dependencies="10 16"/>
    <Output valueReference="65" dependencies="10 16"/>
    <Output valueReference="66" dependencies="10 16"/>
    <Output valueReference="69" dependencies="10 16"/>
    <Output valueReference="72" dependencies="10 16"/>
    <Output valueReference="73" dependencies="10 16"/>
    <Output valueReference="74" dependencies="10 16"/>
    <Output valueReference="75" dependencies="10 16"/>
    <Output valueReference="200" dependencies="10 16"/>
    <Output valueReference="236" dependencies="10 16"/>
    <Output valueReference="254" dependencies="10 16"/>
    <Output valueReference="300" dependencies="10 16"/>
    <InitialUnknown valueReference="0" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="3" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="6" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="22" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="40" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="52" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="55" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="58" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="59" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="60" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="61" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="62" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="63" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="64" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="65" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="66" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="69" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="72" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="73" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="74" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="75" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="200" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="236" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="254" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
    <InitialUnknown valueReference="300" dependencies="10 16 100 101 102 103 104 105 106 107 108 109 110 111 112 115 116 117 118 121 122"/>
  </ModelStructure>
</fmiModelDescription>
