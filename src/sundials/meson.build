# src/sundials: KINSOL and CVODE with KLU.  The only stage given SUNDIALS
# (its headers are included in rc_sundials_impl.h only).
rc_sundials_lib = static_library('rc_sundials',
  files('rc_sundials.c', 'rc_sundials_steady.c', 'rc_sundials_transient.c'),
  include_directories : recoil_inc, dependencies : [rc_mesh_dep, sundials_dep])
rc_sundials_dep = declare_dependency(link_with : rc_sundials_lib, dependencies : [rc_mesh_dep])
