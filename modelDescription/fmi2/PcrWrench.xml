<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PcrWrench" guid="{421bf16a-f81a-5363-81a3-acb797920748}" description="Wrench sensing of the 6-RUS parallel continuum robot (Cosserat rods): motor angles and measured motor torques -&gt; platform pose and external wrench with its covariance" version="0.1.0" license="MIT" generationTool="pcr-fmu 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="PcrWrench" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" completedIntegratorStepNotNeeded="true"/>
  <CoSimulation modelIdentifier="PcrWrench" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false"/>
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
    <SimpleType name="Failure" description="why a solve failed (0: it converged)">
      <Enumeration>
        <Item name="converged" value="0" description="the solve converged"/>
        <Item name="not_converged" value="1" description="not converged, no proof of unreachability (the solver gave up)"/>
        <Item name="fold" value="2" description="the solution branch followed from the last solution turns back before the inputs (out of reach along it)"/>
        <Item name="out_of_reach" value="3" description="a platform joint lies farther from its crank circle than a rod can span"/>
        <Item name="unstable" value="4" description="the equilibrium is unstable with the motors held, refused as asked (discard_unstable)"/>
        <Item name="singular" value="5" description="singular Jacobian or no initial guess from the rigid model"/>
        <Item name="invalid" value="6" description="invalid input or parameters (non-finite input, bad parameter, no solution or snapshot to work from)"/>
      </Enumeration>
    </SimpleType>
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
    <ScalarVariable name="p[1]" valueReference="0" description="platform position p_e (x, y, z), world frame; element p[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="1" description="platform position p_e (x, y, z), world frame; element p[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="2" description="platform position p_e (x, y, z), world frame; element p[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="rpy[1]" valueReference="3" description="platform orientation (roll about world x, pitch about world y, yaw about world z), ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll); element rpy[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rpy[2]" valueReference="4" description="platform orientation (roll about world x, pitch about world y, yaw about world z), ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll); element rpy[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="rpy[3]" valueReference="5" description="platform orientation (roll about world x, pitch about world y, yaw about world z), ZYX convention R_e = Rz(yaw) Ry(pitch) Rx(roll); element rpy[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="quat[1]" valueReference="6" description="platform orientation R_e as a unit quaternion (w, x, y, z), w &gt;= 0; element quat[1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[2]" valueReference="7" description="platform orientation R_e as a unit quaternion (w, x, y, z), w &gt;= 0; element quat[2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[3]" valueReference="8" description="platform orientation R_e as a unit quaternion (w, x, y, z), w &gt;= 0; element quat[3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[4]" valueReference="9" description="platform orientation R_e as a unit quaternion (w, x, y, z), w &gt;= 0; element quat[4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="10" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[1]" causality="input" variability="continuous">
      <Real unit="rad" start="0.3949593287118372"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="11" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[2]" causality="input" variability="continuous">
      <Real unit="rad" start="0.3949593287118364"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="12" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[3]" causality="input" variability="continuous">
      <Real unit="rad" start="0.39495932871183465"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="13" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[4]" causality="input" variability="continuous">
      <Real unit="rad" start="0.3949593287118347"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="14" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[5]" causality="input" variability="continuous">
      <Real unit="rad" start="0.3949593287118349"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="15" description="motor angles q1 of legs 1-6 about the motor axes (0: crank horizontal, pointing outwards; limits -20 deg .. 90 deg); element q[6]" causality="input" variability="continuous">
      <Real unit="rad" start="0.3949593287118366"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="16" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[1]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0648209219529697"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="17" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[2]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.06482092195296973"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="18" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[3]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.06482092195296978"/>
    </ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="19" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[4]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0648209219529698"/>
    </ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="20" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[5]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.06482092195296982"/>
    </ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="21" description="torques of motors 1-6 about their axes a_i = Rm_i e_x holding the cranks in equilibrium; element tau[6]" causality="input" variability="continuous">
      <Real unit="N.m" start="0.06482092195296976"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[1,1]" valueReference="22" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[1,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[1,2]" valueReference="23" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[1,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[1,3]" valueReference="24" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[1,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[2,1]" valueReference="25" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[2,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[2,2]" valueReference="26" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[2,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[2,3]" valueReference="27" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[2,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[3,1]" valueReference="28" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[3,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[3,2]" valueReference="29" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[3,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[3,3]" valueReference="30" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[3,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[4,1]" valueReference="31" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[4,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[4,2]" valueReference="32" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[4,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[4,3]" valueReference="33" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[4,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[5,1]" valueReference="34" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[5,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[5,2]" valueReference="35" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[5,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[5,3]" valueReference="36" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[5,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[6,1]" valueReference="37" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[6,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[6,2]" valueReference="38" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[6,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_leg[6,3]" valueReference="39" description="force of leg i on the platform f_i = -n_i(L) (row i: x, y, z), world frame; element f_leg[6,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[1,1]" valueReference="40" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[1,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[1,2]" valueReference="41" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[1,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[2,1]" valueReference="42" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[2,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[2,2]" valueReference="43" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[2,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[3,1]" valueReference="44" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[3,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[3,2]" valueReference="45" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[3,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[4,1]" valueReference="46" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[4,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[4,2]" valueReference="47" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[4,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[5,1]" valueReference="48" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[5,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[5,2]" valueReference="49" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[5,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[6,1]" valueReference="50" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[6,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_u[6,2]" valueReference="51" description="universal-joint angles (q2, q3) of leg i (row i); element q_u[6,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="F[1]" valueReference="52" description="sensed external force on the platform at its origin (x, y, z), world frame; element F[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F[2]" valueReference="53" description="sensed external force on the platform at its origin (x, y, z), world frame; element F[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F[3]" valueReference="54" description="sensed external force on the platform at its origin (x, y, z), world frame; element F[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="M[1]" valueReference="55" description="sensed external moment on the platform about its origin (x, y, z), world frame; element M[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="M[2]" valueReference="56" description="sensed external moment on the platform about its origin (x, y, z), world frame; element M[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="M[3]" valueReference="57" description="sensed external moment on the platform about its origin (x, y, z), world frame; element M[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="residual_norm" valueReference="58" description="max-norm of the residual of the solve (mixed units m, N, N.m)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="iterations" valueReference="59" description="Newton iterations of the solve" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="converged" valueReference="60" description="true if the wrench was sensed; false: see failure" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stable" valueReference="61" description="true if the solution is a stable equilibrium with the motors held: platform stiffness K positive definite and no rod unstable under its end constraints (false when the stability check is off)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stability_margin" valueReference="62" description="smallest eigenvalue of the symmetric part of K with rotations scaled by the platform radius t/sqrt(3) (negative: unstable; NaN when the check is off)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="error_estimate" valueReference="63" description="estimated error of the primary outputs (discretisation plus the solver&apos;s residual), max-norm: q (rad) for the inverse problem, p (m) and rpy (rad) for the forward problem; at most the parameter accuracy where that is set" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="branch_changed" valueReference="64" description="true if the solve did not continue the branch of the previous solution (a cold restart or a jump of a joint angle by more than 0.5 rad)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="failure" valueReference="65" description="why the last sensing failed, 0 if it converged: 1 not_converged, 2 solve_failed, 3 ill_conditioned, 4 invalid" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="F_std[1]" valueReference="66" description="standard deviation of F (x, y, z) propagated from tau_std; element F_std[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_std[2]" valueReference="67" description="standard deviation of F (x, y, z) propagated from tau_std; element F_std[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_std[3]" valueReference="68" description="standard deviation of F (x, y, z) propagated from tau_std; element F_std[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="M_std[1]" valueReference="69" description="standard deviation of M (x, y, z) propagated from tau_std; element M_std[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="M_std[2]" valueReference="70" description="standard deviation of M (x, y, z) propagated from tau_std; element M_std[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="M_std[3]" valueReference="71" description="standard deviation of M (x, y, z) propagated from tau_std; element M_std[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="condition" valueReference="72" description="condition number of dtau/d(F, M) with efforts in N.m and wrenches as (F l, M), l the platform radius (dimensionless)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="ill_conditioned" valueReference="73" description="true if the condition number exceeds the limit (the estimate is refused)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="effort_residual" valueReference="74" description="max-norm of tau(F, M) - tau at the estimate (N.m for a crank, N for an insertion)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="sensing_iterations" valueReference="75" description="Newton iterations on the wrench (forward solves accepted)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="b" valueReference="100" description="edge of the base triangle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.21841"/>
    </ScalarVariable>
    <ScalarVariable name="D" valueReference="101" description="half spacing of a motor pair" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0675"/>
    </ScalarVariable>
    <ScalarVariable name="t" valueReference="102" description="edge of the end-effector triangle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.29711"/>
    </ScalarVariable>
    <ScalarVariable name="d" valueReference="103" description="half spacing of a spherical-joint pair on the platform" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.05374"/>
    </ScalarVariable>
    <ScalarVariable name="l1" valueReference="104" description="crank length (rigid)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.23164"/>
    </ScalarVariable>
    <ScalarVariable name="L" valueReference="105" description="rod length (stress-free arc length)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.53"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="106" description="rod radius (solid circular section)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="E" valueReference="107" description="Young&apos;s modulus of the rods" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="1.103e11"/>
    </ScalarVariable>
    <ScalarVariable name="nu" valueReference="108" description="Poisson&apos;s ratio of the rods, G = E / (2 (1 + nu))" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.31"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="109" description="density of the rods" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="4428.8"/>
    </ScalarVariable>
    <ScalarVariable name="kappa" valueReference="110" description="rod precurvature about the rod&apos;s local x axis, u* = (kappa, 0, 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" start="3.3333333333333335"/>
    </ScalarVariable>
    <ScalarVariable name="m_platform" valueReference="111" description="platform mass m_e, acting at the platform origin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[1]" valueReference="112" description="gravitational acceleration (x, y, z), world frame; element gravity[1]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[2]" valueReference="113" description="gravitational acceleration (x, y, z), world frame; element gravity[2]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravity[3]" valueReference="114" description="gravitational acceleration (x, y, z), world frame; element gravity[3]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="-9.81"/>
    </ScalarVariable>
    <ScalarVariable name="tolerance" valueReference="115" description="solver acceptance bound on the residual max-norm (mixed units m, N, N.m)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e-10"/>
    </ScalarVariable>
    <ScalarVariable name="max_iterations" valueReference="116" description="iteration limit of one Newton solve" causality="parameter" variability="fixed" initial="exact">
      <Integer start="50"/>
    </ScalarVariable>
    <ScalarVariable name="rod_steps" valueReference="117" description="fixed number of Runge-Kutta (Dormand-Prince 8) steps along each rod" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="legacy_bcs" valueReference="118" description="use the authors&apos; script boundary conditions (base moment (0, 0, mz), no p_e x W term)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="continue_on_failure" valueReference="119" description="on a failed solve, a step holds the last converged outputs and returns a warning instead of discard" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="discard_unstable" valueReference="120" description="an unstable solution makes a step return discard (keeping the last stable state) instead of a warning" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="accuracy" valueReference="121" description="requested accuracy of the primary outputs (rad for q and rpy, m for p): every solve&apos;s error_estimate at most this; 0: the automatic grid&apos;s discretisation part at most 1e-9" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[1]" valueReference="122" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[1]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[2]" valueReference="123" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[2]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[3]" valueReference="124" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[3]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[4]" valueReference="125" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[4]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[5]" valueReference="126" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[5]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_std[6]" valueReference="127" description="standard deviations of the measured efforts tau (N.m for a crank, N for an insertion), independent errors: the covariance W_cov; element tau_std[6]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,1]" valueReference="200" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,2]" valueReference="201" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,3]" valueReference="202" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,4]" valueReference="203" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,5]" valueReference="204" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[1,6]" valueReference="205" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[1,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,1]" valueReference="206" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,2]" valueReference="207" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,3]" valueReference="208" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,4]" valueReference="209" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,5]" valueReference="210" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[2,6]" valueReference="211" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[2,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,1]" valueReference="212" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,2]" valueReference="213" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,3]" valueReference="214" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,4]" valueReference="215" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,5]" valueReference="216" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[3,6]" valueReference="217" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[3,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,1]" valueReference="218" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,2]" valueReference="219" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,3]" valueReference="220" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,4]" valueReference="221" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,5]" valueReference="222" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[4,6]" valueReference="223" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[4,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,1]" valueReference="224" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,2]" valueReference="225" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,3]" valueReference="226" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,4]" valueReference="227" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,5]" valueReference="228" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[5,6]" valueReference="229" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[5,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,1]" valueReference="230" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,2]" valueReference="231" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,3]" valueReference="232" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/m"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,4]" valueReference="233" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,5]" valueReference="234" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K[6,6]" valueReference="235" description="platform stiffness with the motors held, K = d(F, M)/d(p, theta): change of the external wrench (at the platform origin, world frame) per platform displacement along equilibria, theta a world-frame rotation vector; rows F_x, F_y, F_z, M_x, M_y, M_z, columns x, y, z, theta_x, theta_y, theta_z; units N/m, N/rad (rows 1-3), N.m/m, N.m/rad (rows 4-6); NaN when the stability check is off; element K[6,6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="n0[1,1]" valueReference="236" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[1,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[1,2]" valueReference="237" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[1,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[1,3]" valueReference="238" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[1,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[2,1]" valueReference="239" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[2,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[2,2]" valueReference="240" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[2,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[2,3]" valueReference="241" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[2,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[3,1]" valueReference="242" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[3,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[3,2]" valueReference="243" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[3,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[3,3]" valueReference="244" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[3,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[4,1]" valueReference="245" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[4,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[4,2]" valueReference="246" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[4,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[4,3]" valueReference="247" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[4,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[5,1]" valueReference="248" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[5,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[5,2]" valueReference="249" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[5,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[5,3]" valueReference="250" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[5,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[6,1]" valueReference="251" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[6,1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[6,2]" valueReference="252" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[6,2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="n0[6,3]" valueReference="253" description="base force n_i(0) of rod i (force of the rod on its crank tip; row i: x, y, z), world frame; element n0[6,3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="mz[1]" valueReference="254" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[1]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mz[2]" valueReference="255" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[2]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mz[3]" valueReference="256" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[3]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mz[4]" valueReference="257" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[4]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mz[5]" valueReference="258" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[5]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mz[6]" valueReference="259" description="base moment magnitude mz of rods 1-6: m_i(0) = mz Rm_i Ry(q2) e_z (world frame); element mz[6]" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,1]" valueReference="300" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,2]" valueReference="301" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,3]" valueReference="302" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,4]" valueReference="303" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,5]" valueReference="304" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[1,6]" valueReference="305" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[1,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,1]" valueReference="306" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,2]" valueReference="307" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,3]" valueReference="308" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,4]" valueReference="309" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,5]" valueReference="310" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[2,6]" valueReference="311" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[2,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,1]" valueReference="312" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,2]" valueReference="313" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,3]" valueReference="314" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,4]" valueReference="315" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,5]" valueReference="316" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[3,6]" valueReference="317" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[3,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,1]" valueReference="318" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,2]" valueReference="319" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,3]" valueReference="320" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,4]" valueReference="321" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,5]" valueReference="322" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[4,6]" valueReference="323" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[4,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,1]" valueReference="324" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,2]" valueReference="325" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,3]" valueReference="326" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,4]" valueReference="327" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,5]" valueReference="328" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[5,6]" valueReference="329" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[5,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,1]" valueReference="330" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,1]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,2]" valueReference="331" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,2]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,3]" valueReference="332" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,3]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,4]" valueReference="333" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,4]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,5]" valueReference="334" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,5]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="W_cov[6,6]" valueReference="335" description="covariance of (F_x, F_y, F_z, M_x, M_y, M_z) propagated from tau_std, C = A^-1 diag(tau_std^2) A^-T with A = dtau/d(F, M); units N^2 (F block), N.N.m (off-diagonal blocks), N^2.m^2 (M block); element W_cov[6,6]" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="time" valueReference="1000" description="simulation time (advanced by the steps in Co-Simulation, set by the importer in Model Exchange)" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="2" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="3" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="4" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="5" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="6" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="7" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="8" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="9" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="10" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="23" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="24" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="25" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="26" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="27" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="28" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="29" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="30" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="31" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="32" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="33" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="34" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="35" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="36" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="37" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="38" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="39" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="40" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="41" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="42" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="43" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="44" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="45" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="46" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="47" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="48" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="49" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="50" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="51" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="52" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="53" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="54" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="55" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="56" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="57" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="58" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="59" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="60" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="61" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="62" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="63" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="64" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="65" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="66" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="67" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="68" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="69" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="70" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="71" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="72" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="73" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="74" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="75" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="76" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="105" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="106" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="107" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="108" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="109" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="110" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="111" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="112" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="113" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="114" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="115" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="116" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="117" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="118" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="119" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="120" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="121" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="122" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="123" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="124" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="125" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="126" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="127" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="128" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="129" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="130" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="131" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="132" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="133" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="134" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="135" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="136" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="137" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="138" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="139" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="140" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="141" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="142" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="143" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="144" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="145" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="146" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="147" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="148" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="149" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="150" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="151" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="152" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="153" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="154" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="155" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="156" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="157" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="158" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="159" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="160" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="161" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="162" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="163" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="164" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="165" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="166" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="167" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="168" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="169" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="170" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="171" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="172" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="173" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="174" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="175" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="176" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="177" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="178" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="179" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="180" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="181" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="182" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="183" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="184" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="185" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="186" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="187" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="188" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="189" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="190" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="191" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="192" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="193" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="194" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="195" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="196" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="197" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="198" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="199" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
      <Unknown index="200" dependencies="11 12 13 14 15 16 17 18 19 20 21 22"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="2" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="3" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="4" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="5" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="6" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="7" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="8" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="9" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="10" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="23" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="24" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="25" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="26" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="27" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="28" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="29" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="30" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="31" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="32" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="33" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="34" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="35" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="36" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="37" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="38" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="39" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="40" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="41" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="42" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="43" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="44" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="45" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="46" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="47" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="48" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="49" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="50" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="51" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="52" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="53" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="54" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="55" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="56" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="57" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="58" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="59" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="60" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="61" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="62" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="63" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="64" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="65" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="66" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="67" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="68" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="69" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="70" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="71" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="72" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="73" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="74" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="75" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="76" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="105" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="106" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="107" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="108" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="109" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="110" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="111" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="112" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="113" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="114" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="115" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="116" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="117" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="118" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="119" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="120" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="121" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="122" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="123" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="124" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="125" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="126" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="127" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="128" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="129" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="130" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="131" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="132" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="133" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="134" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="135" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="136" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="137" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="138" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="139" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="140" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="141" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="142" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="143" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="144" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="145" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="146" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="147" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="148" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="149" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="150" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="151" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="152" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="153" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="154" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="155" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="156" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="157" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="158" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="159" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="160" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="161" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="162" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="163" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="164" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="165" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="166" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="167" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="168" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="169" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="170" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="171" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="172" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="173" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="174" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="175" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="176" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="177" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="178" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="179" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="180" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="181" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="182" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="183" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="184" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="185" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="186" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="187" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="188" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="189" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="190" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="191" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="192" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="193" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="194" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="195" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="196" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="197" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="198" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="199" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
      <Unknown index="200" dependencies="11 12 13 14 15 16 17 18 19 20 21 22 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 98 99 100 101 102 103 104"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
