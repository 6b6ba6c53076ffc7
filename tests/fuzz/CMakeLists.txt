# libFuzzer targets, one per file reader (TESSA_FUZZ=ON, clang; run by
# scripts/run-fuzz.sh on the seed corpus in corpus/<reader>/).
#
# A target compiles the reader's sources itself rather than linking `tessa`:
# building it takes seconds instead of the whole library, and libFuzzer's
# coverage counts the reader's code only. The global TESSA_FUZZ flags
# (fuzzer-no-link, ASan, UBSan) instrument them; -fsanitize=fuzzer adds
# libFuzzer's main at link time.
set(TESSA_SRC ${PROJECT_SOURCE_DIR}/src)

# The medit reader, and io::check_mesh that its meshes must pass.
add_executable(medit_fuzz medit_fuzz.cpp ${TESSA_SRC}/io/medit_reader.cpp ${TESSA_SRC}/io/file_text.cpp
  ${TESSA_SRC}/io/output.cpp)
target_include_directories(medit_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include ${TESSA_SRC})
target_link_options(medit_fuzz PRIVATE -fsanitize=fuzzer)

# The four surface readers (OFF, STL, OBJ, PLY), one target for all, and the
# checks and repair on what they read: see surface_fuzz.cpp.
add_executable(surface_fuzz surface_fuzz.cpp ${TESSA_SRC}/io/off_reader.cpp
  ${TESSA_SRC}/io/stl_reader.cpp ${TESSA_SRC}/io/obj_reader.cpp ${TESSA_SRC}/io/ply_reader.cpp
  ${TESSA_SRC}/io/file_text.cpp ${TESSA_SRC}/domain/surface_check.cpp
  ${TESSA_SRC}/domain/surface_repair.cpp ${TESSA_SRC}/geometry/triangle_intersection.cpp
  ${TESSA_SRC}/geometry/triangle_tree.cpp ${TESSA_SRC}/geometry/predicates.cpp)
target_include_directories(surface_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include ${TESSA_SRC})
target_link_options(surface_fuzz PRIVATE -fsanitize=fuzzer)

# The image readers (INR, NIfTI, MetaImage, NRRD), one target for all: the
# first byte of an input chooses the format (see image_fuzz.cpp).
find_package(ZLIB REQUIRED)
add_executable(image_fuzz image_fuzz.cpp ${TESSA_SRC}/domain/image.cpp ${TESSA_SRC}/io/image_reader.cpp
  ${TESSA_SRC}/io/image_inr.cpp ${TESSA_SRC}/io/image_nifti.cpp ${TESSA_SRC}/io/image_metaimage.cpp
  ${TESSA_SRC}/io/image_nrrd.cpp ${TESSA_SRC}/io/file_text.cpp)
target_include_directories(image_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include ${TESSA_SRC}
  ${NIFTI_INCLUDE_DIR})
target_link_libraries(image_fuzz PRIVATE ZLIB::ZLIB)
target_link_options(image_fuzz PRIVATE -fsanitize=fuzzer)
