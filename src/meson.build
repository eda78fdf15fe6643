configure_file(output : 'rc_config.h', configuration : conf)
subdir('core')
subdir('scene')
subdir('mesh')
subdir('trace')
subdir('radiosity')
subdir('thermal')
subdir('force')
subdir('solve')
subdir('pointlike')
subdir('study')

recoil_lib = static_library('recoil', recoil_sources,
  include_directories : recoil_inc,
  dependencies : [xml_dep, m_dep, thread_dep, embree_dep, suitesparse_dep, sundials_dep, mpi_dep])
recoil_dep = declare_dependency(link_with : recoil_lib, include_directories : recoil_inc,
  dependencies : [m_dep, thread_dep])

# the fuzz tree (-Dfuzz=true) builds the library and the harnesses only
if not get_option('fuzz')
  subdir('cli')
endif
