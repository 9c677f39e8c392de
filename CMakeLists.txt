## shatter: hybrid mesh/meshfree fracture and debris-cloud simulation.
cmake_minimum_required(VERSION 3.13.4)

find_package(deal.II 9.4 REQUIRED HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})

# Release by default: the hot loops are what this code is about.
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE "Release" CACHE STRING "Debug or Release" FORCE)
endif()
deal_ii_initialize_cached_variables()

project(shatter CXX)

option(SHATTER_WITH_RENDER
  "Build the off-screen renderer (needs CGAL, VTK, OSMesa); OFF for headless clusters" ON)
option(SHATTER_NATIVE "Compile the hot kernels for the build machine's CPU (-march=native)" ON)

file(GLOB_RECURSE SHATTER_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/source/*.cc)
list(REMOVE_ITEM SHATTER_SOURCES ${CMAKE_SOURCE_DIR}/source/main.cc
  ${CMAKE_SOURCE_DIR}/source/validate.cc)

# The CGAL mesher (the heaviest file to compile): one object file for the
# library and its sanitized twin (CGAL itself is not what the sanitizers
# look at).
list(REMOVE_ITEM SHATTER_SOURCES ${CMAKE_SOURCE_DIR}/source/mesh/implicit_mesher.cc)
add_library(shatter_cgal_mesher OBJECT ${CMAKE_SOURCE_DIR}/source/mesh/implicit_mesher.cc)
set_target_properties(shatter_cgal_mesher PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(shatter_cgal_mesher PUBLIC ${CMAKE_SOURCE_DIR}/include)
deal_ii_setup_target(shatter_cgal_mesher)
target_compile_options(shatter_cgal_mesher PRIVATE $<$<CONFIG:Release>:-g0 -O3>)
if(SHATTER_NATIVE)
  target_compile_options(shatter_cgal_mesher PRIVATE -march=native)
endif()
target_precompile_headers(shatter_cgal_mesher PRIVATE ${CMAKE_SOURCE_DIR}/include/shatter/base/pch.h)

# zlib (a dependency of Debian's libdeal.ii-dev): CRC-32 of checkpoints and
# render state files.
find_package(ZLIB REQUIRED)
# jsoncpp (on Debian the JSON library VTK uses): summary.json.
find_package(jsoncpp CONFIG REQUIRED)
add_library(shatter SHARED ${SHATTER_SOURCES} $<TARGET_OBJECTS:shatter_cgal_mesher>)
target_include_directories(shatter PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(shatter ZLIB::ZLIB JsonCpp::JsonCpp)
# The material library of the source tree (prm/materials), the last place a
# 'Material NAME/Library' entry is looked up.
target_compile_definitions(shatter PRIVATE SHATTER_MATERIALS_DIR="${CMAKE_SOURCE_DIR}/prm/materials"
  SHATTER_PRM_DIR="${CMAKE_SOURCE_DIR}/prm")
deal_ii_setup_target(shatter)
# deal.II's flags carry -g; debug info for a Release build only slows compilation.
# -fno-math-errno: sqrt becomes one instruction (and vectorizes in the
# element kernels' batches); nothing here reads errno after a math call.
target_compile_options(shatter PRIVATE $<$<CONFIG:Release>:-g0 -O3> -fno-math-errno)
if(SHATTER_NATIVE)
  target_compile_options(shatter PRIVATE -march=native)
endif()
# Precompiled deal.II headers: most of the compile time of every translation unit.
target_precompile_headers(shatter PRIVATE ${CMAKE_SOURCE_DIR}/include/shatter/base/pch.h)

add_executable(shatter_exe ${CMAKE_SOURCE_DIR}/source/main.cc)
set_target_properties(shatter_exe PROPERTIES OUTPUT_NAME shatter)
deal_ii_setup_target(shatter_exe)
target_link_libraries(shatter_exe shatter)
target_compile_options(shatter_exe PRIVATE $<$<CONFIG:Release>:-g0>)

# The same library and driver built with AddressSanitizer and
# UndefinedBehaviorSanitizer (-O1): tests/core/bad_input_sanitized runs the
# corpus of malformed inputs and a short scene through it.  Costs about three
# minutes of build on two cores; OFF skips it.
option(SHATTER_SANITIZERS "Build shatter-sanitized (ASan + UBSan) for the bad-input test" ON)
if(SHATTER_SANITIZERS)
  set(SHATTER_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_library(shatter_sanitized SHARED ${SHATTER_SOURCES} $<TARGET_OBJECTS:shatter_cgal_mesher>)
  target_include_directories(shatter_sanitized PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(shatter_sanitized ZLIB::ZLIB JsonCpp::JsonCpp)
  target_compile_definitions(shatter_sanitized PRIVATE
    SHATTER_MATERIALS_DIR="${CMAKE_SOURCE_DIR}/prm/materials"
    SHATTER_PRM_DIR="${CMAKE_SOURCE_DIR}/prm")
  deal_ii_setup_target(shatter_sanitized)
  target_compile_options(shatter_sanitized PRIVATE ${SHATTER_SANITIZE_FLAGS} -g0 -O1)
  target_link_options(shatter_sanitized PUBLIC ${SHATTER_SANITIZE_FLAGS})
  target_precompile_headers(shatter_sanitized PRIVATE ${CMAKE_SOURCE_DIR}/include/shatter/base/pch.h)
  add_executable(shatter_sanitized_exe ${CMAKE_SOURCE_DIR}/source/main.cc)
  set_target_properties(shatter_sanitized_exe PROPERTIES OUTPUT_NAME shatter-sanitized)
  deal_ii_setup_target(shatter_sanitized_exe)
  target_compile_options(shatter_sanitized_exe PRIVATE ${SHATTER_SANITIZE_FLAGS} -g0 -O1)
  target_link_libraries(shatter_sanitized_exe shatter_sanitized)
endif()

# The verification study (doc/validation.md): the cases of the test suite at
# several resolutions and safety factors.
add_executable(shatter_validate ${CMAKE_SOURCE_DIR}/source/validate.cc)
set_target_properties(shatter_validate PROPERTIES OUTPUT_NAME shatter-validate)
deal_ii_setup_target(shatter_validate)
target_link_libraries(shatter_validate shatter)
target_compile_options(shatter_validate PRIVATE $<$<CONFIG:Release>:-g0>)

# The renderer's stack (CGAL, Eigen, VTK, OSMesa): the simulator itself needs
# none of it beyond deal.II, so a headless cluster builds with
# -DSHATTER_WITH_RENDER=OFF.
if(SHATTER_WITH_RENDER)
  find_package(CGAL REQUIRED)
  find_package(Eigen3 REQUIRED)
  find_package(VTK REQUIRED COMPONENTS CommonCore IOImage IOXML IOPLY IOGeometry)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  message(STATUS "shatter: renderer stack found (CGAL ${CGAL_VERSION}, VTK ${VTK_VERSION}, OSMesa ${OSMESA_VERSION})")
  if(EXISTS ${CMAKE_SOURCE_DIR}/render/CMakeLists.txt)
    add_subdirectory(render)
  endif()
endif()

enable_testing()
add_subdirectory(tests)

# Benchmarks: figures, not pass/fail (see doc/benchmarks.md).
add_custom_target(benchmarks
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/run_benchmarks.sh $<TARGET_FILE:shatter_exe> ${CMAKE_SOURCE_DIR}
  DEPENDS shatter_exe
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  USES_TERMINAL)

# The verification study: error against run time, orders of convergence, the
# scenes' energy and mass errors, stiff and extreme cases (doc/validation.md;
# about an hour; SHATTER_VALIDATION_QUICK=1 for a smoke test).
add_custom_target(validation
  COMMAND ${CMAKE_SOURCE_DIR}/scripts/run_validation.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
  DEPENDS shatter_exe shatter_validate
  WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
  USES_TERMINAL)
