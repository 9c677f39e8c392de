# deal.II-style tests: NAME.cc (or NAME.prm run by TEST_TARGET) + NAME.output,
# compared by numdiff.  Each test asserts its own tolerance with AssertThrow.
# A test whose scene is only a scene reads it from core/scenes/NAME.prm
# (tests.h: test_scene, scene_text); a NAME.prm next to NAME.cc would be a
# second test of that name for deal.II's pickup.
set(TEST_LIBRARIES shatter)
set(TEST_TARGET shatter_exe)
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
# Tests that check the command line run the real executable.
add_compile_definitions(SHATTER_EXECUTABLE="$<TARGET_FILE:shatter_exe>")
add_compile_definitions(SHATTER_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(SHATTER_SANITIZERS)
  add_compile_definitions(SHATTER_SANITIZED_EXECUTABLE="$<TARGET_FILE:shatter_sanitized_exe>")
endif()
add_subdirectory(core)
if(SHATTER_WITH_RENDER)
  add_subdirectory(render)
endif()
