recoil_sources += files('rc_csv.c', 'rc_error.c', 'rc_io.c', 'rc_num.c', 'rc_progress.c',
                        'rc_signal.c')
