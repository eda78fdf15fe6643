recoil_exe = executable('recoil',
  files('main.c', 'rc_cli.c', 'rc_json.c', 'cmd_mesh.c', 'cmd_viewfactors.c', 'cmd_solve.c',
  'cmd_thermal.c', 'cmd_pointlike.c', 'cmd_compare.c'),
  include_directories : [recoil_inc, include_directories('..')],
  dependencies : recoil_dep,
  install : true)
