recoil_sources += files('rc_error.c', 'rc_io.c', 'rc_progress.c', 'rc_signal.c')
