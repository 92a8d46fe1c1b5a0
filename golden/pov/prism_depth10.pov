// Written by reference-tracer (reference_tracer.povray.export) from prism_depth10.toml

#version 3.7;
global_settings {
  assumed_gamma 1.0
  ambient_light rgb <1, 1, 1>
  max_trace_level 10
  adc_bailout 0
}
background { rgb <0.1, 0.15, 0.3> }

camera {
  perspective
  location <0, -8, 5>
  right <-1.3333333333333333, 0, 0>
  up <0, 1, 0>
  angle 60
  sky <0, 0, 1>
  look_at <0, 1, 0>
}

light_source { <3, -6, 9> color rgb <1, 1, 1> }

disc { <0, 0, 0>, <0, 0, 1>, 5 texture { pigment { rgb <0.8, 0.8, 0.7> } finish { ambient 0.1 diffuse 0.7 } } }
box { <-1.6, -2.9000000000000004, 0.19999999999999996>, <1.6, -1.5000000000000002, 2.5999999999999996> texture { pigment { rgbf <1, 1, 1, 1> } finish { ambient 0 diffuse 0 specular 0.5 roughness 0.016666666666666666 } } interior { ior 1.66 } }
sphere { <-1.2, 1.2, 1>, 1 texture { pigment { rgb <1, 0.2, 0.1> } finish { ambient 0.1 diffuse 0.7 specular 0.4 roughness 0.03333333333333333 } } }
torus { 0.8, 0.3 texture { pigment { rgb <0.1, 0.8, 0.3> } finish { ambient 0.1 diffuse 0.7 specular 0.4 roughness 0.03333333333333333 } } matrix <0, 0.9284766908852594, 0.3713906763541037, 0, -0.37139067635410367, 0.9284766908852592, 0.9999999999999999, 0, 0, 1.5, 1.5, 0.9> }
