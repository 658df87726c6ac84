# Video port benches: one bench per executable, sc_start once.
dm642_add_gtest(test_vport_overrun SOURCES test_vport_overrun.cpp LIBS dm642_model_vport
                TIMEOUT 60)
dm642_add_gtest(test_vport_stereo SOURCES test_vport_stereo.cpp LIBS dm642_model_vport
                TIMEOUT 300)
dm642_add_gtest(test_vport_raw_sync SOURCES test_vport_raw_sync.cpp LIBS dm642_model_vport
                TIMEOUT 60)
dm642_add_gtest(test_vport_slow_service SOURCES test_vport_slow_service.cpp
                LIBS dm642_model_vport TIMEOUT 60)
