# The C kit's test driver, linked against hugtot::hugtot from the kit at the project root.
cmake_minimum_required(VERSION 3.13)
project(hugtot_plan_table LANGUAGES C)
add_subdirectory("${CMAKE_CURRENT_SOURCE_DIR}/../.." "${CMAKE_CURRENT_BINARY_DIR}/hugtot")
add_executable(plan_table plan_table.c)
set_target_properties(plan_table PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(plan_table PRIVATE hugtot::hugtot)
