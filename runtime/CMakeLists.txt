# Header-only, hard real-time: no heap, no exceptions, no RTTI, no I/O.
add_library(bmds_runtime INTERFACE)
add_library(bmds::runtime ALIAS bmds_runtime)
target_include_directories(bmds_runtime INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${BMDS_INSTALL_INCLUDEDIR}>)
target_link_libraries(bmds_runtime INTERFACE Eigen3::Eigen)
target_compile_features(bmds_runtime INTERFACE cxx_std_17)

# Poisoned identifiers (libcanard's habit): fail at configure time when runtime/ mentions
# anything that allocates, throws or does I/O.
file(GLOB_RECURSE _bmds_runtime_headers CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp")
foreach(_header IN LISTS _bmds_runtime_headers)
  file(STRINGS "${_header}" _lines)
  set(_line_no 0)
  foreach(_line IN LISTS _lines)
    math(EXPR _line_no "${_line_no} + 1")
    string(REGEX REPLACE "//.*$" "" _code "${_line}")
    if(_code MATCHES "(^|[^A-Za-z0-9_])(new|delete|malloc|calloc|realloc|free|throw|try|catch|typeid|dynamic_cast|printf|fprintf|puts|std::vector|std::string|std::map|std::function|std::cout|std::cerr|iostream|fstream|sstream)([^A-Za-z0-9_]|$)")
      message(FATAL_ERROR "runtime/ must not allocate, throw or do I/O: ${_header}:${_line_no}: ${_line}")
    endif()
  endforeach()
endforeach()
