<?xml version="1.0"?>
<!--
  Vulture-like glider for thermalsoar.

  Mass and geometry match vulture_glider() of thermalsoar.envs.aero: m = 7.75 kg,
  S = 0.87 m^2, b = 2.6 m (AR = 7.77), c = 1.03 b/AR = 0.345 m (Beeler, Moerder and Cox,
  NASA TM-2003-212665, the model of the paper's Supplementary Note 1).

  Lift and drag are the Beeler formulas written out, so the still-air glide polar at a
  fixed angle of attack is the point-mass plant's:
      C_L = C_La (alpha - alpha0),  C_La = 4.5944 /rad,  alpha0 = -2.5 deg
      C_D = C_D0 + 0.05 (C_L - 0.4)^2 + C_L^2/(pi e AR) + C_Cb^2 (S/S_V) beta^2/(pi e AR)
      C_D0 = 0.015945, 1/(pi e AR) = 0.043122, C_Cb = 0.27391 /rad
  (the numbers are vulture_glider() evaluated once). Beyond the linear range (-12..32 deg)
  the tables fall to flat-plate values so that an upset stays a bounded simulation.

  Moments are not part of the point-mass model; they are chosen for a docile, stable
  glider (static stability in pitch and yaw, damping about all three axes) with enough
  control power to hold 50 deg of bank and 30 deg of angle of attack. The aerodynamic
  reference point is the CG, so every moment is given explicitly by its coefficient.

  Sign conventions of the control surfaces (radians):
      aileron  (fcs/left-aileron-pos-rad) positive rolls right  (Cl_da > 0)
      elevator (fcs/elevator-pos-rad)     positive pitches down (Cm_de < 0)
      rudder   (fcs/rudder-pos-rad)       positive yaws left    (Cn_dr < 0)
-->
<fdm_config name="vulture" version="2.0" release="BETA">

  <fileheader>
    <author>thermalsoar</author>
    <filecreationdate>2026-12-12</filecreationdate>
    <version>1.0</version>
    <description>Vulture-like glider (7.75 kg, 0.87 m^2, 2.6 m span) with Beeler lift and drag</description>
    <reference refID="NASA TM-2003-212665" author="Beeler, Moerder, Cox"
               title="A flight dynamics model for a small glider in ambient winds" date="2003"/>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.87 </wingarea>
    <wingspan unit="M"> 2.6 </wingspan>
    <chord unit="M"> 0.34465 </chord>
    <htailarea unit="M2"> 0.16475 </htailarea>
    <htailarm unit="M"> 0.728 </htailarm>
    <vtailarea unit="M2"> 0.062143 </vtailarea>
    <vtailarm unit="M"> 0.728 </vtailarm>
    <location name="AERORP" unit="M">
      <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
    <location name="EYEPOINT" unit="M">
      <x> 0.05 </x> <y> 0.0 </y> <z> 0.05 </z>
    </location>
    <location name="VRP" unit="M">
      <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
  </metrics>

  <!--
    Inertias estimated from a simple mass distribution:
      wings, 40 % of the mass (3.1 kg), as a uniform bar over the 2.6 m span:
          Ixx = 3.1 * 2.6^2 / 12 = 1.75 kg m^2; chordwise 3.1 * 0.345^2 / 12 = 0.03 kg m^2
      head, body and tail, 60 % (4.65 kg), as a uniform bar 1.0 m long:
          Iyy = 4.65 * 1.0^2 / 12 = 0.39 kg m^2
      so Ixx = 1.8, Iyy = 0.42 and, for a nearly flat body, Izz = Ixx + Iyy = 2.2 kg m^2;
      the body is nearly symmetric about the wing plane, so Ixz = 0.
  -->
  <mass_balance>
    <ixx unit="KG*M2"> 1.8 </ixx>
    <iyy unit="KG*M2"> 0.42 </iyy>
    <izz unit="KG*M2"> 2.2 </izz>
    <ixy unit="KG*M2"> 0.0 </ixy>
    <ixz unit="KG*M2"> 0.0 </ixz>
    <iyz unit="KG*M2"> 0.0 </iyz>
    <emptywt unit="KG"> 7.75 </emptywt>
    <location name="CG" unit="M">
      <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z>
    </location>
  </mass_balance>

  <!-- Structure contacts (no wheels): nose, belly, tail and both wing tips. They make a
       touch-down a ground reaction JSBSim reports (contact forces), not a crash. -->
  <ground_reactions>
    <contact type="STRUCTURE" name="NOSE">
      <location unit="M"> <x> 0.0 </x> <y> 0.0 </y> <z> -0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 150 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="BELLY">
      <location unit="M"> <x> 0.30 </x> <y> 0.0 </y> <z> -0.10 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 150 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="TAIL">
      <location unit="M"> <x> 1.0 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 150 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="LEFT_TIP">
      <location unit="M"> <x> 0.33 </x> <y> -1.3 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 150 </damping_coeff>
    </contact>
    <contact type="STRUCTURE" name="RIGHT_TIP">
      <location unit="M"> <x> 0.33 </x> <y> 1.3 </y> <z> 0.05 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <spring_coeff unit="N/M"> 3000 </spring_coeff>
      <damping_coeff unit="N/M/SEC"> 150 </damping_coeff>
    </contact>
  </ground_reactions>

  <!-- No propulsion: a pure glider. -->

  <system file="../systems/thermal"/>
  <system file="../systems/thermal_field"/>
  <system file="../systems/attitude_hold"/>

  <aerodynamics>

    <!-- Moment coefficients the inner attitude loop inverts (aircraft/systems/attitude_hold.xml
         reads these properties for its feed-forward terms): retune them here, and the loop
         follows. Units: per radian of the angle or surface deflection; the rate derivatives
         are per unit of the non-dimensional rate (p b / 2V, q c / 2V, r b / 2V). -->
    <property value="0.06">   aero/coefficient/Cm0 </property>
    <property value="-0.6">   aero/coefficient/Cmalpha-per_rad </property>
    <property value="-10.0">  aero/coefficient/Cmq </property>
    <property value="-1.0">   aero/coefficient/Cmde-per_rad </property>
    <property value="0.25">   aero/coefficient/Clr-per_CL </property>
    <property value="0.18">   aero/coefficient/Clda-per_rad </property>
    <property value="-0.08">  aero/coefficient/Cnr </property>
    <property value="-0.125"> aero/coefficient/Cnp-per_CL </property>
    <property value="-0.1">   aero/coefficient/Cndr-per_rad </property>
    <property value="-0.015"> aero/coefficient/Cnda-per_rad </property>

    <function name="aero/coefficient/CL_basic">
      <description>Lift coefficient: Beeler's linear C_La (alpha - alpha0) from -12 to 32 deg
        (two points suffice, interpolation of a line is exact), flat-plate-like beyond</description>
      <table>
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -180.0   0.0
          -135.0   1.0
           -90.0   0.0
           -45.0  -1.0
           -20.0  -0.85
           -12.0  -0.761785
            32.0   2.766482
            36.0   2.2
            45.0   1.1
            90.0   0.0
           135.0  -1.0
           180.0   0.0
        </tableData>
      </table>
    </function>

    <function name="aero/coefficient/CD_stall">
      <description>Extra drag of the separated flow beyond the linear range (zero inside it)</description>
      <table>
        <independentVar lookup="row">aero/alpha-deg</independentVar>
        <tableData>
          -180.0   0.1
          -135.0   1.0
           -90.0   1.5
           -45.0   0.9
           -20.0   0.15
           -12.0   0.0
            32.0   0.0
            36.0   0.1
            45.0   0.7
            90.0   1.5
           135.0   1.0
           180.0   0.1
        </tableData>
      </table>
    </function>

    <axis name="LIFT">
      <function name="aero/force/lift_basic-lbs">
        <description>Lift from C_L(alpha)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/coefficient/CL_basic</property>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag_basic-lbs">
        <description>Beeler drag polar: C_D0 + 0.05 (C_L - 0.4)^2 + k C_L^2 + side-force drag</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value> 0.015945 </value>
            <product>
              <value> 0.05 </value>
              <pow>
                <difference>
                  <property>aero/coefficient/CL_basic</property>
                  <value> 0.4 </value>
                </difference>
                <value> 2.0 </value>
              </pow>
            </product>
            <product>
              <value> 0.043122 </value>
              <property>aero/coefficient/CL_basic</property>
              <property>aero/coefficient/CL_basic</property>
            </product>
            <product>
              <value> 0.045293 </value>
              <property>aero/beta-rad</property>
              <property>aero/beta-rad</property>
            </product>
            <property>aero/coefficient/CD_stall</property>
          </sum>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side_beta-lbs">
        <description>Side force due to sideslip, Beeler C_Cb = 0.27391 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/beta-rad</property>
          <value> -0.27391 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll_beta-lbsft">
        <description>Dihedral effect, Cl_beta = -0.08 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> -0.08 </value>
        </product>
      </function>
      <function name="aero/moment/roll_damp-lbsft">
        <description>Roll damping, Clp = -0.45</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <value> -0.45 </value>
        </product>
      </function>
      <function name="aero/moment/roll_yawrate-lbsft">
        <description>Roll due to yaw rate, Clr = C_L/4 (the outer wing is faster)</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <property>aero/coefficient/CL_basic</property>
          <property>aero/coefficient/Clr-per_CL</property>
        </product>
      </function>
      <function name="aero/moment/roll_aileron-lbsft">
        <description>Aileron power, Cl_da = 0.18 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <property>aero/coefficient/Clda-per_rad</property>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch_basic-lbsft">
        <description>Cm0 + Cm_alpha sin(alpha): Cm0 = 0.06, Cm_alpha = -0.6 /rad (static
          margin about 13 % of the chord); sin keeps the moment bounded in an upset</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <property>aero/coefficient/Cm0</property>
            <product>
              <property>aero/coefficient/Cmalpha-per_rad</property>
              <sin><property>aero/alpha-rad</property></sin>
            </product>
          </sum>
        </product>
      </function>
      <function name="aero/moment/pitch_damp-lbsft">
        <description>Pitch damping, Cmq = -10</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>aero/ci2vel</property>
          <property>velocities/q-aero-rad_sec</property>
          <property>aero/coefficient/Cmq</property>
        </product>
      </function>
      <function name="aero/moment/pitch_elevator-lbsft">
        <description>Elevator power, Cm_de = -1.0 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <property>fcs/elevator-pos-rad</property>
          <property>aero/coefficient/Cmde-per_rad</property>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw_beta-lbsft">
        <description>Weathercock stability, Cn_beta = 0.07 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/beta-rad</property>
          <value> 0.07 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_damp-lbsft">
        <description>Yaw damping, Cnr = -0.08</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/r-aero-rad_sec</property>
          <property>aero/coefficient/Cnr</property>
        </product>
      </function>
      <function name="aero/moment/yaw_rollrate-lbsft">
        <description>Adverse yaw due to roll rate, Cnp = -C_L/8</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>aero/bi2vel</property>
          <property>velocities/p-aero-rad_sec</property>
          <property>aero/coefficient/CL_basic</property>
          <property>aero/coefficient/Cnp-per_CL</property>
        </product>
      </function>
      <function name="aero/moment/yaw_rudder-lbsft">
        <description>Rudder power, Cn_dr = -0.1 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/rudder-pos-rad</property>
          <property>aero/coefficient/Cndr-per_rad</property>
        </product>
      </function>
      <function name="aero/moment/yaw_aileron-lbsft">
        <description>Adverse aileron yaw, Cn_da = -0.015 /rad</description>
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <property>fcs/left-aileron-pos-rad</property>
          <property>aero/coefficient/Cnda-per_rad</property>
        </product>
      </function>
    </axis>

  </aerodynamics>

</fdm_config>
