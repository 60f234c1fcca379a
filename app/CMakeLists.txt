# Executables. Each front end lives in its own folder; the libraries hold the logic. Includes
# name the folder ("session/session.h"): the include root is app/.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.h)
list(FILTER cli_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(positioner_cli_lib STATIC ${cli_sources})
target_include_directories(positioner_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(positioner_cli_lib PUBLIC positioner_devices positioner_session Qt6::Core PRIVATE positioner_warnings)

qt_add_executable(positioner-cli cli/main.cpp)
target_link_libraries(positioner-cli PRIVATE positioner_cli_lib positioner_warnings)

file(GLOB docs_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/docs-tool/*.cpp)
if(docs_sources AND TARGET positioner_plots)
  qt_add_executable(positioner-docs ${docs_sources})
  target_include_directories(positioner-docs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(positioner-docs PRIVATE positioner_plots positioner_devices positioner_warnings)
endif()

# The live session: the control loop on its worker thread over a Rig (docs/architecture.md, "Threading and timing").
file(GLOB session_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp)
if(session_sources)
  add_library(positioner_session STATIC ${session_sources} session/session.h)
  target_include_directories(positioner_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(positioner_session PUBLIC positioner_devices Qt6::Core PRIVATE positioner_warnings)
endif()

# The operator and experiment GUI: panels and windows in a library the gui tests drive.
file(GLOB studio_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/studio/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/studio/*.h)
list(FILTER studio_sources EXCLUDE REGEX ".*/main\\.cpp$")
if(studio_sources AND TARGET positioner_session AND TARGET positioner_plots)
  add_library(positioner_studio_lib STATIC ${studio_sources})
  target_include_directories(positioner_studio_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(positioner_studio_lib PUBLIC positioner_session positioner_plots
                        positioner_devices Qt6::Widgets Qt6::Svg PRIVATE positioner_warnings)
  qt_add_resources(positioner_studio_lib "icons"
    PREFIX "/icons"
    BASE "${PROJECT_SOURCE_DIR}/resources/icons"
    FILES "${PROJECT_SOURCE_DIR}/resources/icons/positioner-studio.svg")
  qt_add_executable(positioner-studio studio/main.cpp)
  target_link_libraries(positioner-studio PRIVATE positioner_studio_lib positioner_warnings)
  # A build step, not installed: the icon's PNG sizes for the hicolor theme (cmake/install.cmake).
  qt_add_executable(positioner-icon-tool icon-tool/main.cpp)
  target_link_libraries(positioner-icon-tool PRIVATE positioner_studio_lib positioner_warnings)
endif()

# The device emulator: the ELMO drive and the E201 encoder on two pseudo-terminals (docs/architecture.md, "The real rig").
file(GLOB emulator_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/emulator/*.cpp)
if(emulator_sources)
  qt_add_executable(positioner-emulator ${emulator_sources})
  target_include_directories(positioner-emulator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(positioner-emulator PRIVATE positioner_devices positioner_warnings)
endif()
