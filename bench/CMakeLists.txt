# Benchmarks print figures as ratios against a baseline measured in the same
# run (never asserted as timed tests). Each bench/<name>_bench.cpp is one binary.
file(GLOB _bench CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${_bench})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE fala_player fala_stimuli fala_experiment fala_analysis benchmark::benchmark fala_warnings)
endforeach()
