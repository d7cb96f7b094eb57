<?xml version="1.0"?>
<!--
  The drifting thermal of thermalsoar (paper Eq. 3-4, thermalsoar.envs.atmosphere) inside
  JSBSim, so that the same air is flown by the Python plant, by the JSBSim command-line
  program and by an autopilot SITL built on this aircraft.
  Written by thermalsoar.envs.jsbsim_thermal_xml (python -m
  thermalsoar.envs.jsbsim_thermal_xml): edit that, not this file.

  Frame: local north/east from an origin on the ground (thermal/origin-lat-deg and
  thermal/origin-lon-deg), flat-earth with the WGS-84 radii of curvature at the origin;
  height z is above the ground. The horizontal wind blows along +north and is u
  (thermal/wind-speed-mps) at the reference height z_ref. The thermal's centre line
  starts at (centre-north, centre-east) on the ground; its base drifts by X(t) and the
  line leans downwind by lean metres per metre of height:

      north_c(t, z) = centre-north + X(t) + lean z,   east_c = centre-east
      X(t)          = drift-offset + (drift-wind-factor u + drift-speed) t
      w(r, z)       = w_core(z) exp(-(r/R)^2) (1 - (r/R)^2)
      w_core(z)     = w* (z/z*)^(1/3) (1 - 1.1 z/z*)
      R(z)          = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*
      u(z)          = u f(z), by thermal/wind-profile-id:
                        0 uniform  f = 1
                        1 power    f = (z/z_ref)^p           (0 at and below the ground)
                        2 log      f = ln(z/z0) / ln(z_ref/z0)  (0 at and below z0)

  The defaults are a thermal that drifts with a uniform wind (drift-wind-factor 1,
  drift-speed 0, profile 0). The Python plant maps thermalsoar's drift modes onto these
  numbers: "wind" (factor 1, speed 0), "anchored" (0, 0), "speed" (0, its speed) and
  "mountain" (0, 0, with the effective lean u_mean / (0.4576 w*) written to
  thermal/lean-m_per_m).

  t is JSBSim's simulation/sim-time-sec. With gusts the wind speed is piecewise constant:
  whoever drives the simulation sets thermal/wind-speed-mps and thermal/drift-offset-m at
  each gust change (drift-offset = X at the change - drift rate * t at the change), and
  this system does the rest at every FDM step.

  The position channel always runs (the Python plant reads thermal/north-m etc.); the
  wind channel runs while thermal/enabled is 1 and writes atmosphere/wind-north-fps and
  atmosphere/wind-down-fps. With thermal/enabled = 0 the wind properties are left to an
  outside program.
-->
<system name="thermal">

  <property value="1">thermal/enabled</property>
  <property value="5.0">thermal/w-star-mps</property>
  <property value="2000.0">thermal/z-star-m</property>
  <property value="0.0">thermal/wind-speed-mps</property>
  <property value="0.0">thermal/drift-offset-m</property>
  <property value="0.0">thermal/centre-north-m</property>
  <property value="0.0">thermal/centre-east-m</property>
  <property value="0.0">thermal/lean-m_per_m</property>
  <property value="1.0">thermal/drift-wind-factor-norm</property>
  <property value="0.0">thermal/drift-speed-mps</property>
  <property value="0">thermal/wind-profile-id</property>
  <property value="500.0">thermal/wind-ref-height-m</property>
  <property value="0.142857142857143">thermal/wind-profile-exponent-norm</property>
  <property value="0.1">thermal/roughness-length-m</property>
  <property value="32.9">thermal/origin-lat-deg</property>
  <property value="35.7">thermal/origin-lon-deg</property>

  <channel name="thermal position">
    <fcs_function name="thermal/radius-factor-norm">
      <description>1 - e^2 sin^2(lat0), WGS-84 e^2 = 0.00669438</description>
      <function>
        <difference>
          <value> 1.0 </value>
          <product>
            <value> 0.00669438 </value>
            <pow>
              <sin>
                <toradians><property>thermal/origin-lat-deg</property></toradians>
              </sin>
              <value> 2.0 </value>
            </pow>
          </product>
        </difference>
      </function>
    </fcs_function>
    <fcs_function name="thermal/north-m">
      <description>(lat - lat0) times the meridian radius a (1 - e^2) / (1 - e^2 sin^2)^1.5</description>
      <function>
        <product>
          <difference>
            <property>position/lat-geod-rad</property>
            <toradians><property>thermal/origin-lat-deg</property></toradians>
          </difference>
          <quotient>
            <value> 6335439.327 </value>
            <pow>
              <property>thermal/radius-factor-norm</property>
              <value> 1.5 </value>
            </pow>
          </quotient>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/east-m">
      <description>(lon - lon0) times the parallel's radius a cos(lat0) / (1 - e^2 sin^2)^0.5</description>
      <function>
        <product>
          <difference>
            <property>position/long-gc-rad</property>
            <toradians><property>thermal/origin-lon-deg</property></toradians>
          </difference>
          <quotient>
            <product>
              <value> 6378137.0 </value>
              <cos>
                <toradians><property>thermal/origin-lat-deg</property></toradians>
              </cos>
            </product>
            <pow>
              <property>thermal/radius-factor-norm</property>
              <value> 0.5 </value>
            </pow>
          </quotient>
        </product>
      </function>
    </fcs_function>
    <pure_gain name="thermal/height-m">
      <input>position/h-agl-ft</input>
      <gain> 0.3048 </gain>
    </pure_gain>
  </channel>

  <channel name="thermal wind" execute="thermal/enabled">
    <fcs_function name="thermal/zeta-norm">
      <description>z / z*, kept positive so the cube root stays real below the ground</description>
      <function>
        <quotient>
          <max>
            <property>thermal/height-m</property>
            <value> 0.001 </value>
          </max>
          <property>thermal/z-star-m</property>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="thermal/zeta-cbrt-norm">
      <function>
        <pow>
          <property>thermal/zeta-norm</property>
          <value> 0.333333333333333 </value>
        </pow>
      </function>
    </fcs_function>
    <fcs_function name="thermal/core-updraft-mps">
      <description>w_core = w* (z/z*)^(1/3) (1 - 1.1 z/z*)</description>
      <function>
        <product>
          <property>thermal/w-star-mps</property>
          <property>thermal/zeta-cbrt-norm</property>
          <difference>
            <value> 1.0 </value>
            <product>
              <value> 1.1 </value>
              <property>thermal/zeta-norm</property>
            </product>
          </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/radius-m">
      <description>R = 0.08 (z/z*)^(1/3) (1 - 0.25 z/z*) z*</description>
      <function>
        <product>
          <value> 0.08 </value>
          <property>thermal/z-star-m</property>
          <property>thermal/zeta-cbrt-norm</property>
          <difference>
            <value> 1.0 </value>
            <product>
              <value> 0.25 </value>
              <property>thermal/zeta-norm</property>
            </product>
          </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/drift-rate-mps">
      <description>dX/dt = drift-wind-factor u + drift-speed</description>
      <function>
        <sum>
          <product>
            <property>thermal/drift-wind-factor-norm</property>
            <property>thermal/wind-speed-mps</property>
          </product>
          <property>thermal/drift-speed-mps</property>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="thermal/centre-north-now-m">
      <description>centre-north + drift-offset + drift-rate t + lean z</description>
      <function>
        <sum>
          <property>thermal/centre-north-m</property>
          <property>thermal/drift-offset-m</property>
          <product>
            <property>thermal/drift-rate-mps</property>
            <property>simulation/sim-time-sec</property>
          </product>
          <product>
            <property>thermal/lean-m_per_m</property>
            <property>thermal/height-m</property>
          </product>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="thermal/radius-ratio-sq-norm">
      <description>(r/R)^2 with r the horizontal distance to the centre line</description>
      <function>
        <quotient>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <property>thermal/centre-north-now-m</property>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <property>thermal/centre-east-m</property>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <pow>
            <property>thermal/radius-m</property>
            <value> 2.0 </value>
          </pow>
        </quotient>
      </function>
    </fcs_function>
    <fcs_function name="thermal/updraft-mps">
      <description>w_core exp(-q) (1 - q), zero at and below the ground</description>
      <function>
        <product>
          <property>thermal/core-updraft-mps</property>
          <exp>
            <product>
              <value> -1.0 </value>
              <property>thermal/radius-ratio-sq-norm</property>
            </product>
          </exp>
          <difference>
            <value> 1.0 </value>
            <property>thermal/radius-ratio-sq-norm</property>
          </difference>
          <gt>
            <property>thermal/height-m</property>
            <value> 0.0 </value>
          </gt>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/wind-profile-norm">
      <description>u(z) / u of the wind profile selected by thermal/wind-profile-id</description>
      <function>
        <ifthen>
          <lt>
            <property>thermal/wind-profile-id</property>
            <value> 0.5 </value>
          </lt>
          <value> 1.0 </value>
          <ifthen>
            <lt>
              <property>thermal/wind-profile-id</property>
              <value> 1.5 </value>
            </lt>
            <product>
              <pow>
                <quotient>
                  <max>
                    <property>thermal/height-m</property>
                    <value> 0.001 </value>
                  </max>
                  <property>thermal/wind-ref-height-m</property>
                </quotient>
                <property>thermal/wind-profile-exponent-norm</property>
              </pow>
              <gt>
                <property>thermal/height-m</property>
                <value> 0.0 </value>
              </gt>
            </product>
            <product>
              <quotient>
                <ln>
                  <quotient>
                    <max>
                      <property>thermal/height-m</property>
                      <property>thermal/roughness-length-m</property>
                    </max>
                    <property>thermal/roughness-length-m</property>
                  </quotient>
                </ln>
                <ln>
                  <quotient>
                    <property>thermal/wind-ref-height-m</property>
                    <property>thermal/roughness-length-m</property>
                  </quotient>
                </ln>
              </quotient>
              <gt>
                <property>thermal/height-m</property>
                <property>thermal/roughness-length-m</property>
              </gt>
            </product>
          </ifthen>
        </ifthen>
      </function>
    </fcs_function>
    <fcs_function name="thermal/wind-north-fps">
      <description>u(z) = u f(z), in ft/s</description>
      <function>
        <product>
          <property>thermal/wind-speed-mps</property>
          <property>thermal/wind-profile-norm</property>
          <value> 3.280839895 </value>
        </product>
      </function>
      <output>atmosphere/wind-north-fps</output>
    </fcs_function>
    <pure_gain name="thermal/wind-down-fps">
      <input>thermal/updraft-mps</input>
      <gain> -3.280839895 </gain>
      <output>atmosphere/wind-down-fps</output>
    </pure_gain>
  </channel>

</system>
