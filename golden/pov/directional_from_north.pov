// Written by reference-tracer (reference_tracer.povray.export) from directional_from_north.toml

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

light_source { <0, 554701.1962252292, 832050.2943378438> color rgb <1, 1, 1> parallel point_at <0, 554700.6415250329, 832049.4622875494> }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.1 diffuse 0.7 } } }
sphere { <0, 0, 1.2>, 1 texture { pigment { rgb <0.2, 0.4, 1> } finish { ambient 0.1 diffuse 0.7 specular 0.5 roughness 0.05 } } }
box { <1.4500000000000002, 0.25, 0.010000000000000009>, <2.95, 1.75, 1.51> texture { pigment { rgb <1, 0.2, 0.1> } finish { ambient 0.1 diffuse 0.7 specular 0.3 roughness 0.02 } } }
cylinder { <-2.2, 1.5, 0>, <-2.2, 1.5, 2>, 0.5 texture { pigment { rgb <0.1, 0.8, 0.2> } finish { ambient 0.1 diffuse 0.7 } } }
