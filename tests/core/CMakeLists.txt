hybridgait_add_gtest(core_test SOURCES layout_test.cc registry_test.cc option_schema_test.cc
                     LIBS hybridgait::core)
