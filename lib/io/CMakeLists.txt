# io: not a layer but one name for the five that turn results into files and inputs into jobs
# (text, results, pictures, jobs, study), for code that linked hybridgait::io before they were
# split. Installed and exported like the layers.
add_library(hybridgait_io INTERFACE)
add_library(hybridgait::io ALIAS hybridgait_io)
set_target_properties(hybridgait_io PROPERTIES EXPORT_NAME io)
target_link_libraries(hybridgait_io INTERFACE hybridgait::text hybridgait::results
                      hybridgait::pictures hybridgait::jobs hybridgait::study)
set_property(GLOBAL APPEND PROPERTY HYBRIDGAIT_EXPORTED_TARGETS hybridgait_io)
