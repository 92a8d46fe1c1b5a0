// Written by reference-tracer (reference_tracer.povray.export) from spot_hard.toml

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

light_source { <0, -3, 7> color rgb <1, 1, 1> spotlight point_at <0, -2.6060807014208325, 6.080854969981942> radius 20 falloff 20 tightness 0 }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.05 diffuse 1 } } }
sphere { <1.5, 1, 1>, 1 texture { pigment { rgb <1, 1, 1> } finish { ambient 0.05 diffuse 0.9 specular 0.4 roughness 0.03333333333333333 } } }
