# src/scene: the scene reader (XML, RELAX NG) and its targets.  The only
# stage given libxml2 (rc_xml.h is internal to the XML readers).
scene_schema_c = custom_target('scene_schema',
  input : 'scene.rng',
  output : 'rc_scene_schema.c',
  command : [python, files('../../scripts/embed-text.py'), 'rc_scene_schema_rng', '@INPUT@', '@OUTPUT@'])
rc_scene_lib = static_library('rc_scene',
  files('rc_scene.c', 'rc_scene_values.c', 'rc_scene_part.c', 'rc_target.c', 'rc_xml.c', 'rc_names.c') + [scene_schema_c],
  include_directories : recoil_inc, dependencies : [rc_core_dep, xml_dep])
rc_scene_dep = declare_dependency(link_with : rc_scene_lib, dependencies : [rc_core_dep])
