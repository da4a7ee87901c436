find_package(CLI11 REQUIRED)
add_executable(hemo-solve hemo_solve.cpp)
target_link_libraries(hemo-solve PRIVATE hemo::hemo CLI11::CLI11)
add_executable(hemo-bench hemo_bench.cpp)
target_link_libraries(hemo-bench PRIVATE hemo::hemo CLI11::CLI11)
install(TARGETS hemo-solve hemo-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Further benchmarks and studies: apps/bench_<name>.cpp becomes the executable hemo-bench-<name>.
file(GLOB extra_benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${extra_benches})
  get_filename_component(stem "${src}" NAME_WE)
  string(REPLACE "bench_" "" name "${stem}")
  string(REPLACE "_" "-" name "${name}")
  add_executable(hemo-bench-${name} "${src}")
  target_link_libraries(hemo-bench-${name} PRIVATE hemo::hemo CLI11::CLI11)
endforeach()
# The moving-disc comparison moves the disc the lattice tests move (tests/support/moving_disc.hpp).
target_include_directories(hemo-bench-moving-disc PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")
# The compliant channel is the one its validation test runs (tests/support/compliant_channel.hpp).
target_include_directories(hemo-bench-compliant-channel PRIVATE "${PROJECT_SOURCE_DIR}/tests/support")

# hemo-study: refinement and variant studies, error against cost (apps/study.cpp, apps/study/).
add_executable(hemo-study study.cpp study/study_run.cpp study/study_report.cpp)
target_link_libraries(hemo-study PRIVATE hemo::hemo CLI11::CLI11)
install(TARGETS hemo-study RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
