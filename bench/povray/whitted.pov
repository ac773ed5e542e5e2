// POV-Ray 3.7 twin of scenes/whitted.json (Candela's Whitted scene), for bench/whitted_vs_povray.sh.
// Candela is right-handed (OpenGL), POV-Ray left-handed: every z is negated, so the picture is
// the same (not mirrored). Candela lights the OpenGL way (ka*global_ambient + kd*cos + ks*(N.H)^n,
// no attenuation), which maps onto POV's finish as
//   ambient  = ka * global_ambient (ambient_light 1)   diffuse = kd (brilliance 1)
//   specular = ks, roughness = 1/shininess (Blinn's half vector, like GL)
//   reflection = kr; glass: transmit = kt, ior, Fresnel reflection kr + kt*F (conserve_energy).
// Render:  povray +Ibench/povray/whitted.pov +W1920 +H1080 +A0.0 +AM1 +R4 +MV3.7 +Q9 -D File_Gamma=sRGB
#version 3.7;

#declare GlobalAmbient = 0.3;   // scenes/whitted.json: global_ambient
#declare VFov = 40;             // Candela's fov is vertical; POV's angle is horizontal

global_settings {
  assumed_gamma 1.0             // linear colours, as Candela's (PNG written sRGB: File_Gamma=sRGB)
  ambient_light rgb 1
  max_trace_level 9             // POV counts the primary ray as level 1: 8 levels below it (max_depth 8)
  adc_bailout 0.001             // Candela's min_contribution
}

camera {
  perspective
  location <0, 1.6, -6.5>
  look_at  <0.3, 1.0, 0>
  right    x * image_width / image_height
  angle    2 * degrees(atan(tan(radians(VFov / 2)) * image_width / image_height))
}

background { rgb <0.25, 0.45, 0.85> }

light_source { <-4, 8, -6> color rgb <1, 1, 0.95> }

// checker: ka 0.4 kd 0.8 ks 0, 12 squares over the 16-unit plane (4/3 each), red at uv (0, 0),
// which is Candela's corner (-8, 0, 6) = POV (-8, 0, -6). The pattern is shifted half a square in y
// so that the plane y = 0 lies mid-cell (no floor() acne).
polygon {
  5, <-8, 0, -6>, <8, 0, -6>, <8, 0, 10>, <-8, 0, 10>, <-8, 0, -6>
  pigment {
    checker rgb <1, 0.15, 0.1>, rgb <1, 0.9, 0.1>
    scale 4/3
    translate <-8, -2/3, -6>
  }
  finish { ambient 0.4 * GlobalAmbient diffuse 0.8 specular 0 }
}

// mirror: ka 0.05 kd 0.05 ks 0.8 shininess 80 kr 0.85
sphere {
  <1.2, 1.2, 1.2>, 1.2
  pigment { rgb 1 }
  finish { ambient 0.05 * GlobalAmbient diffuse 0.05 specular 0.8 roughness 1/80 reflection 0.85 }
}

// glass: ka 0 kd 0 ks 0.9 shininess 120 kr 0.08 kt 0.9 ior 1.5, fresnel schlick
sphere {
  <-0.5, 1.0, -1.2>, 0.9
  pigment { rgbt <1, 1, 1, 0.9> }
  finish {
    ambient 0 diffuse 0 specular 0.9 roughness 1/120
    reflection { 0.08, 0.98 fresnel on }   // kr + kt*F
    conserve_energy                        // transmits kt*(1 - F)
  }
  interior { ior 1.5 }
}
