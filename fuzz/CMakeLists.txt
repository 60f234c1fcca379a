# libFuzzer targets for the two protocol codecs (docs/fuzzing.md). They compile the source list
# of positioner_codecs (devices/codecs/codec_sources.cmake: plain C++20, no Qt) with clang's
# fuzzer, address and undefined-behaviour sanitizers. Built through the `fuzz` preset
# (POSITIONER_FUZZ=ON), or on their own without Qt:
#   cmake -S fuzz -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++
cmake_minimum_required(VERSION 3.25)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(PositionerFuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz targets need clang's libFuzzer: configure with "
                      "-DCMAKE_CXX_COMPILER=clang++ (or use the `fuzz` preset).")
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/../devices/codecs/codec_sources.cmake)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(warnings -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror)

add_library(positioner_codecs_fuzz STATIC ${codec_sources})
target_include_directories(positioner_codecs_fuzz PUBLIC ${codec_include_dir})
target_compile_options(positioner_codecs_fuzz PRIVATE -fsanitize=fuzzer-no-link ${warnings}
                       PUBLIC ${sanitizers})
target_link_options(positioner_codecs_fuzz PUBLIC -fsanitize=address,undefined)

foreach(name fuzz_elmo_codec fuzz_e201_codec)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE positioner_codecs_fuzz)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${warnings})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
