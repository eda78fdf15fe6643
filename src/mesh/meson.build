recoil_sources += files('rc_mesh.c', 'rc_tess.c', 'rc_meshio.c', 'rc_quality.c', 'rc_vtu.c')
