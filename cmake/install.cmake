# Install rules and the Debian package (docs/architecture.md, "Installation, packaging and
# versions"). `cmake --install build --prefix P` puts the four front ends in P/bin, the docs, the
# licence and the Debian copyright in P/share/doc/positioner-studio, the desktop entry and the
# icon (SVG and PNG sizes) in P/share/applications and P/share/icons/hicolor, man pages made from
# the --help texts in P/share/man/man1, and the udev rule and the drive's WDOG program in
# P/share/positioner-studio (not activated: docs/serial-usage.md). Benches, tests, the icon tool
# and the static libraries are not installed. `cpack -G DEB` (scripts/package) packs the same.
include(GNUInstallDirs)
set(positioner_docdir ${CMAKE_INSTALL_DATADIR}/doc/positioner-studio)
set(positioner_datadir ${CMAKE_INSTALL_DATADIR}/positioner-studio)

set(positioner_installed_programs positioner-studio positioner-cli positioner-emulator
    positioner-docs)
foreach(program ${positioner_installed_programs})
  if(NOT TARGET ${program})
    message(FATAL_ERROR "install: ${program} is not built")
  endif()
endforeach()
install(TARGETS ${positioner_installed_programs} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(FILES README.md LICENSE resources/debian/copyright DESTINATION ${positioner_docdir})
install(DIRECTORY docs/ DESTINATION ${positioner_docdir}/docs)
install(FILES resources/udev/99-positioner-studio.rules DESTINATION ${positioner_datadir}/udev)
install(FILES resources/elmo/wdog.txt DESTINATION ${positioner_datadir}/elmo)

install(FILES resources/desktop/positioner-studio.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES resources/icons/positioner-studio.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
set(positioner_icon_dir ${CMAKE_BINARY_DIR}/icons)
set(positioner_icon_pngs "")
foreach(size 16 32 48 64 128 256)  # kAppIconSizes in app/studio/app_icon.h
  list(APPEND positioner_icon_pngs ${positioner_icon_dir}/${size}x${size}/positioner-studio.png)
  install(FILES ${positioner_icon_dir}/${size}x${size}/positioner-studio.png
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps)
endforeach()
add_custom_command(OUTPUT ${positioner_icon_pngs}
                   COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
                           $<TARGET_FILE:positioner-icon-tool> ${positioner_icon_dir}
                   DEPENDS positioner-icon-tool resources/icons/positioner-studio.svg
                   COMMENT "Rendering the icon's PNG sizes" VERBATIM)
add_custom_target(positioner_icons ALL DEPENDS ${positioner_icon_pngs})

# Man pages from the --help and --version texts (help2man), so they cannot drift from them;
# gzipped as Debian installs them. The program runs by its name on PATH, so the usage lines say
# "positioner-studio", not the build tree's path.
find_program(HELP2MAN_EXECUTABLE help2man)
find_program(GZIP_EXECUTABLE gzip)
if(HELP2MAN_EXECUTABLE AND GZIP_EXECUTABLE)
  set(positioner_man_summaries
      "positioner-cli|headless experiments on the simulated or the real positioner"
      "positioner-emulator|the ELMO drive and the E201 encoder on two pseudo-terminals"
      "positioner-studio|the operator and experiment GUI of the positioner")
  set(positioner_man_pages "")
  foreach(entry ${positioner_man_summaries})
    string(REPLACE "|" ";" parts "${entry}")
    list(GET parts 0 program)
    list(GET parts 1 summary)
    set(page ${CMAKE_BINARY_DIR}/man/${program}.1)
    add_custom_command(OUTPUT ${page}.gz
                       COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
                       COMMAND ${CMAKE_COMMAND} -E env QT_QPA_PLATFORM=offscreen
                               "PATH=$<TARGET_FILE_DIR:${program}>:$ENV{PATH}"
                               ${HELP2MAN_EXECUTABLE} --no-info
                               --name=${summary} --output=${page} ${program}
                       COMMAND ${GZIP_EXECUTABLE} -9nf ${page}
                       DEPENDS ${program} COMMENT "Man page of ${program}" VERBATIM)
    list(APPEND positioner_man_pages ${page}.gz)
  endforeach()
  add_custom_target(positioner_man_pages ALL DEPENDS ${positioner_man_pages})
  install(FILES ${positioner_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(WARNING "help2man or gzip not found: no man pages (scripts/install-deps installs them)")
endif()

# The Debian package: positioner-studio_<version>_<arch>.deb. The run-time dependencies come
# from dpkg-shlibdeps over the installed binaries; the Qt platform plugins (xcb for the desktop,
# offscreen for --screenshot) are loaded at run time, so shlibdeps cannot see them.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME positioner-studio)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "Positioner Studio")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "operator and experiment GUI and CLI of a single-axis positioner")
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Positioner Studio runs the switching PID of Lorigiola et al. and its baselines (PID,\n\
cascade and reset PID) on a simulated rig or on the real one (an ELMO drive and an E201-9B\n\
encoder over serial ports): live plots, controller comparisons, studies over many runs and\n\
friction identification, as a GUI (positioner-studio) and a CLI (positioner-cli), with a\n\
device emulator (positioner-emulator). The udev rule for stable port names is shipped in\n\
/usr/share/positioner-studio/udev, not activated.")
# Debian requires a Maintainer; the lab that builds the package for its PC is the one to ask:
# cmake -DPOSITIONER_PACKAGE_MAINTAINER="Lab name <admin@lab.example>" (docs/architecture.md).
set(POSITIONER_PACKAGE_MAINTAINER "Positioner Studio maintainers <positioner-studio@localhost>"
    CACHE STRING "The Debian package's Maintainer field: who looks after this installation")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${POSITIONER_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "qt6-qpa-plugins")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
include(CPack)
