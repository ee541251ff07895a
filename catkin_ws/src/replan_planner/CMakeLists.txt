cmake_minimum_required(VERSION 3.10)
project(replan_planner)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp replan_core replan_ros replan_msgs geometry_msgs sensor_msgs
                                        visualization_msgs std_msgs tf2 tf2_ros diagnostic_msgs)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES replan_planner
  CATKIN_DEPENDS roscpp replan_core replan_ros replan_msgs
)

# ---- The planner's ROS helpers: its own conversions, clouds through tf, markers, measured soles. ----
file(GLOB PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(replan_planner SHARED ${PLANNER_SOURCES})
target_include_directories(replan_planner PUBLIC include)
target_include_directories(replan_planner SYSTEM PUBLIC ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
target_link_libraries(replan_planner PUBLIC ${catkin_LIBRARIES})
target_compile_options(replan_planner PRIVATE ${REPLAN_WARNINGS})
add_dependencies(replan_planner ${catkin_EXPORTED_TARGETS})

# ---- The nodes (thin): src/node/<name>_node.cpp -> <name>. ----
file(GLOB NODE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/node/*_node.cpp)
foreach(src ${NODE_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_node$" "" exe ${name})
  add_executable(${exe} ${src})
  target_link_libraries(${exe} replan_planner)
  target_compile_options(${exe} PRIVATE ${REPLAN_WARNINGS})
  install(TARGETS ${exe} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

install(TARGETS replan_planner LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/replan_planner/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- Tests: test/test_*.cpp -> plain gtest (roscpp types and tf2 buffers, no master); test/*.test -> rostests. ----
# The parameter docs' check reads and (REPLAN_WRITE_PARAMETER_DOCS=1) writes docs/PARAMETERS.md.
set_source_files_properties(test/test_planner_parameter_docs.cpp PROPERTIES COMPILE_DEFINITIONS
                            REPLAN_PARAMETER_DOCS="${CMAKE_CURRENT_SOURCE_DIR}/../../../docs/PARAMETERS.md")
replan_add_tests(LINK replan_planner)
