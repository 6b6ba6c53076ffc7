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
