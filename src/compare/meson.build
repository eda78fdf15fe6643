# src/compare: the pointlike and finite-element columns of `recoil compare`.
rc_compare_lib = static_library('rc_compare', files('rc_compare.c'),
  include_directories : recoil_inc, dependencies : [rc_thermal_dep, rc_pointlike_dep])
rc_compare_dep = declare_dependency(link_with : rc_compare_lib,
  dependencies : [rc_thermal_dep, rc_pointlike_dep])
