// Written by reference-tracer (reference_tracer.povray.export) from reference.toml

#version 3.7;
global_settings {
  assumed_gamma 1.0
  ambient_light rgb <1, 1, 1>
  max_trace_level 5
  adc_bailout 0
}
background { rgb <0.05, 0.05, 0.1> }

camera {
  perspective
  location <0, -8, 5>
  right <-1.3333333333333333, 0, 0>
  up <0, 1, 0>
  angle 60
  sky <0, 0, 1>
  look_at <0, 1, 0>
}

light_source { <0, 0, 10> color rgb <1, 1, 1> }

plane { <0, 0, 1>, 0 texture { pigment { rgb <0.8, 0.8, 0.8> } finish { ambient 0.2 diffuse 0.8 } } }
box { <-1, -1, 2>, <1, 1, 4> texture { pigment { rgb <0, 0, 1> } finish { ambient 0.2 diffuse 0.8 specular 0.5 roughness 0.05 } } }
cone { <-3, -3, 0>, 1, <-3, -3, 3>, 0 texture { pigment { rgb <1, 0, 0> } finish { ambient 0.2 diffuse 0.8 specular 0.5 roughness 0.05 } } }
cylinder { <-5, 9, 0>, <-5, 9, 4>, 1 texture { pigment { rgb <1, 0.5, 0> } finish { ambient 0.2 diffuse 0.8 specular 0.5 roughness 0.05 } } }
torus { 1.5, 0.5 texture { pigment { rgb <0, 1, 0> } finish { ambient 0.2 diffuse 0.8 specular 0.5 roughness 0.05 } } matrix <0, 1, 0, 0, 0, 1, 1, 0, 0, 4, 3, 2> }
sphere { <1, -5, 3>, 1 texture { pigment { rgbf <1, 1, 0, 0.8> } finish { ambient 1.0000000000000002 diffuse 4.000000000000001 specular 0.5 roughness 0.05 reflection { rgb 0.2 } } } interior { ior 1.5 } }
sphere { <2, -4, 3>, 1 texture { pigment { rgbf <0.5, 0, 0.5, 0.8> } finish { ambient 1.0000000000000002 diffuse 4.000000000000001 specular 0.5 roughness 0.05 reflection { rgb 0.2 } } } interior { ior 1.5 } }
