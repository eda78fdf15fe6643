# src/sundials: KINSOL and CVODE with KLU.  The only stage given SUNDIALS
# (rc_sundials.c).
rc_sundials_lib = static_library('rc_sundials', files('rc_sundials.c'),
  include_directories : recoil_inc, dependencies : [rc_mesh_dep, sundials_dep])
rc_sundials_dep = declare_dependency(link_with : rc_sundials_lib, dependencies : [rc_mesh_dep])
