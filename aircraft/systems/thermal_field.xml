<?xml version="1.0"?>
<!--
  A field of thermals for thermalsoar (thermalsoar.envs.thermal_field), as 8 slots.
  Written by thermalsoar.envs.jsbsim_field (python -m thermalsoar.envs.jsbsim_field):
  edit that, not this file.

  Loaded after thermal.xml, whose position, zeta, radius and drift properties it reads.
  While thermal/field/enabled is 1 it writes the summed updraft of its slots to
  atmosphere/wind-down-fps, after thermal.xml's single thermal (so it takes its place);
  the horizontal wind stays thermal.xml's. Slot k's thermal: centre line at
  (centre-north + north + X(t) + lean z, centre-east + east), X(t) = drift-offset +
  drift-rate t, and

      w_k = w* s_k(t) (z/z*)^(1/3) (1 - 1.1 z/z*) exp(-(r/R)^2) (1 - (r/R)^2)
      s_k(t) = clip(min((t - birth)/growth, (birth + growth + mature + decay - t)/decay), 0, 1)

  with t JSBSim's simulation/sim-time-sec. A slot with w* = 0 adds nothing. The Python
  plant fills the slots with the thermals nearest to the aircraft; with the field
  disabled (default) nothing here runs.
-->
<system name="thermal field">

  <property value="0">thermal/field/enabled</property>
  <property value="0">thermal/field/slot-0/north-m</property>
  <property value="0">thermal/field/slot-0/east-m</property>
  <property value="0">thermal/field/slot-0/w-star-mps</property>
  <property value="0">thermal/field/slot-0/lean-m_per_m</property>
  <property value="0">thermal/field/slot-0/birth-s</property>
  <property value="1">thermal/field/slot-0/growth-s</property>
  <property value="0">thermal/field/slot-0/mature-s</property>
  <property value="1">thermal/field/slot-0/decay-s</property>
  <property value="0">thermal/field/slot-1/north-m</property>
  <property value="0">thermal/field/slot-1/east-m</property>
  <property value="0">thermal/field/slot-1/w-star-mps</property>
  <property value="0">thermal/field/slot-1/lean-m_per_m</property>
  <property value="0">thermal/field/slot-1/birth-s</property>
  <property value="1">thermal/field/slot-1/growth-s</property>
  <property value="0">thermal/field/slot-1/mature-s</property>
  <property value="1">thermal/field/slot-1/decay-s</property>
  <property value="0">thermal/field/slot-2/north-m</property>
  <property value="0">thermal/field/slot-2/east-m</property>
  <property value="0">thermal/field/slot-2/w-star-mps</property>
  <property value="0">thermal/field/slot-2/lean-m_per_m</property>
  <property value="0">thermal/field/slot-2/birth-s</property>
  <property value="1">thermal/field/slot-2/growth-s</property>
  <property value="0">thermal/field/slot-2/mature-s</property>
  <property value="1">thermal/field/slot-2/decay-s</property>
  <property value="0">thermal/field/slot-3/north-m</property>
  <property value="0">thermal/field/slot-3/east-m</property>
  <property value="0">thermal/field/slot-3/w-star-mps</property>
  <property value="0">thermal/field/slot-3/lean-m_per_m</property>
  <property value="0">thermal/field/slot-3/birth-s</property>
  <property value="1">thermal/field/slot-3/growth-s</property>
  <property value="0">thermal/field/slot-3/mature-s</property>
  <property value="1">thermal/field/slot-3/decay-s</property>
  <property value="0">thermal/field/slot-4/north-m</property>
  <property value="0">thermal/field/slot-4/east-m</property>
  <property value="0">thermal/field/slot-4/w-star-mps</property>
  <property value="0">thermal/field/slot-4/lean-m_per_m</property>
  <property value="0">thermal/field/slot-4/birth-s</property>
  <property value="1">thermal/field/slot-4/growth-s</property>
  <property value="0">thermal/field/slot-4/mature-s</property>
  <property value="1">thermal/field/slot-4/decay-s</property>
  <property value="0">thermal/field/slot-5/north-m</property>
  <property value="0">thermal/field/slot-5/east-m</property>
  <property value="0">thermal/field/slot-5/w-star-mps</property>
  <property value="0">thermal/field/slot-5/lean-m_per_m</property>
  <property value="0">thermal/field/slot-5/birth-s</property>
  <property value="1">thermal/field/slot-5/growth-s</property>
  <property value="0">thermal/field/slot-5/mature-s</property>
  <property value="1">thermal/field/slot-5/decay-s</property>
  <property value="0">thermal/field/slot-6/north-m</property>
  <property value="0">thermal/field/slot-6/east-m</property>
  <property value="0">thermal/field/slot-6/w-star-mps</property>
  <property value="0">thermal/field/slot-6/lean-m_per_m</property>
  <property value="0">thermal/field/slot-6/birth-s</property>
  <property value="1">thermal/field/slot-6/growth-s</property>
  <property value="0">thermal/field/slot-6/mature-s</property>
  <property value="1">thermal/field/slot-6/decay-s</property>
  <property value="0">thermal/field/slot-7/north-m</property>
  <property value="0">thermal/field/slot-7/east-m</property>
  <property value="0">thermal/field/slot-7/w-star-mps</property>
  <property value="0">thermal/field/slot-7/lean-m_per_m</property>
  <property value="0">thermal/field/slot-7/birth-s</property>
  <property value="1">thermal/field/slot-7/growth-s</property>
  <property value="0">thermal/field/slot-7/mature-s</property>
  <property value="1">thermal/field/slot-7/decay-s</property>

  <channel name="thermal field" execute="thermal/field/enabled">
    <fcs_function name="thermal/field/drift-m">
      <description>X(t) = drift-offset + drift-rate t (thermal.xml's drift)</description>
      <function>
        <sum>
          <property>thermal/drift-offset-m</property>
          <product> <property>thermal/drift-rate-mps</property> <property>simulation/sim-time-sec</property> </product>
        </sum>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/core-factor-norm">
      <description>w_core / w* = (z/z*)^(1/3) (1 - 1.1 z/z*)</description>
      <function>
        <product>
          <property>thermal/zeta-cbrt-norm</property>
          <difference> <value> 1.0 </value> <product> <value> 1.1 </value> <property>thermal/zeta-norm</property> </product> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/inv-radius-sq">
      <description>1 / R^2</description>
      <function>
        <quotient> <value> 1.0 </value> <pow> <property>thermal/radius-m</property> <value> 2.0 </value> </pow> </quotient>
      </function>
    </fcs_function>

    <fcs_function name="thermal/field/slot-0/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 0: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-0/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-0/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-0/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-0/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-0/birth-s</property> </difference>
              <property>thermal/field/slot-0/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-0/birth-s</property> <property>thermal/field/slot-0/growth-s</property> <property>thermal/field/slot-0/mature-s</property> <property>thermal/field/slot-0/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-0/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-0/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-0/w-star-mps</property>
          <property>thermal/field/slot-0/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-0/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-0/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-1/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 1: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-1/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-1/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-1/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-1/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-1/birth-s</property> </difference>
              <property>thermal/field/slot-1/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-1/birth-s</property> <property>thermal/field/slot-1/growth-s</property> <property>thermal/field/slot-1/mature-s</property> <property>thermal/field/slot-1/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-1/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-1/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-1/w-star-mps</property>
          <property>thermal/field/slot-1/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-1/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-1/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-2/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 2: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-2/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-2/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-2/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-2/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-2/birth-s</property> </difference>
              <property>thermal/field/slot-2/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-2/birth-s</property> <property>thermal/field/slot-2/growth-s</property> <property>thermal/field/slot-2/mature-s</property> <property>thermal/field/slot-2/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-2/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-2/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-2/w-star-mps</property>
          <property>thermal/field/slot-2/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-2/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-2/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-3/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 3: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-3/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-3/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-3/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-3/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-3/birth-s</property> </difference>
              <property>thermal/field/slot-3/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-3/birth-s</property> <property>thermal/field/slot-3/growth-s</property> <property>thermal/field/slot-3/mature-s</property> <property>thermal/field/slot-3/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-3/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-3/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-3/w-star-mps</property>
          <property>thermal/field/slot-3/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-3/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-3/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-4/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 4: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-4/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-4/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-4/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-4/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-4/birth-s</property> </difference>
              <property>thermal/field/slot-4/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-4/birth-s</property> <property>thermal/field/slot-4/growth-s</property> <property>thermal/field/slot-4/mature-s</property> <property>thermal/field/slot-4/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-4/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-4/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-4/w-star-mps</property>
          <property>thermal/field/slot-4/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-4/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-4/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-5/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 5: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-5/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-5/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-5/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-5/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-5/birth-s</property> </difference>
              <property>thermal/field/slot-5/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-5/birth-s</property> <property>thermal/field/slot-5/growth-s</property> <property>thermal/field/slot-5/mature-s</property> <property>thermal/field/slot-5/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-5/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-5/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-5/w-star-mps</property>
          <property>thermal/field/slot-5/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-5/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-5/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-6/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 6: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-6/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-6/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-6/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-6/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-6/birth-s</property> </difference>
              <property>thermal/field/slot-6/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-6/birth-s</property> <property>thermal/field/slot-6/growth-s</property> <property>thermal/field/slot-6/mature-s</property> <property>thermal/field/slot-6/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-6/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-6/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-6/w-star-mps</property>
          <property>thermal/field/slot-6/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-6/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-6/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-7/radius-ratio-sq-norm">
      <description>(r/R)^2 of slot 7: centre line at origin + slot position + X(t) + lean z</description>
      <function>
        <product>
          <sum>
            <pow>
              <difference>
                <property>thermal/north-m</property>
                <sum>
                  <property>thermal/centre-north-m</property>
                  <property>thermal/field/slot-7/north-m</property>
                  <property>thermal/field/drift-m</property>
                  <product> <property>thermal/field/slot-7/lean-m_per_m</property> <property>thermal/height-m</property> </product>
                </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
            <pow>
              <difference>
                <property>thermal/east-m</property>
                <sum> <property>thermal/centre-east-m</property> <property>thermal/field/slot-7/east-m</property> </sum>
              </difference>
              <value> 2.0 </value>
            </pow>
          </sum>
          <property>thermal/field/inv-radius-sq</property>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-7/envelope-norm">
      <description>life cycle: clip(min((t - birth)/growth, (end - t)/decay), 0, 1)</description>
      <function>
        <max>
          <value> 0.0 </value>
          <min>
            <value> 1.0 </value>
            <quotient>
              <difference> <property>simulation/sim-time-sec</property> <property>thermal/field/slot-7/birth-s</property> </difference>
              <property>thermal/field/slot-7/growth-s</property>
            </quotient>
            <quotient>
              <difference>
                <sum> <property>thermal/field/slot-7/birth-s</property> <property>thermal/field/slot-7/growth-s</property> <property>thermal/field/slot-7/mature-s</property> <property>thermal/field/slot-7/decay-s</property> </sum>
                <property>simulation/sim-time-sec</property>
              </difference>
              <property>thermal/field/slot-7/decay-s</property>
            </quotient>
          </min>
        </max>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/slot-7/updraft-mps">
      <description>w* s(t) w_core/w* exp(-q) (1 - q)</description>
      <function>
        <product>
          <property>thermal/field/slot-7/w-star-mps</property>
          <property>thermal/field/slot-7/envelope-norm</property>
          <property>thermal/field/core-factor-norm</property>
          <exp> <product> <value> -1.0 </value> <property>thermal/field/slot-7/radius-ratio-sq-norm</property> </product> </exp>
          <difference> <value> 1.0 </value> <property>thermal/field/slot-7/radius-ratio-sq-norm</property> </difference>
        </product>
      </function>
    </fcs_function>
    <fcs_function name="thermal/field/updraft-mps">
      <description>the slots' updrafts summed, zero at and below the ground</description>
      <function>
        <product>
          <sum>
            <property>thermal/field/slot-0/updraft-mps</property>
            <property>thermal/field/slot-1/updraft-mps</property>
            <property>thermal/field/slot-2/updraft-mps</property>
            <property>thermal/field/slot-3/updraft-mps</property>
            <property>thermal/field/slot-4/updraft-mps</property>
            <property>thermal/field/slot-5/updraft-mps</property>
            <property>thermal/field/slot-6/updraft-mps</property>
            <property>thermal/field/slot-7/updraft-mps</property>
          </sum>
          <gt> <property>thermal/height-m</property> <value> 0.0 </value> </gt>
        </product>
      </function>
    </fcs_function>
    <pure_gain name="thermal/field/wind-down-fps">
      <input>thermal/field/updraft-mps</input>
      <gain> -3.280839895 </gain>
      <output>atmosphere/wind-down-fps</output>
    </pure_gain>
  </channel>

</system>
