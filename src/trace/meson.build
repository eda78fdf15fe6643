# src/trace: ray tracing (owned by the exchange-factor work)
recoil_sources += files('rc_embree.c', 'rc_qmc.c', 'rc_trace.c', 'rc_trace_post.c',
                        'rc_trace_io.c', 'rc_trace_var.c', 'rc_trace_check.c')
