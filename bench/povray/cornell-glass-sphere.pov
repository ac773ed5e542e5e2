// POV-Ray 3.7 twin of scenes/cornell-glass-sphere.json with POV-Ray's photon mapping (its
// photons {} block: Jensen's caustic photons, shot only towards the glass sphere), for
// bench/photon_vs_povray.sh. Candela is right-handed, POV-Ray left-handed: every z is negated.
// POV-Ray has no global illumination here (no radiosity block), so the comparison is with
// Candela's `-m photon` at gather_rays 0: direct light, the caustic map, mirrors and glass.
// The lamp: Candela's area light (radiance 17, 12, 4 over 0.47 × 0.38, facing down) as an
// area_light of that size whose colour is L·A/π, faded as 1/d² (fade_power 2, fade_distance
// 1/√2: 2/(1 + 2d²) ≈ 1/d²); POV's area light has no cosine lobe, so the walls near the ceiling
// are brighter than Candela's.
// PHOTONS (declare on the command line, Declare=PHOTONS=n) is the photon count POV-Ray aims at.
#version 3.7;

#ifndef (PHOTONS) #declare PHOTONS = 100000; #end
#declare VFov = 37;

global_settings {
  assumed_gamma 1.0
  max_trace_level 16
  photons { count PHOTONS  autostop 0  jitter 0.4 }
}

camera {
  perspective
  location <0, 1, -3.9>
  look_at  <0, 1, 0>
  right    x * image_width / image_height
  angle    2 * degrees(atan(tan(radians(VFov / 2)) * image_width / image_height))
}

background { rgb 0 }

light_source {
  <0, 1.98, 0>
  color rgb <17, 12, 4> * (0.47 * 0.38) / pi
  area_light <0.47, 0, 0>, <0, 0, 0.38>, 5, 5 adaptive 1 jitter
  fade_distance 0.7071 fade_power 2
  photons { refraction on reflection on area_light }
}

#declare White = finish { ambient 0 diffuse 0.73 };
#declare Wall = texture { pigment { rgb 1 } finish { White } };
// floor, ceiling, back (Candela z = -1 -> POV z = +1), left (red), right (green)
box { <-1, -0.01, -1>, <1, 0, 1> texture { Wall } }
box { <-1, 2, -1>, <1, 2.01, 1> texture { Wall } }
box { <-1, 0, 1>, <1, 2, 1.01> texture { Wall } }
box { <-1.01, 0, -1>, <-1, 2, 1> pigment { rgb <0.63, 0.065, 0.05> } finish { ambient 0 diffuse 1 } }
box { <1, 0, -1>, <1.01, 2, 1> pigment { rgb <0.14, 0.45, 0.091> } finish { ambient 0 diffuse 1 } }
// the lamp's own quad, seen from below, as Candela's emitter (radiance 17, 12, 4)
box { <-0.235, 1.98, -0.19>, <0.235, 1.981, 0.19> pigment { rgb <17, 12, 4> }
      finish { ambient 0 emission 1 diffuse 0 } no_shadow photons { collect off } }

sphere {
  <0.2, 0.35, -0.1>, 0.35
  pigment { rgbf <1, 1, 1, 1> }
  finish { ambient 0 diffuse 0 reflection { 0, 1 fresnel on } conserve_energy }
  interior { ior 1.5 }
  photons { target refraction on reflection on collect off }
}
