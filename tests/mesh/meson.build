# tests/mesh: unit tests of src/mesh (one program each; references computed in the test)
mesh_tests = {
  'tessellate' : files('test_tessellate.c'),
  'tess_input' : files('test_tess_input.c'),
  'meshio' : files('test_meshio.c'),
  'quality' : files('test_quality.c'),
}
foreach name, src : mesh_tests
  exe = executable('test_' + name, src, dependencies : recoil_dep,
    include_directories : [recoil_inc, include_directories('..')])
  test(name, exe, args : [meson.project_source_root()], suite : ['unit', 'sanitize'],
    timeout : 300)
endforeach

# VTU output: test_vtu writes a .vtu, vtu_check.py reads it back with VTK
# (Debian's /usr/bin/python3 with python3-vtk9, from scripts/install-deps;
# a missing VTK fails the test rather than skipping it).
test_vtu_exe = executable('test_vtu', files('test_vtu.c'), dependencies : recoil_dep,
  include_directories : [recoil_inc, include_directories('..')])
vtk_python = find_program('/usr/bin/python3')
test('vtu', vtk_python, args : [files('vtu_check.py'), test_vtu_exe], suite : ['unit'],
  timeout : 300)
