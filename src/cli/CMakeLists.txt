# The tessa command is a client of the library like any other: it links the
# `tessa` target, whose public include directory is include/ only, so that an
# #include of a private header (domain/..., mesher/...) does not compile here.
# One file per subcommand and per flag group (see each file's first lines).
add_executable(tessa_cli
  main.cpp
  mesh_command.cpp
  optimize_command.cpp
  domain_flags.cpp
  criteria_flags.cpp
  optimizer_flags.cpp
  flag_names.cpp
  initial_points_file.cpp
  report.cpp)
set_target_properties(tessa_cli PROPERTIES OUTPUT_NAME tessa RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(tessa_cli PRIVATE tessa)
