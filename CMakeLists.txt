# hugtot C kit: the generated C99 time-optimal depth planner as one library, hugtot::hugtot.
#
#   cmake -S . -B build && cmake --build build && cmake --install build --prefix /opt/hugtot
#
# then, in a firmware project:  find_package(hugtot CONFIG REQUIRED)  + target_link_libraries(app hugtot::hugtot),
# or add_subdirectory(path/to/this/kit), or pkg-config --cflags --libs hugtot. C99 and libm only.
cmake_minimum_required(VERSION 3.13)

# The sources: generated/c in the repository; the kit's own folder once copied out by `hugtot export-c`.
# Every *.c and *.h there belongs to the library (globbed: the generator may add files).
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/generated/c/hugtot.h")
  set(HUGTOT_C_DIR "${CMAKE_CURRENT_SOURCE_DIR}/generated/c")
else()
  set(HUGTOT_C_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
endif()
# The version is the header's HUGTOT_VERSION (generated from pyproject.toml's)
file(STRINGS "${HUGTOT_C_DIR}/hugtot.h" HUGTOT_VERSION_LINE REGEX "^#define HUGTOT_VERSION \"[0-9]+\\.[0-9]+\\.[0-9]+\"")
if(NOT HUGTOT_VERSION_LINE)
  message(FATAL_ERROR "no HUGTOT_VERSION in ${HUGTOT_C_DIR}/hugtot.h")
endif()
string(REGEX REPLACE ".*\"([0-9.]+)\".*" "\\1" HUGTOT_VERSION "${HUGTOT_VERSION_LINE}")
project(hugtot VERSION ${HUGTOT_VERSION} DESCRIPTION "Exact time-optimal depth plans for hybrid underwater gliders"
        LANGUAGES C)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(HUGTOT_TOP_LEVEL ON)
else()
  set(HUGTOT_TOP_LEVEL OFF)
endif()
option(HUGTOT_INSTALL "Generate the install rules (library, header, CMake package, pkg-config file)" ${HUGTOT_TOP_LEVEL})
option(HUGTOT_BUILD_EXAMPLES "Build examples/c" OFF)
option(HUGTOT_WARNINGS "Compile with -Wall -Wextra -pedantic (GCC, Clang)" ${HUGTOT_TOP_LEVEL})

file(GLOB HUGTOT_SOURCES CONFIGURE_DEPENDS "${HUGTOT_C_DIR}/*.c")
file(GLOB HUGTOT_HEADERS CONFIGURE_DEPENDS "${HUGTOT_C_DIR}/*.h")
if(NOT HUGTOT_SOURCES OR NOT EXISTS "${HUGTOT_C_DIR}/hugtot.h")
  message(FATAL_ERROR "hugtot: no generated C sources in ${HUGTOT_C_DIR}")
endif()

add_library(hugtot ${HUGTOT_SOURCES})
add_library(hugtot::hugtot ALIAS hugtot)
include(GNUInstallDirs)
target_include_directories(hugtot PUBLIC "$<BUILD_INTERFACE:${HUGTOT_C_DIR}>"
                                         "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
set_target_properties(hugtot PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  PUBLIC_HEADER "${HUGTOT_HEADERS}"
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})  # 0.x: minors may break
if(HUGTOT_WARNINGS AND CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(hugtot PRIVATE -Wall -Wextra -pedantic)
endif()

# libm is a library of its own with glibc and most embedded C libraries, and part of libc elsewhere:
# link it when a program calling libm needs it (a compile check that holds under -Werror -pedantic)
include(CheckCSourceCompiles)
set(HUGTOT_LIBM_PROBE "#include <math.h>
int main(int argc, char **argv) { (void)argv; return (int)(log1p((double)argc) + atan((double)argc)); }")
check_c_source_compiles("${HUGTOT_LIBM_PROBE}" HUGTOT_LIBM_IN_LIBC)
if(NOT HUGTOT_LIBM_IN_LIBC)
  set(CMAKE_REQUIRED_LIBRARIES m)
  check_c_source_compiles("${HUGTOT_LIBM_PROBE}" HUGTOT_HAVE_LIBM)
  unset(CMAKE_REQUIRED_LIBRARIES)
  if(NOT HUGTOT_HAVE_LIBM)
    message(FATAL_ERROR "hugtot: no C math library (libm) found")
  endif()
endif()
set(HUGTOT_PC_LIBS "")
set(HUGTOT_PC_LIBS_PRIVATE "")
if(NOT HUGTOT_LIBM_IN_LIBC)
  target_link_libraries(hugtot PUBLIC m)
  if(BUILD_SHARED_LIBS)
    set(HUGTOT_PC_LIBS_PRIVATE "-lm")
  else()
    set(HUGTOT_PC_LIBS "-lm")  # a static libhugtot.a needs it at every link
  endif()
endif()

if(HUGTOT_INSTALL)
  include(CMakePackageConfigHelpers)
  set(HUGTOT_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/hugtot")
  install(TARGETS hugtot EXPORT hugtotTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}"
          PUBLIC_HEADER DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(EXPORT hugtotTargets NAMESPACE hugtot:: DESTINATION "${HUGTOT_CMAKE_DIR}")
  configure_package_config_file(cmake/hugtotConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/hugtotConfig.cmake"
                                INSTALL_DESTINATION "${HUGTOT_CMAKE_DIR}")
  # 0.x: a new minor version may change the interface
  write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/hugtotConfigVersion.cmake"
                                   COMPATIBILITY SameMinorVersion)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/hugtotConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/hugtotConfigVersion.cmake"
          DESTINATION "${HUGTOT_CMAKE_DIR}")
  # relocatable: the prefix is found from the .pc file's own place, so `cmake --install --prefix P` works
  if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
    set(HUGTOT_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
    set(HUGTOT_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
  else()
    file(RELATIVE_PATH HUGTOT_PC_UP "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
    string(REGEX REPLACE "/$" "" HUGTOT_PC_UP "${HUGTOT_PC_UP}")
    set(HUGTOT_PC_PREFIX "\${pcfiledir}/${HUGTOT_PC_UP}")
    set(HUGTOT_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  endif()
  if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
    set(HUGTOT_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
  else()
    set(HUGTOT_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
  endif()
  configure_file(cmake/hugtot.pc.in "${CMAKE_CURRENT_BINARY_DIR}/hugtot.pc" @ONLY)
  install(FILES "${CMAKE_CURRENT_BINARY_DIR}/hugtot.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
endif()

if(HUGTOT_BUILD_EXAMPLES)
  add_subdirectory(examples/c)
endif()
