file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(bench_sources)
  qt_add_executable(positioner-bench ${bench_sources})
  target_link_libraries(positioner-bench PRIVATE positioner_devices positioner_warnings)
endif()

# GUI-side benches, one executable a folder: bench/<name>/*.cpp -> positioner-<name>-bench.
foreach(name plot loop)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(sources AND TARGET positioner_plots AND TARGET positioner_session)
    qt_add_executable(positioner-${name}-bench ${sources})
    target_link_libraries(positioner-${name}-bench PRIVATE positioner_plots positioner_session
                          positioner_devices positioner_warnings)
  endif()
endforeach()
