find_package(GTest REQUIRED)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(GMPXX_LIBRARY gmpxx REQUIRED)
include(GoogleTest)

# One test executable per layer folder, mirroring src/.
foreach(layer geometry triangulation domain mesher optimize pipeline io)
  file(GLOB TESTS_${layer} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp)
  if(TESTS_${layer})
    add_executable(test_${layer} ${TESTS_${layer}})
    target_include_directories(test_${layer} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(test_${layer} PRIVATE TESSA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_libraries(test_${layer} PRIVATE tessa_internal GTest::gtest GTest::gtest_main
      ${GMPXX_LIBRARY} ${GMP_LIBRARY})
    # Test names start with the layer ("io.ReadMedit.FreeFormatSyntax"): ctest -R io runs a layer.
    gtest_discover_tests(test_${layer} TEST_PREFIX "${layer}." DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The image tests write NIfTI headers and zlib streams by hand, and read the
# CGAL images (liver.inr.gz, ...) when TESSA_DATA_DIR holds them.
if(TARGET test_io)
  find_package(ZLIB REQUIRED)
  target_include_directories(test_io PRIVATE ${NIFTI_INCLUDE_DIR})
  target_link_libraries(test_io PRIVATE ZLIB::ZLIB)
  if(TESSA_DATA_DIR)
    target_compile_definitions(test_io PRIVATE TESSA_DATA_DIR="${TESSA_DATA_DIR}")
  endif()
endif()

# What the tessa command (and the Python module) builds on, through the public
# headers only: linked, like the command, to `tessa` and not `tessa_internal`.
file(GLOB TESTS_cli CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(test_cli ${TESTS_cli})
target_link_libraries(test_cli PRIVATE tessa GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_cli TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60)

# The tessa command end to end (Debian's python3: the one with the packages).
add_test(NAME cli_end_to_end COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:tessa_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
