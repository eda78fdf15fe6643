# src/mesherr: the mesh-discretisation error (docs/theory.md section 11).
rc_mesherr_lib = static_library('rc_mesherr', files('rc_mesherr.c'),
  include_directories : recoil_inc, dependencies : [rc_thermal_dep])
rc_mesherr_dep = declare_dependency(link_with : rc_mesherr_lib, dependencies : [rc_thermal_dep])
