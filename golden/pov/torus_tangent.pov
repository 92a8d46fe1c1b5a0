// Written by reference-tracer (reference_tracer.povray.export) from torus_tangent.toml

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
  location <0.3, -7, 1.32>
  right <-1.3333333333333333, 0, 0>
  up <0, 1, 0>
  angle 40
  sky <0, 0, 1>
  look_at <0, 0, 1>
}

light_source { <2, -5, 6> color rgb <1, 1, 1> }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.1 diffuse 0.7 } } }
torus { 1.5, 0.35 texture { pigment { rgb <0.1, 0.8, 0.3> } finish { ambient 0.1 diffuse 0.7 specular 0.5 roughness 0.025 } } matrix <0, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1> }
