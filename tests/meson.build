# Unit tests (C), one program each; every program asserts physics or
# geometry against values computed independently in the test itself.
unit_tests = {
  'tessellate' : files('test_tessellate.c'),
  'meshio' : files('test_meshio.c'),
  'quality' : files('test_quality.c'),
  'scene' : files('test_scene.c'),
  'spd' : files('test_spd.c'),
  'radiosity' : files('test_radiosity.c'),
  'paper' : files('test_paper.c'),
  'mesherr' : files('test_mesherr.c'),
}
foreach name, src : unit_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep, include_directories : recoil_inc)
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach

# VTU output: test_vtu writes a .vtu, vtu_check.py reads it back with VTK
# (Debian's /usr/bin/python3 with python3-vtk9, from scripts/install-deps;
# a missing VTK fails the test rather than skipping it).
test_vtu_exe = executable('test_vtu', files('test_vtu.c'), dependencies : recoil_dep,
  include_directories : recoil_inc)
vtk_python = find_program('/usr/bin/python3')
test('vtu', vtk_python, args : [files('vtu_check.py'), test_vtu_exe], suite : ['unit'],
  timeout : 300)

subdir('cli')
subdir('trace')
subdir('thermal')
subdir('pointlike')
subdir('study')
subdir('hostile')

test('format', files('../scripts/check-format'), args : [meson.project_build_root()],
  suite : ['lint'], timeout : 600)
