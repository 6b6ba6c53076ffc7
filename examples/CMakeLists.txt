# One runnable program per case of the manual; each also runs as a test.
foreach(ex mesh_implicit_sphere mesh_implicit_sizing_field mesh_torus_sphere mesh_implicit_domains_sign_vectors mesh_hybrid_mesh_domain mesh_3D_image_with_custom_initialization)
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

# The polyhedral and image examples read the manual's surfaces and images from Debian's libcgal-demo
# data, extracted by scripts/cgal-data.sh into TESSA_DATA_DIR (run-tests.sh
# does both; a missing file makes the example fail, naming it).
set(TESSA_DATA_DIR "${PROJECT_BINARY_DIR}/cgal-data" CACHE PATH
    "CGAL demo data (scripts/cgal-data.sh DIR) for the polyhedral examples")
set(meshes ${TESSA_DATA_DIR}/meshes)
set(images ${TESSA_DATA_DIR}/images)
set(polyhedral_examples
  "mesh_polyhedral_domain\;${meshes}/elephant.off\;${CMAKE_CURRENT_BINARY_DIR}"
  "mesh_polyhedral_domain_with_surfaces\;${meshes}/horizons.off\;${meshes}/horizons-domain.off\;${CMAKE_CURRENT_BINARY_DIR}/horizons.mesh"
  "remesh_polyhedral_surface\;${meshes}/lion-head.off\;${CMAKE_CURRENT_BINARY_DIR}/lion-head.off"
  "mesh_polyhedral_complex\;${meshes}\;${CMAKE_CURRENT_BINARY_DIR}/complex.mesh"
  "mesh_3D_image\;${images}/liver.inr.gz\;${CMAKE_CURRENT_BINARY_DIR}/liver.mesh"
  "mesh_3D_gray_image\;${images}/skull_2.9.inr\;${CMAKE_CURRENT_BINARY_DIR}/skull.mesh"
  "mesh_3D_image_variable_size\;${images}/liver.inr.gz\;${CMAKE_CURRENT_BINARY_DIR}/liver_sized.mesh"
  "mesh_3D_weighted_image\;${images}/liver.inr.gz\;${CMAKE_CURRENT_BINARY_DIR}/liver_weighted.mesh")
foreach(entry ${polyhedral_examples})
  set(args ${entry})
  list(POP_FRONT args ex)
  add_executable(${ex} ${ex}.cpp)
  target_link_libraries(${ex} PRIVATE tessa::tessa)
  set_target_properties(${ex} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/examples)
  if(TESSA_BUILD_TESTS)
    add_test(NAME example_${ex} COMMAND ${ex} ${args})
  endif()
endforeach()
