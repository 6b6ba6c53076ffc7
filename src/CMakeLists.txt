# The library: one static target, layered folders (geometry <- triangulation <-
# domain <- mesher <- optimize <- pipeline <- io); nothing points upward.
find_library(MUPARSER_LIBRARY muparser REQUIRED)
find_path(MUPARSER_INCLUDE_DIR muParser.h PATH_SUFFIXES muParser REQUIRED)
# The image readers and writers: zlib for .gz and compressed MetaImage/NRRD
# data, and the NIfTI header structs of libnifti2-dev (headers only: Debian
# 12 ships no nifti2_io.h, and the readers parse the headers themselves).
find_package(ZLIB REQUIRED)
find_path(NIFTI_INCLUDE_DIR nifti1.h PATH_SUFFIXES nifti REQUIRED)

file(GLOB_RECURSE TESSA_LIB_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/geometry/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/triangulation/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/domain/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/mesher/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/optimize/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(tessa STATIC ${TESSA_LIB_SOURCES})
add_library(tessa::tessa ALIAS tessa)
target_include_directories(tessa
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${MUPARSER_INCLUDE_DIR} ${NIFTI_INCLUDE_DIR})
target_link_libraries(tessa PRIVATE ${MUPARSER_LIBRARY} ZLIB::ZLIB)
# Tests and benchmarks reach private headers through this interface target;
# the command (src/cli) links `tessa` and sees include/ only.
add_library(tessa_internal INTERFACE)
target_include_directories(tessa_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tessa_internal INTERFACE tessa)
target_compile_definitions(tessa PUBLIC TESSA_VERSION="${PROJECT_VERSION}")

add_subdirectory(cli)
