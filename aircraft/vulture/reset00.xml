<?xml version="1.0"?>
<!-- Nominal start of the paper's episodes: 500 m above the thermal's origin, 15 m/s
     airspeed, wings level, alpha 6 deg on a -5 deg glide, heading north. -->
<initialize name="reset00">
  <latitude unit="DEG" type="geod"> 32.9 </latitude>
  <longitude unit="DEG"> 35.7 </longitude>
  <altitudeAGL unit="M"> 500.0 </altitudeAGL>
  <vt unit="M/S"> 15.0 </vt>
  <alpha unit="DEG"> 6.0 </alpha>
  <beta unit="DEG"> 0.0 </beta>
  <gamma unit="DEG"> -5.0 </gamma>
  <phi unit="DEG"> 0.0 </phi>
  <psi unit="DEG"> 0.0 </psi>
</initialize>
