# tests/hostile: hostile input files and environments (issue 14), each a
# regression test of one finding; in the release suite and under ASan+UBSan.
hostile_python = find_program('/usr/bin/python3')

test_parsers_exe = executable('test_parsers', files('test_parsers.c'), dependencies : recoil_dep,
  include_directories : [recoil_inc, include_directories('..')])
test('hostile-parsers', test_parsers_exe, suite : ['hostile', 'unit', 'sanitize'], timeout : 120)
test('hostile-plot-labels', hostile_python, args : [files('plot_labels.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-trace-file', hostile_python, args : [files('trace_file.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-outfiles', hostile_python, args : [files('outfiles.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-xml-entities', hostile_python, args : [files('xml_entities.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 120)
test('hostile-stdout-full', hostile_python, args : [files('stdout_full.py'), recoil_exe,
  files('../scenes/analytic-areas.xml'), files('../../validation/force/plate.xml'),
  files('../../validation/thermal/cube-cooling.xml')],
  suite : ['hostile', 'sanitize'], timeout : 300)

# hostile scenes in the bad-input contract (tests/cli/bad_input.py): one
# FILE:LINE: line, exit 2, nothing on stdout, no output file; [file, command]
hostile_cases = [
  ['power-hex-subnormal.xml', 'mesh'],
  ['power-subnormal.xml', 'mesh'],
  ['size-hex.xml', 'mesh'],
  ['thermal-powered-zero-area.xml', 'solve-thermal'],
  ['thermal-powered-zero-area.xml', 'solve'],
  ['scene-two-spacecraft.xml', 'mesh'],
  ['scene-two-environments.xml', 'mesh'],
  ['scene-no-part.xml', 'mesh'],
]
foreach c : hostile_cases
  test('hostile-' + c[1] + '-' + c[0].replace('.xml', ''), hostile_python,
    args : [bad_input, recoil_exe, files(c[0]), c[1]],
    suite : ['hostile', 'sanitize'], timeout : 120)
endforeach
test('hostile-many-parts', hostile_python, args : [files('many_parts.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 600)
test('hostile-polygon-points', hostile_python, args : [files('polygon_points.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
test('hostile-input-limits', hostile_python, args : [files('input_limits.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 120)
test('hostile-csv-names', hostile_python, args : [files('csv_names.py'), recoil_exe],
  suite : ['hostile', 'sanitize'], timeout : 300)
