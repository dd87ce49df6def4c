# The hugtot C examples: plan a dive and step through it at 1 Hz as firmware would (hugtot_example), and
# the online controller in a 10 Hz loop against a simulated vehicle (hugtot_controller_example).
#
#   cmake -S examples/c -B build/example && cmake --build build/example && build/example/hugtot_example 0 40
#
# By default it builds the kit it sits in (../..); with -DHUGTOT_USE_INSTALLED=ON it uses an installed
# kit instead (find_package; point CMAKE_PREFIX_PATH at the install prefix).
cmake_minimum_required(VERSION 3.13)
project(hugtot_example LANGUAGES C)

option(HUGTOT_USE_INSTALLED "Link the installed hugtot (find_package) instead of the kit in ../.." OFF)
if(NOT TARGET hugtot::hugtot)
  if(HUGTOT_USE_INSTALLED)
    find_package(hugtot 0.1 CONFIG REQUIRED)
  else()
    add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../.." "${CMAKE_CURRENT_BINARY_DIR}/hugtot")
  endif()
endif()

add_executable(hugtot_example main.c)
set_target_properties(hugtot_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(hugtot_example PRIVATE hugtot::hugtot)

# the online controller in a 10 Hz loop, against a simulated vehicle
add_executable(hugtot_controller_example controller.c)
set_target_properties(hugtot_controller_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(hugtot_controller_example PRIVATE hugtot::hugtot)
