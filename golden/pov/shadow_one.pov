// Written by reference-tracer (reference_tracer.povray.export) from shadow_one.toml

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

light_source { <0, -1, 9> color rgb <1, 1, 1> }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.1 diffuse 0.7 } } }
sphere { <-0.6, 0, 2.5>, 1.1 texture { pigment { rgbf <1, 1, 0, 0.8> } finish { ambient 0.10000000000000002 diffuse 0.4000000000000001 specular 0.6 roughness 0.01 } } }
