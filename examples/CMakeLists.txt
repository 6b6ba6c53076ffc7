# One runnable program per case of the manual; each also runs as a test.
foreach(ex mesh_implicit_sphere mesh_implicit_sizing_field mesh_torus_sphere mesh_implicit_domains_sign_vectors)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE tessa::tessa)
  set_target_properties(${ex} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  if(TESSA_BUILD_TESTS)
    add_test(NAME example_${ex} COMMAND ${ex} ${CMAKE_CURRENT_BINARY_DIR}/${ex}.mesh)
  endif()
endforeach()

# The optimization examples write several meshes: their argument is the
# directory to write them in.
foreach(ex mesh_optimization_example mesh_optimization_lloyd_example)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE tessa::tessa)
  set_target_properties(${ex} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  if(TESSA_BUILD_TESTS)
    add_test(NAME example_${ex} COMMAND ${ex} ${CMAKE_CURRENT_BINARY_DIR})
  endif()
endforeach()
