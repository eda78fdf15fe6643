# src/xml: XML documents (parsing, the attribute table of an embedded RELAX
# NG schema, validation) behind opaque handles.  The only stage given
# libxml2 (rc_xml.c); the scene and study readers use rc_xml.h.
rc_xml_lib = static_library('rc_xml', files('rc_xml.c'),
  include_directories : recoil_inc, dependencies : [rc_core_dep, xml_dep])
rc_xml_dep = declare_dependency(link_with : rc_xml_lib, dependencies : [rc_core_dep])
