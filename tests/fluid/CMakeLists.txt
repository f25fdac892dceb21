hibmpm_add_test(fluid_free_stream SOURCES test_free_stream.cpp RANKS 1 2 LABELS fluid)
hibmpm_add_test(fluid_taylor_green SOURCES test_taylor_green.cpp LABELS fluid slow)
hibmpm_add_test(fluid_channel_flows SOURCES test_channel_flows.cpp LABELS fluid slow)
hibmpm_add_test(fluid_cavity SOURCES test_cavity.cpp RANKS 1 2 LABELS fluid)
