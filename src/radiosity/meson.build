recoil_sources += files('rc_radiosity.c', 'rc_spd.c')
