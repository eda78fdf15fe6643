recoil_sources += files('rc_spd.c')
