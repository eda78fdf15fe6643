# src/force: force, torque and acceleration books (Eqs. 13-18).
rc_force_lib = static_library('rc_force', files('rc_force.c'),
  include_directories : recoil_inc, dependencies : [rc_radiosity_dep])
rc_force_dep = declare_dependency(link_with : rc_force_lib, dependencies : [rc_radiosity_dep])
