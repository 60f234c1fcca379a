# I/O: the rigs and their serial devices; formats/ reads and writes the files (presets, run and
# live logs, identification exports). The codecs the devices speak are a library of their own
# (codecs/). Includes name the layer ("devices/formats/presets.h"): the include root is the
# repository's.
add_subdirectory(codecs)
file(GLOB device_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h
     ${CMAKE_CURRENT_SOURCE_DIR}/formats/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/formats/*.h)
add_library(positioner_devices STATIC ${device_sources})
qt_add_resources(positioner_devices "presets"
  PREFIX "/presets"
  BASE "${PROJECT_SOURCE_DIR}/resources"
  FILES "${PROJECT_SOURCE_DIR}/resources/presets.json")
target_include_directories(positioner_devices PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(positioner_devices PUBLIC positioner_core positioner_codecs Qt6::Core Qt6::SerialPort PRIVATE positioner_warnings)
