<?xml version="1.0"?>
<!-- Low start for ground-contact checks: 20 m above the ground, gliding at 15 m/s. -->
<initialize name="reset01">
  <latitude unit="DEG" type="geod"> 32.9 </latitude>
  <longitude unit="DEG"> 35.7 </longitude>
  <altitudeAGL unit="M"> 20.0 </altitudeAGL>
  <vt unit="M/S"> 15.0 </vt>
  <alpha unit="DEG"> 6.0 </alpha>
  <beta unit="DEG"> 0.0 </beta>
  <gamma unit="DEG"> -5.0 </gamma>
  <phi unit="DEG"> 0.0 </phi>
  <psi unit="DEG"> 0.0 </psi>
</initialize>
