# The protocol codecs of the real rig: plain C++20, no Qt, no I/O (bytes in, typed replies out).
# Linking no Qt target keeps them so: a Qt include here does not compile.
include(codec_sources.cmake)
add_library(positioner_codecs STATIC ${codec_sources})
target_include_directories(positioner_codecs PUBLIC ${codec_include_dir})
target_link_libraries(positioner_codecs PRIVATE positioner_warnings)
