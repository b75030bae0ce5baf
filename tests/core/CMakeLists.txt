# option_schema_test checks the schema on the layers' own declarations, so it sees their headers.
hybridgait_add_gtest(core_test SOURCES layout_test.cc registry_test.cc option_schema_test.cc
                                       name_table_test.cc
                     LIBS hybridgait::core hybridgait::jobs)
