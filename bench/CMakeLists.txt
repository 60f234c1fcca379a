# Statistics, timing and memory helpers every bench shares.
add_library(positioner_bench_support STATIC support/bench_stats.h support/bench_stats.cpp
            support/bare_loop.h support/bare_loop.cpp)
target_include_directories(positioner_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(positioner_bench_support PUBLIC positioner_version PRIVATE positioner_warnings)

# The batch runner's speed and memory: bench/*.cpp -> positioner-bench.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
qt_add_executable(positioner-bench ${bench_sources})
target_link_libraries(positioner-bench PRIVATE positioner_devices positioner_bench_support
                      positioner_warnings)

# GUI-side benches, one executable a folder: bench/<name>/*.cpp -> positioner-<name>-bench.
foreach(name plot loop serial)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(sources AND TARGET positioner_plots AND TARGET positioner_session)
    qt_add_executable(positioner-${name}-bench ${sources})
    target_link_libraries(positioner-${name}-bench PRIVATE positioner_plots positioner_session
                          positioner_devices positioner_bench_support positioner_warnings)
    if(TARGET positioner-emulator)
      target_compile_definitions(positioner-${name}-bench PRIVATE
        POSITIONER_EMULATOR="$<TARGET_FILE:positioner-emulator>")
    endif()
    if(TARGET positioner_studio_lib)
      target_link_libraries(positioner-${name}-bench PRIVATE positioner_studio_lib)
    endif()
  endif()
endforeach()

# The switching PID+ (ours) against the paper's law on held-out starts and seeds: core only.
add_executable(positioner-plus-eval ${CMAKE_CURRENT_SOURCE_DIR}/plus/plus_eval.cpp)
target_link_libraries(positioner-plus-eval PRIVATE positioner_core positioner_warnings)
set_target_properties(positioner-plus-eval PROPERTIES AUTOMOC OFF AUTOUIC OFF AUTORCC OFF)

# A 1000-run study's wall time (docs/performance.md, "Studies").
qt_add_executable(positioner-study-bench ${CMAKE_CURRENT_SOURCE_DIR}/study/study_bench.cpp)
target_link_libraries(positioner-study-bench PRIVATE positioner_devices positioner_warnings)
