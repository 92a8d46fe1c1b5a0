// Written by reference-tracer (reference_tracer.povray.export) from attenuation_general.toml
// APPROXIMATE export: POV-Ray renders a different model here:
//   lights[0] (point): attenuation with both C_lin and C_quad: approximated by fade_distance 2.04928 fade_power 1.6 (equal at d = 0 and in value and slope at d = 5, the light's distance to camera.look_at)

#version 3.7;
global_settings {
  assumed_gamma 1.0
  ambient_light rgb <1, 1, 1>
  max_trace_level 5
  adc_bailout 0
}
background { rgb <0, 0, 0> }

camera {
  perspective
  location <0, -8, 5>
  right <-1.3333333333333333, 0, 0>
  up <0, 1, 0>
  angle 60
  sky <0, 0, 1>
  look_at <0, 1, 0>
}

light_source { <0, -2, 4> color rgb <1.6666666666666667, 1.6666666666666667, 1.6666666666666667> fade_distance 2.0492834391310293 fade_power 1.6 }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.1 diffuse 0.7 } } }
sphere { <1, 1, 1>, 1 texture { pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 1 specular 0.4 roughness 0.03333333333333333 } } }
box { <-2, -0.5, 0>, <-1, 0.5, 1.6> texture { pigment { rgb <1, 0.2, 0.1> } finish { ambient 0.1 diffuse 0.7 specular 0.3 roughness 0.02 } } }
