// POV-Ray 3.7 twin of scenes/bunny-glass.json: the Stanford bunny (69 451 triangles, mesh2) as
// glass in a room of four mirrors, for bench/whitted_vs_povray.sh. z is negated everywhere
// (Candela is right-handed, POV-Ray left-handed). The mesh comes from an include that
// bench/povray/obj2mesh2.py generates (never committed):
//   python3 bench/povray/obj2mesh2.py assets/stanford-bunny/stanford-bunny.obj /tmp/x/bunny-mesh2.inc
//   povray +Ibench/povray/bunny-glass.pov +L/tmp/x +W1920 +H1080 +A0.0 +AM1 +R4 +MV3.7 +Q9 -D File_Gamma=sRGB
// Finish mapping as in whitted.pov: ambient = ka*global_ambient, diffuse = kd,
// specular = ks with roughness 1/shininess, reflection = kr, transmit = kt.
#version 3.7;

#declare GlobalAmbient = 0.2;
#declare VFov = 50;

global_settings {
  assumed_gamma 1.0
  ambient_light rgb 1
  max_trace_level 9             // primary ray + 8 levels (Candela max_depth 8)
  adc_bailout 0.001             // Candela's min_contribution
}

camera {
  perspective
  location <-1.3, 1.5, -2.6>
  look_at  <0.1, 0.75, 0>
  right    x * image_width / image_height
  angle    2 * degrees(atan(tan(radians(VFov / 2)) * image_width / image_height))
}

background { rgb 0 }

light_source { <0.8, 2.7, -1.2> color rgb 0.9 * <1, 0.95, 0.85> }

#declare Mirror = texture {
  pigment { rgb 1 }
  finish { ambient 0.02 * GlobalAmbient diffuse 0.02 specular 0 reflection rgb <0.88, 0.9, 0.92> }
}

// tiles: 6 squares over the 6-unit floor (1 each), colour a at Candela's uv (0, 0) corner
// (-3, 0, 3) = POV (-3, 0, -3); shifted half a square in y so the floor lies mid-cell.
polygon {
  5, <-3, 0, -3>, <3, 0, -3>, <3, 0, 3>, <-3, 0, 3>, <-3, 0, -3>
  pigment { checker rgb <0.85, 0.82, 0.75>, rgb <0.2, 0.25, 0.35> translate <0, -0.5, 0> }
  finish { ambient 0.5 * GlobalAmbient diffuse 0.75 specular 0 }
}
// ceiling: ka 0.6 kd 0.8
polygon {
  5, <-3, 3, -3>, <3, 3, -3>, <3, 3, 3>, <-3, 3, 3>, <-3, 3, -3>
  pigment { rgb 1 }
  finish { ambient 0.6 * GlobalAmbient diffuse 0.8 specular 0 }
}
// the four mirror walls
polygon { 5, <-3, 0, -3>, <-3, 3, -3>, <-3, 3, 3>, <-3, 0, 3>, <-3, 0, -3> texture { Mirror } }
polygon { 5, < 3, 0, -3>, < 3, 3, -3>, < 3, 3, 3>, < 3, 0, 3>, < 3, 0, -3> texture { Mirror } }
polygon { 5, <-3, 0, -3>, < 3, 0, -3>, < 3, 3, -3>, <-3, 3, -3>, <-3, 0, -3> texture { Mirror } }
polygon { 5, <-3, 0,  3>, < 3, 0,  3>, < 3, 3,  3>, <-3, 3,  3>, <-3, 0,  3> texture { Mirror } }

// glass: ka 0 kd 0 ks 0.9 shininess 120 kr 0.05 kt 0.9 ior 1.5, fresnel schlick
#include "bunny-mesh2.inc"
object {
  BUNNY_MESH
  scale 10
  translate <0.2, -0.33, 0>     // Candela: [{"translate": [0.2, -0.33, 0]}, {"scale": 10}]
  pigment { rgbt <1, 1, 1, 0.9> }
  finish {
    ambient 0 diffuse 0 specular 0.9 roughness 1/120
    reflection { 0.05, 0.95 fresnel on }   // kr + kt*F
    conserve_energy
  }
  interior { ior 1.5 }
}
