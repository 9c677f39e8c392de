# shatter-render: the off-screen renderer (OSMesa, VTK for the files).
# Eigen for CGAL's shape smoothing (CGAL::Eigen3_support).
include(CGAL_Eigen3_support)
add_library(shatter_render SHARED renderer.cc render_mesh.cc reconstruction.cc cleanup.cc mesh_export.cc)
target_include_directories(shatter_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
deal_ii_setup_target(shatter_render)
target_link_libraries(shatter_render shatter CGAL::CGAL CGAL::Eigen3_support PkgConfig::OSMESA ${VTK_LIBRARIES})
target_compile_options(shatter_render PRIVATE $<$<CONFIG:Release>:-g0 -O2>)

add_executable(shatter_render_exe main.cc)
set_target_properties(shatter_render_exe PROPERTIES OUTPUT_NAME shatter-render
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
deal_ii_setup_target(shatter_render_exe)
target_link_libraries(shatter_render_exe shatter_render)
target_compile_options(shatter_render_exe PRIVATE $<$<CONFIG:Release>:-g0>)
