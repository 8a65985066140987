# Google Benchmark binaries (JSON output: --benchmark_format=json). One per module.
find_package(benchmark REQUIRED)

# vantage_add_benchmark(<name> SOURCES <files...> [LIBS <targets...>])
function(vantage_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  vantage_target_options(${name})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${ARG_LIBS})
endfunction()

foreach(module map metrics planning solvers experiments)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
