<?xml version="1.0"?>
<!--
  Inner attitude loop of the vulture glider: holds a commanded bank and angle of attack
  and coordinates the turn with the rudder. It runs inside JSBSim at the FDM rate, so the
  outer loop (the RL policy, once a second) only writes three command properties:

      fcs/bank-cmd-deg    commanded bank, positive right wing down
      fcs/alpha-cmd-deg   commanded angle of attack
      fcs/beta-cmd-deg    commanded sideslip (0 = coordinated)

  Structure (radians, rad/s; s = gain schedule, e_x = x_cmd - x, e_beta = beta - beta_cmd):
      roll:  p_cmd    = clip(2.5 e_phi, +-0.6) + p_turn
             aileron  = da_turn + s (0.3 (p_cmd - p) + 0.5 int(e_phi, gated to |e_phi| < 0.1))
      pitch: elevator = de_trim(alpha_cmd) + Cmq q c/(2V) / Cm_de
                        - s (3 e_alpha + 6 int(e_alpha) - 0.2 alphadot)
      yaw:   rudder   = dr_coord - s (1.5 e_beta + 1.5 int(e_beta) - 0.5 (r - r_turn))
  The feed-forward terms invert the aircraft's moment model, read from the coefficient
  properties its <aerodynamics> section declares (aero/coefficient/Cm0, Cmalpha-per_rad,
  Cmq, Cmde-per_rad, Clr-per_CL, Clda-per_rad, Cnr, Cnp-per_CL, Cndr-per_rad,
  Cnda-per_rad), so retuning the aircraft retunes them, and g is JSBSim's own
  accelerations/gravity-ft_sec2. An aircraft that uses this system must declare those
  properties (vulture.xml does). de_trim balances
  Cm0 + Cm_alpha sin(alpha), the q term cancels pitch damping (so alpha, not pitch, is held
  through the phugoid), da_turn cancels the roll due to the yaw rate of a coordinated
  turn and dr_coord the adverse yaw of roll rate and aileron. The feedback loops then
  only remove what the model misses. The roll-rate limit keeps the roll-in gentle enough
  for the small fin to keep sideslip small; r_turn = g sin(phi) cos(theta) / V and
  p_turn = -g tan(phi) sin(theta) / V are the body rates of a steady coordinated turn.
  s = clip(qbar_ref / qbar, 0.25, 4) schedules the gains with dynamic pressure, because
  control power grows with V^2 while the glider flies from 7 to 25 m/s.
  The integrators are clipped (anti-windup) and reset with the FDM.
-->
<system name="attitude_hold">

  <property value="0.0">fcs/bank-cmd-deg</property>
  <property value="6.0">fcs/alpha-cmd-deg</property>
  <property value="0.0">fcs/beta-cmd-deg</property>

  <channel name="schedule">
    <fcs_function name="fcs/gain-schedule-norm">
      <description>qbar_ref / qbar with qbar_ref = 1.9 psf (91 Pa, about 12 m/s)</description>
      <function>
        <quotient>
          <value> 1.9 </value>
          <max>
            <property>aero/qbar-psf</property>
            <value> 0.01 </value>
          </max>
        </quotient>
      </function>
      <clipto> <min> 0.25 </min> <max> 4.0 </max> </clipto>
    </fcs_function>
    <fcs_function name="fcs/yaw-rate-coordinated-rad_sec">
      <description>Body yaw rate of a coordinated turn at the current bank: g sin(phi) cos(theta) / V</description>
      <function>
        <quotient>
          <product>
            <property>accelerations/gravity-ft_sec2</property>
            <sin><property>attitude/phi-rad</property></sin>
            <cos><property>attitude/theta-rad</property></cos>
          </product>
          <max>
            <property>velocities/vt-fps</property>
            <value> 5.0 </value>
          </max>
        </quotient>
      </function>
    </fcs_function>
  </channel>

  <channel name="roll">
    <pure_gain name="fcs/bank-cmd-rad">
      <input>fcs/bank-cmd-deg</input>
      <gain> 0.0174532925 </gain>
    </pure_gain>
    <summer name="fcs/bank-error-rad">
      <input>fcs/bank-cmd-rad</input>
      <input>-attitude/phi-rad</input>
      <clipto> <min> -1.0 </min> <max> 1.0 </max> </clipto>
    </summer>
    <fcs_function name="fcs/bank-error-gated-rad">
      <description>The bank error while it is below 0.1 rad (6 deg), else 0: the integrator
        trims the steady turn and does not wind up while rolling in</description>
      <function>
        <product>
          <property>fcs/bank-error-rad</property>
          <lt>
            <abs><property>fcs/bank-error-rad</property></abs>
            <value> 0.1 </value>
          </lt>
        </product>
      </function>
    </fcs_function>
    <integrator name="fcs/bank-error-integral-rad_s">
      <input>fcs/bank-error-gated-rad</input>
      <c1> 1.0 </c1>
      <clipto> <min> -0.2 </min> <max> 0.2 </max> </clipto>
    </integrator>
    <fcs_function name="fcs/aileron-turn-trim-rad">
      <description>Aileron that cancels the roll due to the yaw rate of a coordinated turn,
        -Clr r b/(2V) / Cl_da with Clr = (Clr per C_L) C_L, both from the aircraft</description>
      <function>
        <product>
          <value> -1.0 </value>
          <quotient>
            <property>aero/coefficient/Clr-per_CL</property>
            <property>aero/coefficient/Clda-per_rad</property>
          </quotient>
          <property>aero/coefficient/CL_basic</property>
          <property>aero/bi2vel</property>
          <property>fcs/yaw-rate-coordinated-rad_sec</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="fcs/roll-rate-cmd-rad_sec">
      <description>Outer bank loop: roll rate 2.5 /s times the bank error, limited to
        0.6 rad/s (34 deg/s) so the roll-in stays gentle enough for the rudder</description>
      <function>
        <product>
          <value> 2.5 </value>
          <property>fcs/bank-error-rad</property>
        </product>
      </function>
      <clipto> <min> -0.6 </min> <max> 0.6 </max> </clipto>
    </fcs_function>
    <fcs_function name="fcs/roll-rate-turn-rad_sec">
      <description>Body roll rate of a steady turn, -psidot sin(theta) with psidot =
        g tan(phi) / V (cos(phi) floored at 0.3)</description>
      <function>
        <quotient>
          <product>
            <value> -1.0 </value>
            <property>accelerations/gravity-ft_sec2</property>
            <sin><property>attitude/phi-rad</property></sin>
            <sin><property>attitude/theta-rad</property></sin>
          </product>
          <product>
            <max>
              <property>velocities/vt-fps</property>
              <value> 5.0 </value>
            </max>
            <max>
              <cos><property>attitude/phi-rad</property></cos>
              <value> 0.3 </value>
            </max>
          </product>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="fcs/aileron-cmd-rad">
      <function>
        <sum>
          <property>fcs/aileron-turn-trim-rad</property>
          <product>
            <property>fcs/gain-schedule-norm</property>
            <sum>
              <product>
                <value> 0.3 </value>
                <difference>
                  <sum>
                    <property>fcs/roll-rate-cmd-rad_sec</property>
                    <property>fcs/roll-rate-turn-rad_sec</property>
                  </sum>
                  <property>velocities/p-rad_sec</property>
                </difference>
              </product>
              <product> <value> 0.5 </value> <property>fcs/bank-error-integral-rad_s</property> </product>
            </sum>
          </product>
        </sum>
      </function>
      <clipto> <min> -0.4 </min> <max> 0.4 </max> </clipto>
      <output>fcs/left-aileron-pos-rad</output>
    </fcs_function>
  </channel>

  <channel name="pitch">
    <pure_gain name="fcs/alpha-cmd-rad">
      <input>fcs/alpha-cmd-deg</input>
      <gain> 0.0174532925 </gain>
    </pure_gain>
    <summer name="fcs/alpha-error-rad">
      <input>fcs/alpha-cmd-rad</input>
      <input>-aero/alpha-rad</input>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
    </summer>
    <integrator name="fcs/alpha-error-integral-rad_s">
      <input>fcs/alpha-error-rad</input>
      <c1> 1.0 </c1>
      <clipto> <min> -0.1 </min> <max> 0.1 </max> </clipto>
    </integrator>
    <fcs_function name="fcs/elevator-trim-rad">
      <description>Elevator that balances Cm0 + Cm_alpha sin(alpha_cmd): -(Cm0 + Cm_alpha sin a) / Cm_de</description>
      <function>
        <quotient>
          <sum>
            <property>aero/coefficient/Cm0</property>
            <product>
              <property>aero/coefficient/Cmalpha-per_rad</property>
              <sin><property>fcs/alpha-cmd-rad</property></sin>
            </product>
          </sum>
          <product>
            <value> -1.0 </value>
            <property>aero/coefficient/Cmde-per_rad</property>
          </product>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="fcs/elevator-cmd-rad">
      <function>
        <sum>
          <property>fcs/elevator-trim-rad</property>
          <product>
            <value> -1.0 </value>
            <quotient>
              <property>aero/coefficient/Cmq</property>
              <property>aero/coefficient/Cmde-per_rad</property>
            </quotient>
            <property>aero/ci2vel</property>
            <property>velocities/q-rad_sec</property>
          </product>
          <product>
            <property>fcs/gain-schedule-norm</property>
            <sum>
              <product> <value> -3.0 </value> <property>fcs/alpha-error-rad</property> </product>
              <product> <value> -6.0 </value> <property>fcs/alpha-error-integral-rad_s</property> </product>
              <product> <value> 0.2 </value> <property>aero/alphadot-rad_sec</property> </product>
            </sum>
          </product>
        </sum>
      </function>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
      <output>fcs/elevator-pos-rad</output>
    </fcs_function>
  </channel>

  <channel name="yaw">
    <pure_gain name="fcs/beta-cmd-rad">
      <input>fcs/beta-cmd-deg</input>
      <gain> 0.0174532925 </gain>
    </pure_gain>
    <summer name="fcs/beta-error-rad">
      <input>aero/beta-rad</input>
      <input>-fcs/beta-cmd-rad</input>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
    </summer>
    <integrator name="fcs/beta-error-integral-rad_s">
      <input>fcs/beta-error-rad</input>
      <c1> 1.0 </c1>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
    </integrator>
    <fcs_function name="fcs/rudder-coordination-rad">
      <description>Rudder that cancels the adverse yaw of roll rate and aileron and the yaw
        damping of the turn: -((Cnp p + Cnr r_coord) b/(2V) + Cn_da da) / Cn_dr, with
        Cnp = (Cnp per C_L) C_L, all from the aircraft</description>
      <function>
        <quotient>
          <sum>
            <product>
              <property>aero/coefficient/Cnp-per_CL</property>
              <property>aero/coefficient/CL_basic</property>
              <property>aero/bi2vel</property>
              <property>velocities/p-rad_sec</property>
            </product>
            <product>
              <property>aero/coefficient/Cnr</property>
              <property>aero/bi2vel</property>
              <property>fcs/yaw-rate-coordinated-rad_sec</property>
            </product>
            <product>
              <property>aero/coefficient/Cnda-per_rad</property>
              <property>fcs/left-aileron-pos-rad</property>
            </product>
          </sum>
          <product>
            <value> -1.0 </value>
            <property>aero/coefficient/Cndr-per_rad</property>
          </product>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="fcs/rudder-cmd-rad">
      <function>
        <sum>
          <property>fcs/rudder-coordination-rad</property>
          <product>
            <property>fcs/gain-schedule-norm</property>
            <sum>
              <product> <value> -1.5 </value> <property>fcs/beta-error-rad</property> </product>
              <product> <value> -1.5 </value> <property>fcs/beta-error-integral-rad_s</property> </product>
              <product>
                <value> 0.5 </value>
                <difference>
                  <property>velocities/r-rad_sec</property>
                  <property>fcs/yaw-rate-coordinated-rad_sec</property>
                </difference>
              </product>
            </sum>
          </product>
        </sum>
      </function>
      <clipto> <min> -0.5 </min> <max> 0.5 </max> </clipto>
      <output>fcs/rudder-pos-rad</output>
    </fcs_function>
  </channel>

</system>
