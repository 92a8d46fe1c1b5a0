// Written by reference-tracer (reference_tracer.povray.export) from mirrors_parallel.toml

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
  location <-0.6, -1.5, 1.3>
  right <-1.3333333333333333, 0, 0>
  up <0, 1, 0>
  angle 55
  sky <0, 0, 1>
  look_at <1, 0.3, 0.5>
}

light_source { <0, -3, 9> color rgb <1, 1, 1> }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.1 diffuse 0.7 } } }
polygon { 5, <-1, -6, 0.05>, <-1, 6, 0.05>, <-1, 6, 3.05>, <-1, -6, 3.05>, <-1, -6, 0.05> texture { pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 reflection { rgb 1 } } } }
polygon { 5, <1, -6, 0.05>, <1, 6, 0.05>, <1, 6, 3.05>, <1, -6, 3.05>, <1, -6, 0.05> texture { pigment { rgb <1, 1, 1> } finish { ambient 0 diffuse 0 reflection { rgb 1 } } } }
sphere { <0.12, -0.2, 0.45>, 0.3 texture { pigment { rgb <1, 0.15, 0.1> } finish { ambient 0.1 diffuse 0.7 specular 0.5 roughness 0.025 } } }
cone { <-0.1, 0.7, 0>, 0.18, <-0.1, 0.7, 0.9>, 0 texture { pigment { rgb <1, 0.9, 0.1> } finish { ambient 0.1 diffuse 0.7 } } }
