# QCustomPlot views of runs (θ with the ±Δθ band and φ/100, as in the paper's figures).
file(GLOB plot_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
if(NOT plot_sources)
  return()
endif()
add_library(positioner_plots STATIC ${plot_sources})
target_include_directories(positioner_plots PUBLIC ${PROJECT_SOURCE_DIR})  # "plots/live_plot.h"
target_link_libraries(positioner_plots PUBLIC positioner_core Qt6::Widgets Qt6::PrintSupport Qt6::Svg
                      QCustomPlotQt6::QCustomPlotQt6 PRIVATE positioner_warnings)
